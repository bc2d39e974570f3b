"""The comments of a source file, by line, so printers can keep them (the preprocessor
drops them before parsing).

`comments_of(file)` scans the file's text once (strings, `//` and `/* */` comments;
preprocessor lines are code) and keeps each comment with its first and last line and
whether code shares those lines.  `leading(location)` is the run of comments on lines of
their own directly above a node (up to a blank or code line); `trailing(location)` the
comment after the code at the end of a node's line.  `Anchors(source_map)` holds
where in a preprocessed text a node may start that has either (a printer tests a node's
offset there instead of resolving its location).  Text is made safe to print
anywhere: non-ASCII characters become `?` and a trailing backslash (a line
continuation) is dropped; a block comment keeps its lines.
"""

from __future__ import annotations

import bisect
import re
import sys
from dataclasses import dataclass, field

from shadergen.frontend.lexemes import STRING, lf_lines
from shadergen.util.source import LineRun, Location, SourceFile, SourceMap
from shadergen.util.text_cache import MISSING, TextCache

# strings (skipped: `"//"` is no comment), line comments and block comments (the first `*/`
# closes one; unrolled, the engine need not test for the end at every character), as one
# group: `split` returns the code between them with them
_SPLIT = re.compile(rf"({STRING}|//[^\n]*|/\*[^*]*\*+(?:[^/*][^*]*\*+)*/)", re.S)
_UNSAFE = re.compile(r"[^\t -~]")


class Comment:
    """A comment's first and last line (1-based) and its text as written; `lines` (the
    text line by line, stripped and safe to print) is worked out when it is printed: a
    file's scan keeps every comment, and most (an include's, unreached code's) never are."""

    __slots__ = ("first", "last", "text")

    def __init__(self, first: int, last: int, text: str) -> None:
        self.first = first
        self.last = last
        self.text = text

    @property
    def lines(self) -> tuple[str, ...]:
        return tuple(_safe(piece.strip()) for piece in self.text.split("\n"))


@dataclass
class FileComments:
    """A file's comments: `own` by their last line (nothing else on their lines),
    `trailing` by their line (after code)."""

    own: dict[int, Comment] = field(default_factory=dict)
    trailing: dict[int, Comment] = field(default_factory=dict)
    # sorted: the lines where a node that starts there has a comment (above, or after code)
    anchors: list[int] = field(default_factory=list)


_CACHE: TextCache[FileComments] = TextCache(1 << 21)  # characters of the texts scanned


def comments_of(file: SourceFile) -> FileComments:
    """The file's comments (scanned once per text: the same include in many translations
    is one scan)."""
    found = _CACHE.get(file.text)
    if found is MISSING:
        found = _scan(lf_lines(file.text))  # numbered as the preprocessor numbers lines
        _CACHE.put(file.text, found, len(file.text))
    return found  # type: ignore[return-value]


def _scan(text: str) -> FileComments:
    """The file's comments, from the pieces `split` cuts it into (code, token, code, ...,
    code): whether a comment has its line to itself reads the code on each side of it (a
    token, never blank, beside it on the same line means not), so no match object is built
    and no search runs back to the start of its line."""
    result = FileComments()
    own, trailing = result.own, result.trailing
    parts = _SPLIT.split(text)
    end = len(parts) - 1  # the code after the last token
    line = 1
    for at in range(1, end, 2):
        token, before = parts[at], parts[at - 1]
        newline = before.rfind("\n")
        if newline >= 0:
            line += before.count("\n", 0, newline)
            line += 1
            alone_before = newline + 1 == len(before) or before[newline + 1:].isspace()
        else:  # only the file's start or the previous token before it on its line
            alone_before = at == 1 and (not before or before.isspace())
        if token.startswith("//"):  # a line comment: it runs to its line's end
            if alone_before:
                own[line] = Comment(line, line, token)
            else:
                trailing[line] = Comment(line, line, token)
            continue
        last = line + token.count("\n")
        if token[0] == '"':  # a string: only its lines (a continued one has several) count
            line = last
            continue
        if alone_before:
            after = parts[at + 1]
            newline = after.find("\n")
            rest = after[:newline] if newline >= 0 else after
            # the same line holds code after it unless it ends there or with the file
            if (newline >= 0 or at + 1 == end) and (not rest or rest.isspace()):
                own[last] = Comment(line, last, token)
        elif last == line:
            trailing[line] = Comment(line, line, token)
        line = last
    result.anchors = sorted({last + 1 for last in own} | trailing.keys())
    return result


def _safe(text: str) -> str:
    if not text.isascii() or "\r" in text:
        text = _UNSAFE.sub("?", text)
    return text.rstrip().rstrip("\\").rstrip()


def leading(location: Location | None) -> list[Comment]:
    """The comments on lines of their own directly above `location`'s line."""
    if location is None or location.macro is not None:
        return []
    found = comments_of(location.file)
    above = []
    number = location.line - 1
    while number in found.own:
        comment = found.own[number]
        above.append(comment)
        number = comment.first - 1
    return above[::-1]


def trailing(location: Location | None) -> Comment | None:
    """The comment after the code on `location`'s line, if any."""
    if location is None or location.macro is not None:
        return None
    return comments_of(location.file).trailing.get(location.line)


class Anchors:
    """The offsets of a preprocessed text that resolve to a line of `anchors` (a comment
    above it or after its code) outside a macro's expansion: a node that starts anywhere
    else has no comment to print.  `offset in anchors` finds the offset's segment of the
    map and tests the ranges of its anchored lines, worked out the first time a node
    starts in that segment: cheaper than resolving the location of every node printed,
    and nothing is worked out for the segments (a big include's) no printed node is in."""

    def __init__(self, source_map: SourceMap) -> None:
        self._segments = source_map.segments
        self._starts = [segment.start for segment in self._segments]
        self._ranges: dict[int, tuple[list[int], list[int]]] = {}  # by segment index
        self._files: dict[int, list[int]] = {}  # id(file) -> its anchors

    def __contains__(self, offset: int) -> bool:
        index = bisect.bisect_right(self._starts, offset) - 1
        if index < 0:
            index = 0  # an offset before the first segment resolves in it
        ranges = self._ranges.get(index)
        if ranges is None:
            ranges = self._ranges[index] = self._segment_ranges(index)
        starts, ends = ranges
        at = bisect.bisect_right(starts, offset) - 1
        return at >= 0 and offset < ends[at]

    def _anchors(self, file: SourceFile) -> list[int]:
        found = self._files.get(id(file))
        if found is None:
            found = self._files[id(file)] = comments_of(file).anchors
        return found

    def _segment_ranges(self, index: int) -> tuple[list[int], list[int]]:
        """(starts, ends): the sorted ranges [start, end) of segment `index`'s offsets
        that resolve to an anchored line."""
        segments = self._segments
        segment = segments[index]
        low = segment.start if index else 0
        bound = segments[index + 1].start if index + 1 < len(segments) else sys.maxsize
        anchors = self._anchors(segment.file)
        if segment.__class__ is not LineRun:  # one line, or one macro's expansion
            if segment.macro is None and _holds(anchors, segment.line):
                return [low], [bound]
            return [], []
        starts: list[int] = []
        ends: list[int] = []
        lines = segment.line_starts  # type: ignore[union-attr]
        first, last = segment.first, segment.last  # type: ignore[union-attr]
        base = segment.start - lines[first]
        for at in range(bisect.bisect_left(anchors, first + 1), len(anchors)):
            line = anchors[at] - 1  # 0-based, as the run counts
            if line > last:
                break
            begin = low if line == first else base + lines[line]
            end = bound if line == last else min(base + lines[line + 1], bound)
            if begin < end:
                starts.append(begin)
                ends.append(end)
        return starts, ends


def _holds(anchors: list[int], line: int) -> bool:
    at = bisect.bisect_left(anchors, line)
    return at < len(anchors) and anchors[at] == line
