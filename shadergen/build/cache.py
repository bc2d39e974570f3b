"""The content-hash cache: a variant is rebuilt only when something it depends on changed.

A variant's key hashes shadergen's version, the build options that shape it, the
contents of the template files and the contents of every file its surface read
(the surface and each resolved include).  Which files a surface reads is known
only after preprocessing it, so each surface also has a *dependency record* from
its last build: the files and their hashes.  When all of them still hash the
same, the key follows without parsing anything; with the build's stat index
(`util.hashing.StatIndex`) "hash the same" is mostly a `stat` per file, and the
no-op path reads no source file at all.

Entries are folders `entries/<key>/` holding the variant's files and an
`entry.json` with each file's SHA-256 (and which are binary: SPIR-V), written to a
temporary folder and renamed into place, so an interrupted build leaves either a
complete entry or none.  An entry is trusted only when it parses, names its own key
and every file hashes as recorded; anything else is deleted and rebuilt.  This module
imports nothing of the compiler, to keep that path fast.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from shadergen.util.atomic import write_atomically
from shadergen.util.hashing import file_hash, text_hash

FORMAT = "shadergen-cache/1"


@dataclass
class Entry:
    key: str
    files: dict[str, str | bytes]  # name -> text, or bytes for a binary file (SPIR-V)


class Cache:
    """A folder of entries and dependency records; safe to share between builds."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self._present: set[str] | None = None  # entry folders, listed at the first `has`

    # ------------------------------------------------------------ dependency records

    def _record_path(self, surface_key: str) -> Path:
        return self.folder / "deps" / f"{surface_key}.json"

    def fingerprint(self, surface_key: str,
                    hasher: Callable[[Path], str | None] = file_hash,
                    known: tuple[dict[str, str], object] | None = None
                    ) -> tuple[dict[str, str], object] | None:
        """The last build's record — files read (name -> hash) and what it produced — when
        every one of those files still hashes the same (by `hasher`: a stat index's).
        `known`: a copy of the record the caller kept (the build state's), not read again."""
        try:
            if known is None:
                record = json.loads(self._record_path(surface_key).read_text())
                known = record["files"], record["produced"]
            files: dict[str, str] = known[0]
            produced = known[1]
        except (OSError, ValueError, KeyError, TypeError):
            return None
        if not isinstance(files, dict):
            return None
        for name, digest in files.items():
            if hasher(Path(name)) != digest:
                return None
        return files, produced

    def recorded(self, surface_key: str) -> tuple[dict[str, str], list] | None:
        """The record as stored, unchecked (for a surface this build just recorded)."""
        try:
            record = json.loads(self._record_path(surface_key).read_text())
            return record["files"], record["produced"]
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def record(self, surface_key: str, files: Mapping[str, str], produced: object) -> None:
        """Store which files a surface read and what it produced (JSON data)."""
        _write_json(self._record_path(surface_key),
                    {"format": FORMAT, "files": dict(files), "produced": produced})

    # ------------------------------------------------------------ entries

    def has(self, key: str) -> bool:
        """An entry is there (not checked: `load` checks it); the folder is listed once."""
        if self._present is None:
            try:
                self._present = set(os.listdir(self.folder / "entries"))
            except OSError:
                self._present = set()
        return key in self._present

    def load(self, key: str) -> Entry | None:
        folder = self.folder / "entries" / key
        if not folder.is_dir():
            return None
        try:
            meta = json.loads((folder / "entry.json").read_text())
            if meta.get("format") != FORMAT or meta.get("key") != key:
                raise ValueError("foreign entry")
            binary = set(meta.get("binary", ()))
            files: dict[str, str | bytes] = {}
            for name, digest in meta["files"].items():
                data = (folder / name).read_bytes()
                if hashlib.sha256(data).hexdigest() != digest:
                    raise ValueError(f"{name} does not match its hash")
                files[name] = data if name in binary else data.decode("utf-8")
            return Entry(key, files)
        except (OSError, ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError):
            shutil.rmtree(folder, ignore_errors=True)  # never trusted: rebuilt
            return None

    def store(self, key: str, files: Mapping[str, str | bytes]) -> None:
        entries = self.folder / "entries"
        entries.mkdir(parents=True, exist_ok=True)
        temporary = Path(tempfile.mkdtemp(prefix=f".{key[:12]}.", dir=entries))
        try:
            for name, text in files.items():
                if isinstance(text, bytes):
                    (temporary / name).write_bytes(text)
                else:
                    (temporary / name).write_text(text, encoding="utf-8", newline="\n")
            meta = {"format": FORMAT, "key": key,
                    "files": {name: text_hash(text) for name, text in files.items()},
                    "binary": sorted(n for n, t in files.items() if isinstance(t, bytes))}
            (temporary / "entry.json").write_text(json.dumps(meta, indent=1))
            final = entries / key
            if final.exists():
                shutil.rmtree(final, ignore_errors=True)
            os.replace(temporary, final)
        finally:
            shutil.rmtree(temporary, ignore_errors=True)


def _write_json(path: Path, data: object) -> None:
    write_atomically(path, json.dumps(data, indent=1))
