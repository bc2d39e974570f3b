"""Source files, locations and the map from preprocessed text back to them.

The preprocessor writes one flat text for the parser and, beside it, a
`SourceMap`: a sorted list of segments, each saying "output characters from
here on come from file F, line L, column C" (a verbatim run, where the column
advances with the offset), "...are the expansion of the macro invoked at
F:L:C" (where every character maps to the invocation) or "...are lines L1..L2
of F, copied whole" (a `LineRun`: the preprocessor's fast path copies runs of
plain lines at once, and one entry stands for all of them).  Spans hold plain
output offsets and resolve lazily, so building the AST costs no lookups.
"""

from __future__ import annotations

import bisect
import os
import re
import stat
import time
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

from shadergen.util.hashing import RACY_NS
from shadergen.util.text_cache import TextCache

_LINE_END = re.compile(r"\r\n|\r|\n")


class SourceFile:
    """One file's text, split into lines once, for carets and line lookups."""

    __slots__ = ("path", "text", "_line_starts")

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.text = text
        self._line_starts: list[int] | None = None

    @classmethod
    def read(cls, path: str | Path) -> SourceFile:
        """Read bytes and decode leniently: a stray byte is reported by the lexer, not here.

        The same path with the same bytes gives the same object (a per-process cache by
        path): the text, its line starts and what later stages cache by the text are
        shared by every translation that reads the file.  A kept file whose stat data
        (`_stamp`) is unchanged is not read again, unless it was modified within RACY_NS
        of when it was read (it could have changed since without its stat data changing,
        as git's index says): such a file is read each time and its bytes compared."""
        name = str(path)
        kept = _READ.get(name)
        if isinstance(kept, _Read) and kept.stamp is not None:
            try:
                if _stamp(os.stat(name)) == kept.stamp:
                    return kept.file
            except OSError:
                pass  # gone or unreadable: the read below says why
        read_at = _now_ns()
        data, st = _read_bytes(name)
        if isinstance(kept, _Read) and kept.data == data:
            found = kept.file
        else:
            text = data[3:] if data.startswith(b"\xef\xbb\xbf") else data
            found = cls(name, text.decode("utf-8", errors="replace"))
        settled = max(st.st_mtime_ns, st.st_ctime_ns) < read_at - RACY_NS
        _READ.put(name, _Read(_stamp(st) if settled else None, data, found), len(data))
        return found

    def line_text(self, line: int) -> str:
        """The text of a 1-based physical line, without its line ending."""
        starts = self._starts()
        if line < 1 or line > len(starts):
            return ""
        begin = starts[line - 1]
        end = starts[line] if line < len(starts) else len(self.text)
        return self.text[begin:end].rstrip("\r\n")

    def location(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a character offset in this file."""
        starts = self._starts()
        index = bisect.bisect_right(starts, offset) - 1
        return index + 1, offset - starts[index] + 1

    def _starts(self) -> list[int]:
        if self._line_starts is None:
            text = self.text
            if "\r" in text:
                self._line_starts = [0] + [m.end() for m in _LINE_END.finditer(text)]
            else:
                starts = [0]
                pos = text.find("\n")
                while pos >= 0:
                    starts.append(pos + 1)
                    pos = text.find("\n", pos + 1)
                self._line_starts = starts
        return self._line_starts


class _Read(NamedTuple):
    """A file read: its stat data then (None while it cannot be trusted), bytes, text."""

    stamp: tuple[int, ...] | None
    data: bytes
    file: SourceFile


_READ: TextCache[_Read] = TextCache(1 << 21)  # files read, by path; bytes kept
_now_ns = time.time_ns  # the clock a read's stat data is judged by (tests move it)


def _stamp(st: os.stat_result) -> tuple[int, ...]:
    """What any write, rename over or `utime` of a file changes: its stat data."""
    return (st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino, st.st_dev)


def _read_bytes(path: str) -> tuple[bytes, os.stat_result]:
    """A file's bytes and its stat data as it was opened: four system calls, where
    `open(path, "rb").read()` makes nine (a terminal test, seeks, a second stat)."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_BINARY", 0))
    try:
        st = os.fstat(fd)
        data = os.read(fd, st.st_size + 1)
        if len(data) != st.st_size or not stat.S_ISREG(st.st_mode):  # changed, a pipe, >2 GB
            data += b"".join(iter(lambda: os.read(fd, 1 << 16), b""))
    except OSError as error:  # named as `open` names it (a folder fails at the read)
        raise OSError(error.errno, error.strerror, path) from None
    finally:
        os.close(fd)
    return data, st


@dataclass(frozen=True, slots=True)
class Location:
    """A resolved point in an original file (1-based line and column)."""

    file: SourceFile
    line: int
    column: int
    macro: MacroSite | None = None
    presumed: tuple[str, int] | None = None

    @property
    def path(self) -> str:
        """The file name to report: a `#line` directive may have renamed it."""
        return self.presumed[0] if self.presumed else self.file.path

    @property
    def reported_line(self) -> int:
        """The line number to report: a `#line` directive may have renumbered it."""
        return self.presumed[1] if self.presumed else self.line

    def __str__(self) -> str:
        return f"{self.path}:{self.reported_line}:{self.column}"


@dataclass(frozen=True, slots=True)
class MacroSite:
    """Where the macro that produced some text was defined (for 'expanded from' notes)."""

    name: str
    definition: Location | None


@dataclass(frozen=True, slots=True)
class Segment:
    """Output from `start` on maps to `file:line:column`; `verbatim` advances the column.

    `line` is always the physical line in `file` (so carets show the right
    text); `presumed` is the (path, line) a `#line` directive asked us to report.
    """

    start: int
    file: SourceFile
    line: int
    column: int
    verbatim: bool = True
    macro: MacroSite | None = None
    presumed: tuple[str, int] | None = None


@dataclass(frozen=True, slots=True)
class LineRun:
    """Output from `start` on is lines `first`..`last` (0-based) of `file`, each ended by
    one newline; `line_starts[k]` is where line k begins in such a copy of the whole file
    (shared by every run of that text).  `presumed` is the (path, line delta) a `#line`
    directive asked for.  Resolves exactly as one verbatim segment per line would.
    """

    start: int
    file: SourceFile
    line_starts: list[int]
    first: int
    last: int
    presumed: tuple[str, int] | None = None

    def resolve(self, offset: int) -> Location:
        starts = self.line_starts
        at = offset - self.start + starts[self.first]
        index = bisect.bisect_right(starts, at, self.first + 1, self.last + 1) - 1
        presumed = self.presumed
        if presumed is not None:
            presumed = (presumed[0], index + 1 + presumed[1])
        return Location(self.file, index + 1, at - starts[index] + 1, None, presumed)


class SourceMap:
    """Maps offsets of the preprocessed text back to original files."""

    __slots__ = ("segments", "_starts", "files")

    def __init__(self) -> None:
        self.segments: list[Segment | LineRun] = []
        self._starts: list[int] = []
        self.files: list[SourceFile] = []

    @classmethod
    def identity(cls, file: SourceFile) -> SourceMap:
        """A map for text that went through no preprocessing."""
        smap = cls()
        smap.add_file(file)
        for number, start in enumerate(file._starts(), start=1):
            smap.add(Segment(start, file, number, 1))
        return smap

    def add_file(self, file: SourceFile) -> None:
        if file not in self.files:
            self.files.append(file)

    def add(self, segment: Segment | LineRun) -> None:
        """Append a segment; segments must arrive in output order."""
        if self._starts and segment.start == self._starts[-1]:
            self.segments[-1] = segment
            return
        self._starts.append(segment.start)
        self.segments.append(segment)

    def resolve(self, offset: int) -> Location:
        """The original location of output offset `offset`."""
        index = bisect.bisect_right(self._starts, offset) - 1
        if index < 0:
            index = 0
        seg = self.segments[index]
        if seg.__class__ is LineRun:
            return seg.resolve(offset)  # type: ignore[union-attr]
        column = seg.column + (offset - seg.start) if seg.verbatim else seg.column
        return Location(seg.file, seg.line, column, seg.macro, seg.presumed)


class Span:
    """A half-open range [start, end) of preprocessed-text offsets, resolved on demand."""

    __slots__ = ("source_map", "start", "end")

    def __init__(self, source_map: SourceMap | None, start: int, end: int) -> None:
        self.source_map = source_map
        self.start = start
        self.end = end

    @property
    def begin(self) -> Location | None:
        return self.source_map.resolve(self.start) if self.source_map else None

    @property
    def finish(self) -> Location | None:
        """Location of the last character of the span."""
        if self.source_map is None:
            return None
        return self.source_map.resolve(max(self.start, self.end - 1))

    @property
    def file(self) -> str | None:
        loc = self.begin
        return loc.path if loc else None

    @property
    def line(self) -> int | None:
        loc = self.begin
        return loc.line if loc else None

    @property
    def column(self) -> int | None:
        loc = self.begin
        return loc.column if loc else None

    @property
    def end_line(self) -> int | None:
        loc = self.finish
        return loc.line if loc else None

    @property
    def end_column(self) -> int | None:
        loc = self.finish
        return loc.column if loc else None

    def join(self, other: Span | None) -> Span:
        if other is None:
            return self
        return Span(self.source_map or other.source_map,
                    min(self.start, other.start), max(self.end, other.end))

    def __repr__(self) -> str:
        loc = self.begin
        return f"Span({loc})" if loc else f"Span({self.start}:{self.end})"
