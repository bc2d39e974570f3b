"""Content hashes: files, texts, programs (a shader without comments and `#line`), and
stable hashes of JSON-serialisable parts and template trees."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable
from pathlib import Path


def file_hash(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def text_hash(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def program_hash(text: str) -> str:
    """A shader without comments and `#line`: equal hashes, interchangeable programs."""
    lines = [ln for ln in text.splitlines()
             if not ln.startswith(("#line ", "//")) and ln.strip()]
    return hashlib.sha256("\n".join(lines).encode()).hexdigest()[:16]


def combine(*parts: object) -> str:
    """A stable hash of JSON-serialisable parts."""
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()


def tree_hash(roots: Iterable[Path]) -> str:
    """Contents of every file under the template roots, by relative path."""
    entries = []
    for root in roots:
        if not root.is_dir():
            continue
        for path in sorted(root.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                entries.append((str(path.relative_to(root)), file_hash(path)))
    return combine(entries)
