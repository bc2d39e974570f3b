"""Content hashes: files, texts, programs (a shader without comments and `#line`), and
stable hashes of JSON-serialisable parts and template trees; `StatIndex` puts a stat
fast path in front of hashing files."""

from __future__ import annotations

import hashlib
import json
import os
import time
from collections.abc import Callable, Iterable
from pathlib import Path

# A file modified this recently may change again within the file system's timestamp
# granularity without its stat data changing ("racy git"): it is hashed, not trusted.
RACY_NS = 2_000_000_000


def file_hash(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None


def text_hash(text: str | bytes) -> str:
    """SHA-256 of a file's content as written (text as UTF-8), as `file_hash` reads it."""
    return hashlib.sha256(text.encode("utf-8") if isinstance(text, str) else text).hexdigest()


def program_hash(text: str | bytes) -> str:
    """A shader without comments and `#line`: equal hashes, interchangeable programs
    (a binary module: its bytes)."""
    if isinstance(text, bytes):
        return hashlib.sha256(text).hexdigest()[:16]
    lines = [ln for ln in text.splitlines()
             if not ln.startswith(("#line ", "//")) and ln.strip()]
    return hashlib.sha256("\n".join(lines).encode()).hexdigest()[:16]


def combine(*parts: object) -> str:
    """A stable hash of JSON-serialisable parts."""
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()


def tree_hash(roots: Iterable[Path],
              hasher: Callable[[Path], str | None] = file_hash) -> str:
    """Contents of every file under the template roots, by relative path."""
    entries = []
    for root in roots:
        if not root.is_dir():
            continue
        for path in sorted(root.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts:
                entries.append((str(path.relative_to(root)), hasher(path)))
    return combine(entries)


def _signature(path: str) -> list[int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino]


class StatIndex:
    """SHA-256 of files behind their stat data, as git's index keeps them.

    An entry is (size, mtime_ns, ctime_ns, inode, hash) under the file's absolute
    path.  When a file's stat data equals its entry, the recorded hash is its hash
    and the file is not read; when they differ the content is hashed (and the
    entry renewed), so the hash, not the timestamp, decides what changed.  Files
    modified within RACY_NS of the index's creation are hashed every time and not
    recorded, unless the build wrote them itself (`remember`).  Within one run a
    file is looked at once, also by the other indexes sharing its `memo` (a build
    has one per surface: a file several of them read is looked at once).
    """

    def __init__(self, entries: dict[str, list] | None = None,
                 memo: dict[str, tuple] | None = None) -> None:
        self.entries: dict[str, list] = entries if entries is not None else {}
        self.memo = memo if memo is not None else {}  # this run: path -> (stat data, hash)
        self.changed = False
        self._racy_after = time.time_ns() - RACY_NS
        self._cwd = os.getcwd()
        self._seen: dict[str, str | None] = {}  # this run: absolute path -> hash

    @property
    def racy_after(self) -> int:
        """Files modified at or after this time (ns) are not recorded: they are racy."""
        return self._racy_after

    def key(self, path: str | Path) -> str:
        """The file's entry name: its absolute, normal path."""
        name = os.fspath(path)
        if name.startswith("/") and "/." not in name and "//" not in name:
            return name  # absolute and normal already (the build's own output paths)
        return os.path.normpath(name if os.path.isabs(name) else os.path.join(self._cwd, name))

    def file_hash(self, path: str | Path, share: bool = True) -> str | None:
        """The file's hash; `share`: let the other indexes of this run reuse the lookup
        (a file several of them read; outputs, looked at by one surface, are not)."""
        key = self.key(path)
        if key in self._seen:
            return self._seen[key]
        digest = self._seen[key] = self._hash(key, share)
        return digest

    def _hash(self, key: str, share: bool = True) -> str | None:
        looked = self.memo.get(key)  # another index of this run looked at it already
        signature = looked[0] if looked is not None else _signature(key)
        if signature is None:
            if share:
                self.memo[key] = (None, None)
            return None
        known = self.entries.get(key)
        if known is not None and known[:4] == signature:
            digest = known[4]
        elif looked is not None:
            digest = looked[1]
        else:
            digest = file_hash(Path(key))
        if share:
            self.memo[key] = (signature, digest)
        if known is not None and known[:4] == signature:
            return digest
        if digest is not None and signature[1] < self._racy_after:
            self.entries[key] = [*signature, digest]
            self.changed = True
        elif known is not None:
            del self.entries[key]
            self.changed = True
        return digest

    def matches(self, path: str | Path, digest: str) -> bool:
        """Whether the file holds content hashing to `digest` (stat data first); for
        outputs: the lookup is not shared with the run's other indexes."""
        return self.file_hash(path, share=False) == digest

    def remember(self, path: str | Path, digest: str) -> None:
        """A file this build just wrote (or read whole) with content hashing to `digest`."""
        key = self.key(path)
        signature = _signature(key)
        self._seen[key] = digest if signature is not None else None
        if signature is not None and self.entries.get(key) != [*signature, digest]:
            self.entries[key] = [*signature, digest]
            self.changed = True

    def prune(self) -> None:
        """Forget files this run did not look at."""
        unused = set(self.entries) - set(self._seen)
        if unused:
            self.changed = True
            for key in unused:
                del self.entries[key]
