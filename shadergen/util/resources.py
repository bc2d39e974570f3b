"""Where shadergen's data files live, in a source checkout and in an installed wheel."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent.parent
_CHECKOUT = _PACKAGE.parent


def data_dir(name: str) -> Path:
    """`grammars/` or `templates/`: the checkout's folder, else the installed package data."""
    local = _CHECKOUT / name
    if local.is_dir():
        return local
    return _PACKAGE / name  # where the wheel installs the package data


def grammar_text(filename: str) -> str:
    return (data_dir("grammars") / filename).read_text(encoding="utf-8")


def cache_path(stem: str) -> str:
    """A per-user file for Lark's LALR-table cache (it is keyed by the grammar's hash)."""
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(root) / "shadergen"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        folder = Path(tempfile.gettempdir())
    return str(folder / f"{stem}.lark-cache")
