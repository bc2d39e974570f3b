"""Where shadergen's data files live, in a source checkout and in an installed wheel."""

from __future__ import annotations

import os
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


# Set (to anything but an empty string) to keep no cache: every process then loads the
# grammar and compiles the templates itself.
NO_CACHE_VARIABLE = "SHADERGEN_NO_CACHE"


def cache_folder(name: str) -> Path | None:
    """`$XDG_CACHE_HOME/shadergen/NAME` (else `~/.cache/shadergen/NAME`), made if missing, for
    what shadergen derives from its own files (the grammar's parse table, the templates'
    compiled code); None when caching is switched off or the folder cannot be made.  There is
    no shared fallback such as /tmp: what another user left there would be loaded as code."""
    if os.environ.get(NO_CACHE_VARIABLE):
        return None
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = Path(root) / "shadergen" / name
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return folder
