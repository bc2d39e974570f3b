"""What the last build of one manifest left behind, kept in the cache: the stat index
of the files it read and wrote, and how each variant was placed.

A variant's placement (its programs, the file that owns each, the hash of the
reflection written for it) is a function of its cache key and of which files own
its programs; when both are as recorded and the files on disk still hash as
recorded (stat data first), there is nothing to encode and nothing to write.  The
state is a cache like the entries: missing or unreadable, the build hashes and
renders everything, with the same output.  One state file per manifest path, so
builds into different folders (or parts of one folder) sharing a cache keep apart.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.util.atomic import write_atomically
from shadergen.util.hashing import StatIndex, combine

FORMAT = "shadergen-state/1"


@dataclass
class BuildState:
    path: Path | None                      # None: no cache, nothing kept
    index: StatIndex = field(default_factory=StatIndex)
    placed: dict[str, dict[str, Any]] = field(default_factory=dict)  # variant key -> placement
    manifest: list[str] = field(default_factory=list)  # its data's hash, its file's hash
    _loaded: tuple = ()

    @classmethod
    def load(cls, cache_folder: Path | None, manifest: Path) -> BuildState:
        if cache_folder is None:
            return cls(None)
        path = cache_folder / "state" / f"{combine(os.path.abspath(manifest))[:24]}.json"
        try:
            data = json.loads(path.read_text())
            if data.get("format") != FORMAT:
                raise ValueError("other format")
            files, placed, digest = data["files"], data["placed"], data["manifest"]
            if not (isinstance(files, dict) and isinstance(placed, dict)):
                raise ValueError("bad state")
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return cls(path)
        state = cls(path, StatIndex(files), placed, list(digest))
        state._loaded = (dict(placed), list(state.manifest))
        return state

    def save(self) -> None:
        """Write the state when it changed (a no-op build writes nothing)."""
        if self.path is None:
            return
        if not self.index.changed and self._loaded == (self.placed, self.manifest):
            return
        write_atomically(self.path, json.dumps(
            {"format": FORMAT, "files": self.index.entries, "placed": self.placed,
             "manifest": self.manifest}, separators=(",", ":")))
