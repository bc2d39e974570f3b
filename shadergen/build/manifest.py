"""Writing `shadergen-manifest.json` surface by surface, patching the last one.

The manifest is `json.dumps(..., indent=2)` of {format, shadergen, variants, files}
(the bytes are the same as that call's), but it is never built as one object: each
surface contributes a block of variant entries and a block of file names, in
manifest order.  A surface whose placement is as last time (same fingerprint,
wherever it was in the sequence: surfaces may come and go before it) contributes the
bytes it had in the last manifest, copied from that file by their recorded offsets;
only changed surfaces are encoded.  Nothing is written while every surface so far is
as last time and in its place, so a no-op build reads and writes nothing here;
memory holds one surface's block at a time, so it stays flat in the size of the
project.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import IO

MANIFEST = "shadergen-manifest.json"
MANIFEST_FORMAT = "shadergen-manifest/1"

_SEPARATOR = b",\n"


def entry_block(entries: list[dict]) -> bytes:
    """Variant entries as they sit in the manifest's `variants` list (no separators
    around the block)."""
    return _SEPARATOR.join(
        "\n".join("    " + line for line in json.dumps(entry, indent=2).split("\n")).encode()
        for entry in entries)


def files_block(names: list[str]) -> bytes:
    return _SEPARATOR.join(f"    {json.dumps(name)}".encode() for name in names)


def compose(version: str, entries: list[str], files: list[str]) -> str:
    """A whole manifest from variant entries already as text (`entry_texts`)."""
    variants = "[\n" + ",\n".join(entries) + "\n  ]" if entries else "[]"
    listed = "[\n" + files_block(files).decode() + "\n  ]" if files else "[]"
    return (f'{{\n  "format": {json.dumps(MANIFEST_FORMAT)},\n  "shadergen": '
            f'{json.dumps(version)},\n  "variants": {variants},\n  "files": {listed}\n}}\n')


def entry_texts(text: str, entries: list) -> list[str] | None:
    """Each variant entry of a manifest as it stands in the text, when the text is as
    this module writes it and every piece parses to its entry (else None: encode them).

    An entry is an object at four spaces' indent, and JSON strings hold no raw line
    break, so entries end exactly where a line is four spaces and `},`.
    """
    head = '\n  "variants": [\n'
    start = text.find(head)
    end = text.find('\n  ],\n  "files": ', start)
    if start < 0 or end < 0 or not entries:
        return None
    pieces = text[start + len(head):end].split("\n    },\n")
    pieces = [p + "\n    }" for p in pieces[:-1]] + pieces[-1:]
    if len(pieces) != len(entries):
        return None
    try:
        if any(json.loads(p) != e for p, e in zip(pieces, entries, strict=True)):
            return None
    except ValueError:
        return None
    return pieces


class ManifestWriter:
    """Streams a manifest to a temporary file beside `path`, from the last manifest's
    blocks where a surface is unchanged.

    `previous`: the last build's per-surface records ([name, fingerprint, variants
    start, end, files start, end]) when the manifest on disk is the one they describe,
    else None (every block is then encoded).
    """

    def __init__(self, path: Path, version: str, previous: list[list] | None) -> None:
        self.path = path
        self.version = version
        self.previous = previous or []
        self._by_name = {record[0]: record for record in self.previous}
        self._can_copy = previous is not None
        self.records: list[list] = []
        self._pending: list[int] = []        # unchanged so far: nothing written yet
        self._diverged = previous is None
        self._variants: IO[bytes] | None = None
        self._files: IO[bytes] | None = None
        self._temporary = ""
        self._old: IO[bytes] | None = None
        self._run: list | None = None  # blocks to copy: [start, end, start, end, surfaces]

    def surface(self, name: str, fingerprint: str, entries, files) -> None:
        """One surface's turn, in manifest order.  `entries` and `files` are callables
        giving its variant entries and sorted file names, called only when its bytes
        cannot be copied."""
        number = len(self.records)
        self.records.append([name, fingerprint, 0, 0, 0, 0])
        if self._in_place(number, name, fingerprint) and not self._diverged:
            self._pending.append(number)
            return
        self._diverge()
        old = self._by_name.get(name)
        if old is not None and old[1] == fingerprint and self._can_copy:
            self._copy(number, old)  # also when surfaces before it came or went
        else:
            self._put(number, entry_block(entries()), files_block(files()))

    def reusable(self, name: str, fingerprint: str) -> bool:
        """Whether the surface that comes next, with this fingerprint, would have the
        last manifest's blocks (`again` then adds it without its entries)."""
        if self._in_place(len(self.records), name, fingerprint) and not self._diverged:
            return True
        old = self._by_name.get(name)
        return old is not None and old[1] == fingerprint and self._can_copy

    def in_order(self, name: str, fingerprint: str) -> bool:
        """Every surface so far, and this next one, as in the last manifest and in its
        place (nothing is written yet)."""
        return not self._diverged and self._in_place(len(self.records), name, fingerprint)

    def _in_place(self, number: int, name: str, fingerprint: str) -> bool:
        """The surface is where it was in the last manifest, with the same fingerprint."""
        old = self.previous[number] if number < len(self.previous) else None
        return old is not None and old[0] == name and old[1] == fingerprint

    def again(self, name: str, fingerprint: str) -> None:
        """The next surface, `reusable`: its blocks as in the last manifest."""
        self.surface(name, fingerprint, _unavailable, _unavailable)

    def unchanged(self) -> bool:
        """Every surface as last time, in the same order, and no other."""
        return not self._diverged and len(self.records) == len(self.previous)

    def finish(self) -> str:
        """Complete the temporary file; returns its SHA-256.  `commit` renames it over the
        manifest, `discard` removes it."""
        self._diverge()
        self._flush()
        assert self._variants is not None and self._files is not None
        out = self._variants
        if any(r[2] != r[3] for r in self.records):
            out.write(b"\n  ],\n  \"files\": [")
        else:  # no entry: the head's list is empty
            out.seek(0)
            out.truncate()
            out.write(self._head()[:-1] + b"],\n  \"files\": [")
        if any(r[4] != r[5] for r in self.records):
            out.write(b"\n")
            files_start = out.tell()  # the file blocks' offsets were within their own stream
            for record in self.records:
                if record[4] != record[5]:
                    record[4] += files_start
                    record[5] += files_start
            self._files.seek(0)
            while chunk := self._files.read(1 << 20):
                out.write(chunk)
            out.write(b"\n  ]\n}\n")
        else:
            out.write(b"]\n}\n")
        self._variants.flush()
        self._variants.seek(0)
        digest = hashlib.sha256()
        while chunk := self._variants.read(1 << 20):
            digest.update(chunk)
        return digest.hexdigest()

    def commit(self) -> None:
        assert self._variants is not None
        self._close()
        os.chmod(self._temporary, 0o666 & ~_umask())
        os.replace(self._temporary, self.path)

    def discard(self) -> None:
        self._close()
        if self._temporary:
            Path(self._temporary).unlink(missing_ok=True)

    # ------------------------------------------------------------------------------

    def _head(self) -> bytes:
        return (f'{{\n  "format": {json.dumps(MANIFEST_FORMAT)},\n  "shadergen": '
                f'{json.dumps(self.version)},\n  "variants": [\n').encode()

    def _diverge(self) -> None:
        """Start writing: the surfaces passed so far come from the last manifest."""
        if self._variants is not None:
            return
        self._diverged = True
        self.path.parent.mkdir(parents=True, exist_ok=True)
        handle, self._temporary = tempfile.mkstemp(dir=self.path.parent,
                                                   prefix=f".{self.path.name}.", suffix=".tmp")
        self._variants = os.fdopen(handle, "w+b")
        self._variants.write(self._head())
        self._files = tempfile.TemporaryFile()  # noqa: SIM115 (closed by _close)
        for number in self._pending:
            self._copy(number, self.previous[number])
        self._pending = []

    def _copy(self, number: int, old: list) -> None:
        """The surface's blocks from the last manifest.  Surfaces whose blocks follow one
        another there, as they do here, are copied as one run (one read and write per
        stream instead of one per surface)."""
        run = self._run
        if old[2] == old[3] or old[4] == old[5]:  # an empty block: no run across it
            self._flush()
            self._put(number, *(self._read(start, end) for start, end in (old[2:4], old[4:6])))
            return
        if run is not None and old[2] == run[1] + len(_SEPARATOR) and \
                old[4] == run[3] + len(_SEPARATOR):
            run[1], run[3] = old[3], old[5]
            run[4].append((number, old))
            return
        self._flush()
        self._run = [old[2], old[3], old[4], old[5], [(number, old)]]

    def _flush(self) -> None:
        """Copy the pending run of blocks, placing each surface's within it."""
        run, self._run = self._run, None
        if run is None:
            return
        assert self._variants is not None and self._files is not None
        for stream, start, end, at in ((self._variants, run[0], run[1], 2),
                                       (self._files, run[2], run[3], 4)):
            if stream.tell() > (len(self._head()) if stream is self._variants else 0):
                stream.write(_SEPARATOR)
            base = stream.tell() - start
            stream.write(self._read(start, end))
            for number, old in run[4]:
                self.records[number][at] = base + old[at]
                self.records[number][at + 1] = base + old[at + 1]

    def _read(self, start: int, end: int) -> bytes:
        if self._old is None:
            self._old = self.path.open("rb")
        self._old.seek(start)
        return self._old.read(end - start)

    def _put(self, number: int, variants: bytes, files: bytes) -> None:
        self._flush()
        assert self._variants is not None and self._files is not None
        record = self.records[number]
        for stream, block, at in ((self._variants, variants, 2), (self._files, files, 4)):
            if not block:
                record[at] = record[at + 1] = 0
                continue
            written = stream.tell() > (len(self._head()) if stream is self._variants else 0)
            if written:
                stream.write(_SEPARATOR)
            record[at] = stream.tell()
            stream.write(block)
            record[at + 1] = stream.tell()

    def _close(self) -> None:
        for stream in (self._variants, self._files, self._old):
            if stream is not None:
                stream.close()
        self._variants = self._files = self._old = None


def _unavailable() -> list:
    raise AssertionError("a reusable surface's blocks are copied, never encoded")


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
