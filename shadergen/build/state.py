"""What the last build of one manifest left behind, kept in the cache: a small build-wide
record and one part per surface, each with the stat index of its files and how each of
its variants was placed.

A variant's placement (its programs, the file that owns each, the hash of the
reflection written for it, its manifest entry as written) is a function of its
cache key and of which files own its programs; when both are as recorded and the
files on disk still hash as recorded (stat data first), there is nothing to
encode and nothing to write.  The state is a cache like the entries: missing,
unreadable or written by another Python, the build hashes and renders everything,
with the same output.

Why parts: a build looks at one surface at a time, so it holds one surface's
records at a time and memory stays flat in the number of surfaces; a build that
changed one surface rewrites one part.  Parts are `marshal` data (the fastest
format Python reads; it is tied to the interpreter's version, which the file name
carries, so another Python just starts afresh).  One state folder per manifest
path, so builds into different folders (or parts of one folder) sharing a cache
keep apart.
"""

from __future__ import annotations

import marshal
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.util.atomic import write_atomically
from shadergen.util.hashing import StatIndex, combine

FORMAT = "shadergen-state/2"
_PYTHON = f"py{sys.version_info[0]}{sys.version_info[1]}"


def _read(path: Path) -> dict | None:
    try:
        data = marshal.loads(path.read_bytes())
    except (OSError, ValueError, EOFError, TypeError):
        return None
    return data if isinstance(data, dict) and data.get("format") == FORMAT else None


@dataclass
class SurfaceState:
    """One surface's part: the stat index of the files its variants read and wrote, and
    each variant's placement record (variant key -> record)."""

    path: Path | None                      # None: not kept
    index: StatIndex
    placed: dict[str, dict[str, Any]] = field(default_factory=dict)
    # a copy of the surface's cache record: [its key, files read, what it produced]
    record: list = field(default_factory=list)
    _loaded: tuple = ()

    def known(self, request_key: str) -> tuple[dict[str, str], object] | None:
        """The cache record of `request_key` as kept here (one file fewer to read)."""
        if len(self.record) == 3 and self.record[0] == request_key and \
                isinstance(self.record[1], dict):
            return self.record[1], self.record[2]
        return None

    def wrote(self) -> set[str]:
        """Every output file (relative to OUT) the last placement of this surface wrote."""
        return {name for record in self._loaded[0].values() for name, _ in record["wrote"]} \
            if self._loaded else set()

    def save(self) -> None:
        """Write the part when it changed."""
        if self.path is None or (not self.index.changed and
                                 self._loaded == (self.placed, self.record)):
            return
        write_atomically(self.path, marshal.dumps(
            {"format": FORMAT, "files": self.index.entries, "placed": self.placed,
             "record": self.record}))


@dataclass
class BuildState:
    """The build-wide record: the stat index of files every surface shares (templates,
    the manifest, a scene), the manifest's fingerprint and hash, the surfaces placed."""

    path: Path | None                      # None: no cache, nothing kept
    index: StatIndex = field(default_factory=StatIndex)
    manifest: list[str] = field(default_factory=list)  # its data's hash, its file's hash
    # per surface placed last time, in manifest order: [name, fingerprint, where its
    # variants and files are in the manifest (byte offsets: start, end, start, end)]
    surfaces: list[list] = field(default_factory=list)
    _loaded: tuple = ()

    @classmethod
    def load(cls, cache_folder: Path | None, manifest: Path) -> BuildState:
        if cache_folder is None:
            return cls(None)
        path = cache_folder / "state" / f"{combine(os.path.abspath(manifest))[:24]}.{_PYTHON}"
        data = _read(path / "build")
        if data is None or not isinstance(data.get("files"), dict):
            return cls(path)
        state = cls(path, StatIndex(data["files"]), list(data["manifest"]),
                    list(data["surfaces"]))
        state._loaded = (list(state.manifest), list(state.surfaces))
        return state

    def part(self, surface: str) -> SurfaceState:
        """The surface's part as the last build left it (empty when there is none)."""
        if self.path is None:
            return SurfaceState(None, StatIndex(memo=self.index.memo))
        path = self.path / f"{surface}.part"
        data = _read(path)
        if data is None or not isinstance(data.get("files"), dict) or \
                not isinstance(data.get("placed"), dict):
            return SurfaceState(path, StatIndex(memo=self.index.memo))
        placed = data["placed"]
        record = data.get("record")
        record = record if isinstance(record, list) else []
        return SurfaceState(path, StatIndex(data["files"], memo=self.index.memo),
                            placed, record, (dict(placed), list(record)))

    def forget(self, surfaces: set[str]) -> None:
        """Drop the parts of surfaces this build no longer places."""
        if self.path is None:
            return
        for surface in surfaces:
            (self.path / f"{surface}.part").unlink(missing_ok=True)

    def save(self) -> None:
        """Write the build-wide record when it changed (a no-op build writes nothing)."""
        if self.path is None:
            return
        if not self.index.changed and self._loaded == (self.manifest, self.surfaces):
            return
        write_atomically(self.path / "build", marshal.dumps(
            {"format": FORMAT, "files": self.index.entries, "manifest": self.manifest,
             "surfaces": self.surfaces}))
