"""C-style preprocessor for the HLSL dialect, with an exact map back to the sources.

Hand-written because every diagnostic the later stages raise must point at the
original file, line and column of its token, through includes, continuations
and macro expansions; pcpp loses columns and files, and is slow.

Files are processed line by line.  Lines that cannot need work (no directive,
no comment opener, no continuation, no identifier naming a macro) are copied as
is, a whole run of them at once with one segment of the source map: that fast
path keeps macro-free code cheap.  What it needs of a file (its lines, where the
lines that are never plain are, the identifiers of each stretch between them) is
a function of the text alone, worked out once per process and text (`_Lines`).
Any other line goes through a scanner that copies verbatim runs and replaces each
outermost macro invocation by its expansion (Prosser's hide-set algorithm),
mapped to the invocation.
"""

from __future__ import annotations

import os
import re
from bisect import bisect_left, bisect_right
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import accumulate
from pathlib import Path
from types import MappingProxyType
from typing import NoReturn, TypeVar

from shadergen.frontend.lexemes import CHARACTER, STRING, lf_lines
from shadergen.util.diagnostics import CompileError, Diagnostic, Note
from shadergen.util.source import LineRun, Location, MacroSite, Segment, SourceFile, SourceMap
from shadergen.util.text_cache import MISSING, TextCache

__all__ = ["PreprocessedSource", "preprocess"]


@dataclass
class PreprocessedSource:
    """What the parser needs (text and map) plus what the driver needs (files, warnings)."""

    text: str
    source_map: SourceMap
    files: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    tested: list[tuple[str, Location]] = field(default_factory=list)  # #ifdef X, defined(X)

    def copy(self) -> PreprocessedSource:
        """The same result with lists of its own (the text and map are never changed)."""
        return PreprocessedSource(self.text, self.source_map, list(self.files),
                                  list(self.diagnostics), list(self.tested))


_NO_DEFINES: Mapping[str, str] = MappingProxyType({})


def preprocess(file: SourceFile, include_dirs: Sequence[str | Path] = (),
               defines: Mapping[str, str] = _NO_DEFINES,
               reuse: bool = False) -> PreprocessedSource:
    """Preprocess `file`; fatal problems raise `CompileError` at their original location.

    `reuse`: the result of an earlier call with the same file text, include folders and
    defines is given again when everything it asked the file system (which files exist,
    real paths, every include's text: `_Facts`) still has the same answer — translating
    several entry points of one file preprocesses it once."""
    key = _run_key(file, include_dirs, defines) if reuse else None
    if key is not None:
        kept = _RUNS.get(key)
        if kept is not MISSING and kept[1].still_hold():  # type: ignore[index]
            return kept[0].copy()  # type: ignore[index]
    pp = _Preprocessor(file, include_dirs)
    pp.define_all(defines)
    pp.run()
    result = PreprocessedSource("".join(pp.out), pp.smap, pp.files, pp.diagnostics, pp.tested)
    if key is not None:
        _RUNS.put(key, (result.copy(), pp.facts), len(file.text) + len(result.text))
    return result


def _run_key(file: SourceFile, include_dirs: Sequence[str | Path],
             defines: Mapping[str, str]) -> tuple | None:
    """What a run depends on besides the file system; None if a define is unhashable."""
    key = (file.path, file.text, tuple(map(str, include_dirs)), tuple(defines.items()))
    try:
        hash(key)
    except TypeError:
        return None
    return key


_Answer = TypeVar("_Answer")


class _Facts:
    """What a run asked the file system, with the answers: the run is a function of its
    inputs and of these, so while every answer stays the same its result does."""

    __slots__ = ("asked",)

    def __init__(self) -> None:
        self.asked: list[tuple[Callable[[str], object], str, object]] = []

    def ask(self, query: Callable[[str], _Answer], path: str) -> _Answer:
        answer = query(path)
        self.asked.append((query, path, answer))
        return answer

    def still_hold(self) -> bool:
        try:
            return all(query(path) == answer for query, path, answer in self.asked)
        except OSError:
            return False


def _is_file(path: str) -> bool | None:
    """`os.path.isfile`, None for a path the system refuses (the search goes on)."""
    try:
        return os.path.isfile(path)
    except (OSError, ValueError):
        return None


_O_PATH: int | None = getattr(os, "O_PATH", None)


def _realpath(path: str) -> str:
    """`os.path.realpath`: on Linux the kernel's name of the opened path (musl's realpath
    does the same), checked to name the same file; a Python walk with a system call
    per path component otherwise, four times slower."""
    if _O_PATH is None:  # not Linux
        return os.path.realpath(path)
    try:
        fd = os.open(path, _O_PATH)
    except (OSError, ValueError):  # a path that does not exist (realpath still answers)
        return os.path.realpath(path)
    try:
        real = os.readlink(f"/proc/self/fd/{fd}")
        if os.path.samestat(os.stat(real), os.fstat(fd)):
            return real
    except OSError:  # no /proc, or the file went away (" (deleted)")
        pass
    finally:
        os.close(fd)
    return os.path.realpath(path)


def _read_text(path: str) -> str:
    """An include's text, as a module-level function: `_Facts` records it as a question
    (its answer then) and asks it again to tell whether a kept run still holds."""
    return SourceFile.read(path).text


_RUNS: TextCache[tuple[PreprocessedSource, _Facts]] = TextCache(1 << 21)  # texts' characters


# --- lexical helpers -------------------------------------------------------------------------

_WS = " \t\f\v"
_DIGITS = frozenset("0123456789")
_IDCHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_") | _DIGITS
_EMPTY: frozenset[str] = frozenset()
_BUILTINS = ("__LINE__", "__FILE__")
_CONDITIONALS = frozenset(("if", "ifdef", "ifndef", "elif", "elifdef", "elifndef", "else",
                           "endif"))
_TAKING, _WAITING, _DONE, _DEAD = range(4)
_MAX_TOKENS = 1 << 20
_MAX_STEPS = 100_000  # macro expansions in one outermost invocation
_MAX_INCLUDE_DEPTH = 200
_MASK = (1 << 64) - 1
_SIGN = 1 << 63

# A string or character literal, escapes included (`lexemes.py`)
_QUOTED = f"{STRING}|{CHARACTER}"

# One preprocessing token (or the whitespace/comment before one).  `op` ends in `.`, so
# every character lexes: a stray quote, a NUL or a non-ASCII letter is a one-char token.
_TOKEN_RE = re.compile(rf"""
    (?P<ws>[ \t\f\v\r\n]+)
  | (?P<cm>//[^\n]*|/\*.*?\*/)
  | (?P<ucm>/\*)
  | (?P<id>[A-Za-z_]\w*)
  | (?P<num>\.?\d(?:[eEpP][+-]|[\w.])*)
  | (?P<str>{_QUOTED})
  | (?P<op>\.\.\.|<<=|>>=|->|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||[-+*/%&|^=!]=|\#\#|::|.)
""", re.X | re.S | re.A)

# What the text scanner must look at; everything between matches is copied verbatim.
_SCAN_RE = re.compile(rf"""
    (?P<id>[A-Za-z_]\w*)
  | (?P<num>\.?\d(?:[eEpP][+-]|[\w.])*)
  | (?P<str>{_QUOTED})
  | (?P<cm>//[^\n]*|/\*.*?\*/)
  | (?P<ucm>/\*)
  | (?P<brace>\}})
""", re.X | re.S | re.A)

_COMMENT_RE = re.compile(rf"""
    {_QUOTED} | // | /\*
""", re.X | re.S)
_SKIP_RE = re.compile(r"(?:[ \t\f\v\n]+|//[^\n]*|/\*.*?\*/)*", re.S)
_WS_RE = re.compile(r"[ \t\f\v\n]*")
_IDENT_RE = re.compile(r"[A-Za-z_]\w*", re.A)
_DIGITS_RE = re.compile(r"[0-9]+", re.A)
_INT_RE = re.compile(r"""
    (?: 0[xX](?P<hex>[0-9a-fA-F]+) | 0[bB](?P<bin>[01]+) | (?P<oct>0[0-7]*) | (?P<dec>[1-9][0-9]*) )
    (?P<suffix>[uU](?:ll|LL|[lL])? | (?:ll|LL|[lL])[uU]?)?
    \Z
""", re.X | re.A)
# Two-character starts of longer punctuators (or comments): must stay apart when spliced.
_GLUE = frozenset(("++", "--", "+=", "-=", "->", "<<", ">>", "<=", ">=", "==", "!=", "&&", "||",
                   "&=", "|=", "^=", "*=", "/=", "%=", "##", "::", "//", "/*", ".."))
_ESCAPES = {"n": 10, "t": 9, "r": 13, "0": 0, "a": 7, "b": 8, "f": 12, "v": 11, "\\": 92,
            "'": 39, '"': 34, "?": 63, "e": 27}


class _Tok:
    """A preprocessing token: `hs` is its hide set, `pos` a global offset in its line."""

    __slots__ = ("kind", "text", "space", "hs", "pos")

    def __init__(self, kind: str, text: str, space: bool, hs: frozenset[str], pos: int) -> None:
        self.kind = kind
        self.text = text
        self.space = space
        self.hs = hs
        self.pos = pos

    def __repr__(self) -> str:
        return f"_Tok({self.kind}, {self.text!r})"


_PASTE = _Tok("paste", "##", False, _EMPTY, -1)
_PLACEMARKER = _Tok("pm", "", False, _EMPTY, -1)


class _Line:
    """A logical line (continuations joined) with marks mapping offsets to physical places.

    `text` is the current chunk; a macro invocation whose arguments run on can move
    to a later physical line (`advance_to`), so offsets in marks and tokens are global:
    `base` is the global offset of `text[0]`.
    """

    __slots__ = ("text", "base", "offs", "rows", "cols", "next")

    def __init__(self, text: str, offs: list[int], rows: list[int], cols: list[int],
                 nxt: int) -> None:
        self.text = text
        self.base = 0
        self.offs = offs
        self.rows = rows
        self.cols = cols
        self.next = nxt

    def at(self, off: int) -> tuple[int, int]:
        """Physical (line, column) of local offset `off`."""
        return self.at_global(off + self.base)

    def at_global(self, pos: int) -> tuple[int, int]:
        k = max(bisect_right(self.offs, pos) - 1, 0)
        return self.rows[k], self.cols[k] + pos - self.offs[k]

    def advance_to(self, lines: list[str], j: int) -> None:
        """Continue with the logical line starting at index `j`, dropping the current chunk."""
        nl = _logical(lines, j)
        self.base += len(self.text) + 1
        base = self.base
        self.offs.extend(base + o for o in nl.offs)
        self.rows.extend(nl.rows)
        self.cols.extend(nl.cols)
        self.text = nl.text
        self.next = nl.next

    def close_comment(self, pos: int, lines: list[str]) -> bool:
        """Replace the comment opened at local `pos` and closed on a later line by one space.

        The text after the closing `*/` joins this line, so a comment inside a
        directive or macro arguments never leaves us in the middle of a comment.
        """
        j = self.next
        while j < len(lines):
            nl = _logical(lines, j)
            end = nl.text.find("*/")
            if end < 0:
                j = nl.next
                continue
            g = pos + self.base
            k = bisect_right(self.offs, g)
            del self.offs[k:], self.rows[k:], self.cols[k:]
            tail = end + 2
            row, col = nl.at(tail)
            self.offs.append(g + 1)
            self.rows.append(row)
            self.cols.append(col)
            for o, r, c in zip(nl.offs, nl.rows, nl.cols, strict=True):
                if o > tail:
                    self.offs.append(g + 1 + o - tail)
                    self.rows.append(r)
                    self.cols.append(c)
            self.text = self.text[:pos] + " " + nl.text[tail:]
            self.next = nl.next
            return True
        return False


def _logical(lines: list[str], i: int) -> _Line:
    """The logical line starting at physical index `i`: backslash-newlines removed."""
    line = lines[i]
    if line[-1:] != "\\":
        return _Line(line, [0], [i + 1], [1], i + 1)
    texts: list[str] = []
    offs: list[int] = []
    rows: list[int] = []
    total = 0
    n = len(lines)
    while True:
        offs.append(total)
        rows.append(i + 1)
        i += 1
        if line[-1:] != "\\":
            texts.append(line)
            break
        texts.append(line[:-1])
        total += len(line) - 1
        if i >= n:
            break
        line = lines[i]
    return _Line("".join(texts), offs, rows, [1] * len(offs), i)


def _split_lines(text: str) -> list[str]:
    """Physical lines without endings; CRLF, CR and LF all end a line."""
    lines = lf_lines(text).split("\n")
    if lines[-1] == "":
        lines.pop()
    if lines and lines[0][:1] == "\ufeff":
        # A space keeps every column where it was and lets a directive start line 1.
        lines[0] = " " + lines[0][1:]
    return lines


def _clean(text: str) -> tuple[str, int]:
    """`text` with comments blanked to spaces (offsets kept), and where an open `/*` starts."""
    if "/" not in text:
        return text, -1
    parts: list[str] = []
    last = pos = 0
    search = _COMMENT_RE.search
    while True:
        m = search(text, pos)
        if m is None:
            break
        token = m.group()
        start = m.start()
        if token == "//":
            parts += (text[last:start], " " * (len(text) - start))
            return "".join(parts), -1
        if token == "/*":
            end = text.find("*/", m.end())
            if end < 0:
                parts += (text[last:start], " " * (len(text) - start))
                return "".join(parts), start
            parts += (text[last:start], " " * (end + 2 - start))
            last = pos = end + 2
            continue
        pos = m.end()
    parts.append(text[last:])
    return "".join(parts), -1


def _open_comment(text: str, pos: int) -> int:
    """Where a `/*` left open at the end of `text` starts, or -1."""
    search = _COMMENT_RE.search
    while True:
        m = search(text, pos)
        if m is None:
            return -1
        token = m.group()
        if token == "//":
            return -1
        if token == "/*":
            end = text.find("*/", m.end())
            if end < 0:
                return m.start()
            pos = end + 2
        else:
            pos = m.end()


def _lex(text: str, pos: int) -> list[_Tok]:
    """Tokens of comment-free text from `pos` on, each with its offset."""
    toks: list[_Tok] = []
    space = False
    match = _TOKEN_RE.match
    n = len(text)
    while pos < n:
        m = match(text, pos)
        kind = m.lastgroup or "op"
        pos = m.end()
        if kind == "ws" or kind == "cm":
            space = True
            continue
        if kind == "ucm":
            kind = "op"
        toks.append(_Tok(kind, m.group(), space, _EMPTY, m.start()))
        space = False
    return toks


def _find_paren(lines: list[str], j: int, in_comment: bool) -> tuple[int, int] | None:
    """(line index, offset) of a `(` that is the next significant character from line `j`."""
    n = len(lines)
    while j < n:
        nl = _logical(lines, j)
        text = nl.text
        p = 0
        if in_comment:
            end = text.find("*/")
            if end < 0:
                j = nl.next
                continue
            p = end + 2
            in_comment = False
        elif text.lstrip(_WS)[:1] == "#":
            return None
        p = _SKIP_RE.match(text, p).end()
        if p < len(text):
            if not text.startswith("/*", p):
                return (j, p) if text[p] == "(" else None
            in_comment = True
        j = nl.next
    return None


def _glues(a: str, b: str) -> bool:
    """Would characters `a` and `b` side by side lex differently than with a space between?"""
    if a in _IDCHARS:
        return b in _IDCHARS or (b == "." and a in _DIGITS)
    if a == ".":
        return b in _DIGITS or b == "."
    return a + b in _GLUE


def _glues_tokens(prev: _Tok, tok: _Tok) -> bool:
    """Token-aware `_glues`: `x.y` stays as written, `1` then `.5` does not merge."""
    a = prev.text[-1:]
    b = tok.text[:1]
    if a in _IDCHARS:
        if b in _IDCHARS:
            return True
        if b == ".":
            return prev.kind == "num"
        return b in "+-" and prev.kind == "num" and a in "eEpP"
    if a == ".":
        return b in _DIGITS or b == "."
    return a + b in _GLUE


def _spell(toks: Iterable[_Tok]) -> str:
    """Tokens back to text: a space where there was one, or where tokens would merge."""
    parts: list[str] = []
    prev: _Tok | None = None
    for tok in toks:
        if prev is not None and (tok.space or _glues_tokens(prev, tok)):
            parts.append(" ")
        parts.append(tok.text)
        prev = tok
    return "".join(parts)


def _stringize(toks: list[_Tok]) -> str:
    """The `#param` operator: spelling with single spaces, quotes and backslashes escaped."""
    parts: list[str] = []
    for k, tok in enumerate(toks):
        if k and tok.space:
            parts.append(" ")
        text = tok.text
        if tok.kind == "str":
            text = text.replace("\\", "\\\\").replace('"', '\\"')
        parts.append(text)
    return '"' + "".join(parts) + '"'


def _string_literal(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _unquote(literal: str) -> str:
    """The value of a simple string literal (for `#line` file names)."""
    body = literal[1:-1]
    return re.sub(r"\\(.)", lambda m: m.group(1), body, flags=re.S)


def _header_name(spec: str) -> tuple[str, bool, str] | None:
    """(name, angled, rest) of `"x"` or `<x>` at the start of `spec`."""
    if spec[:1] == '"':
        end = spec.find('"', 1)
        return None if end < 0 else (spec[1:end], False, spec[end + 1:])
    if spec[:1] == "<":
        end = spec.find(">", 1)
        return None if end < 0 else (spec[1:end], True, spec[end + 1:])
    return None


_UNKNOWN = object()
_LINES_BUDGET = 1 << 21  # characters of texts whose `_Lines` are kept (they weigh ~12x)
_PATTERNS_KEPT = 512  # name sets whose search patterns are kept
_SEARCHED_NAMES = 32  # more macro names in a stretch: its lines are tested one by one
_FOUND_ONE_BY_ONE = 4  # so few macro names in a stretch: each is found by `str.find`
_FEW_MACROS = 12  # so few defined: each is looked for, the stretch's names are not read


class _Lines:
    """A text's physical lines, for the fast path that copies runs of them whole.

    `joined` is the lines, each ended by one newline (what the fast path copies,
    sliced by `starts`, which has one entry more than there are lines); `special`
    the sorted indices of the lines that are never plain (a directive, a `/*` or a
    trailing backslash).  A *stretch* is the run of lines between two special
    ones; `names(k)` the identifiers of stretch k, so one set test tells whether a
    stretch may name a macro.  Everything here depends on the text alone.
    """

    __slots__ = ("lines", "joined", "starts", "special", "_names", "_guard")

    def __init__(self, text: str) -> None:
        lines = _split_lines(text)
        self.lines = lines
        self.joined = joined = "\n".join(lines) + "\n" if lines else ""
        self.starts = starts = [0, *accumulate(map((1).__add__, map(len, lines)))]
        special: set[int] = set()
        for needle in ("#", "/*", "\\\n"):
            pos = joined.find(needle)
            while pos >= 0:
                index = bisect_right(starts, pos) - 1
                if needle != "#" or lines[index].lstrip(_WS)[:1] == "#":
                    special.add(index)
                pos = joined.find(needle, pos + 1)
        self.special = sorted(special)
        self._names: dict[int, frozenset[str]] = {}
        self._guard: object = _UNKNOWN

    def stretch(self, i: int) -> tuple[int, int]:
        """(k, end): the stretch line `i` is in and the index of the special line that
        ends it (or the line count); `end == i` if line `i` is special."""
        k = bisect_left(self.special, i)
        return k, self.special[k] if k < len(self.special) else len(self.lines)

    def names(self, k: int) -> frozenset[str]:
        found = self._names.get(k)
        if found is None:
            first = self.special[k - 1] + 1 if k else 0
            last = self.special[k] if k < len(self.special) else len(self.lines)
            found = frozenset(_IDENT_RE.findall(self.joined, self.starts[first],
                                                self.starts[last]))
            self._names[k] = found
        return found

    def guard(self) -> str | None:
        if self._guard is _UNKNOWN:
            self._guard = _include_guard(self.lines)
        return self._guard  # type: ignore[return-value]


_LINES: TextCache[_Lines] = TextCache(_LINES_BUDGET)


def _lines_of(text: str) -> _Lines:
    """The text's `_Lines`, from a per-process cache keyed by the text itself."""
    found = _LINES.get(text)
    if found is MISSING:
        found = _Lines(text)
        _LINES.put(text, found, len(text))
    return found  # type: ignore[return-value]


_HIT_PATTERNS: dict[frozenset[str], Callable[..., re.Match[str] | None]] = {}


def _first_name(names: frozenset[str], text: str, pos: int, end: int) -> int:
    """Where the first of `names` stands as a whole identifier in `text[pos:end]`, or -1.

    The regex (cached: few sets recur) ends with the look-ahead only: one that began
    with a look-behind could not skip ahead to the names' first letters, and is five
    times slower; the character before is tested here."""
    search = _HIT_PATTERNS.get(names)
    if search is None:
        if len(_HIT_PATTERNS) >= _PATTERNS_KEPT:
            _HIT_PATTERNS.clear()
        alternatives = "|".join(re.escape(name) for name in sorted(names))
        search = _HIT_PATTERNS[names] = re.compile(
            rf"(?:{alternatives})(?![A-Za-z0-9_])").search
    while (found := search(text, pos, end)) is not None:
        at = found.start()
        if at == 0 or text[at - 1] not in _IDCHARS:
            return at
        pos = at + 1
    return -1


class _NextNames:
    """Where each of a few names next stands whole in one stretch, found by `str.find`
    and kept while the search moves forward through the stretch: compiling a regex for a
    set of names costs ~80 us, and reading all of a stretch's names more than looking for
    a few.  A search that starts before the last one (the same text included again, or
    another file of the same text) starts afresh: what was kept says nothing about the
    part before."""

    __slots__ = ("key", "next", "pos", "end")

    def __init__(self) -> None:
        self.key: object = None
        self.next: dict[str, int] = {}  # -1: not in the rest of the stretch
        self.pos = self.end = -1

    def first(self, key: object, names: Iterable[str], text: str, pos: int, end: int) -> int:
        """The first place in `text[pos:end]` where one of `names` stands whole, or -1;
        `key` names the stretch and the names (`end` is the stretch's)."""
        if key != self.key or pos < self.pos or end != self.end:
            self.key, self.next, self.end = key, {}, end
        self.pos = pos
        kept = self.next
        first = -1
        for name in names:
            at = kept.get(name, -2)
            if at == -2 or 0 <= at < pos:
                at = kept[name] = _whole_name(name, text, pos, end)
            if at >= 0 and (first < 0 or at < first):
                first = at
        return first


def _whole_name(name: str, text: str, pos: int, end: int) -> int:
    """Where `name` first stands as a whole identifier in `text[pos:end]`, or -1.

    After a few places where it is only part of a longer identifier (a one-letter macro
    such as `S` is in most of them), `_first_name`'s regex steps over the rest: `str.find`
    would stop at each in Python."""
    size = len(name)
    misses = 0
    while (at := text.find(name, pos, end)) >= 0:
        after = at + size
        if (at == 0 or text[at - 1] not in _IDCHARS) and (
                after >= end or text[after] not in _IDCHARS):
            return at
        misses += 1
        if misses > _FIND_MISSES:
            return _first_name(frozenset((name,)), text, at + 1, end)
        pos = at + 1
    return -1


_FIND_MISSES = 8  # places inside longer identifiers `_whole_name` steps over by `str.find`


# --- #if expressions -------------------------------------------------------------------------

_PRECEDENCE = {"*": 10, "/": 10, "%": 10, "+": 9, "-": 9, "<<": 8, ">>": 8, "<": 7, "<=": 7,
               ">": 7, ">=": 7, "==": 6, "!=": 6, "&": 5, "^": 4, "|": 3, "&&": 2, "||": 1}

_Value = tuple[int, bool]  # (value, unsigned) with C's 64-bit intmax_t/uintmax_t semantics


def _wrap(value: int, unsigned: bool) -> int:
    value &= _MASK
    return value - (1 << 64) if not unsigned and value & _SIGN else value


def _int_literal(text: str) -> _Value | None:
    m = _INT_RE.match(text)
    if m is None:
        return None
    if m.group("hex"):
        value = int(m.group("hex"), 16)
    elif m.group("bin"):
        value = int(m.group("bin"), 2)
    elif m.group("oct"):
        value = int(m.group("oct"), 8)
    else:
        value = int(m.group("dec"))
    if value > _MASK:
        return None
    suffix = m.group("suffix") or ""
    return value, "u" in suffix.lower() or value >= _SIGN


def _char_literal(text: str) -> _Value | None:
    body = text[1:-1]
    values: list[int] = []
    k = 0
    while k < len(body):
        ch = body[k]
        k += 1
        if ch != "\\":
            values.append(ord(ch))
            continue
        if k >= len(body):
            return None
        esc = body[k]
        k += 1
        if esc == "x":
            m = re.match(r"[0-9a-fA-F]+", body[k:])
            if m is None:
                return None
            values.append(int(m.group(), 16) & 0xFFFFFFFF)
            k += m.end()
        elif esc in "01234567":
            m = re.match(r"[0-7]{0,2}", body[k:])
            values.append(int(esc + m.group(), 8) if m else int(esc, 8))
            k += m.end() if m else 0
        else:
            values.append(_ESCAPES.get(esc, ord(esc)))
    if not values:
        return None
    if len(values) == 1:
        return values[0], False
    value = 0
    for v in values:
        value = ((value << 8) | (v & 0xFF)) & 0xFFFFFFFF
    return value, False


class _IfExpr:
    """Precedence-climbing evaluator; `live` is False in unevaluated operands (no div-by-0)."""

    def __init__(self, toks: list[_Tok], fail: Callable[[_Tok | None, str], NoReturn]) -> None:
        self.toks = toks
        self.i = 0
        self.fail = fail

    def evaluate(self) -> int:
        value = self.conditional(True)
        if self.i < len(self.toks):
            self.fail(self.toks[self.i], "invalid #if expression")
        return value[0]

    def peek_op(self) -> str | None:
        if self.i < len(self.toks):
            tok = self.toks[self.i]
            if tok.kind == "op":
                return tok.text
        return None

    def current(self) -> _Tok | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def conditional(self, live: bool) -> _Value:
        cond = self.binary(1, live)
        if self.peek_op() != "?":
            return cond
        self.i += 1
        a = self.conditional(live and cond[0] != 0)
        if self.peek_op() != ":":
            self.fail(self.current(), "invalid #if expression")
        self.i += 1
        b = self.conditional(live and cond[0] == 0)
        unsigned = a[1] or b[1]
        return _wrap(a[0] if cond[0] else b[0], unsigned), unsigned

    def binary(self, min_prec: int, live: bool) -> _Value:
        lhs = self.unary(live)
        while True:
            op = self.peek_op()
            prec = _PRECEDENCE.get(op) if op else None
            if prec is None or prec < min_prec:
                return lhs
            tok = self.toks[self.i]
            self.i += 1
            if op == "&&":
                rhs = self.binary(prec + 1, live and lhs[0] != 0)
                lhs = int(lhs[0] != 0 and rhs[0] != 0), False
            elif op == "||":
                rhs = self.binary(prec + 1, live and lhs[0] == 0)
                lhs = int(lhs[0] != 0 or rhs[0] != 0), False
            else:
                lhs = self.apply(op, lhs, self.binary(prec + 1, live), live, tok)

    def unary(self, live: bool) -> _Value:
        tok = self.current()
        if tok is None:
            self.fail(None, "invalid #if expression")
        self.i += 1
        if tok.kind == "op":
            op = tok.text
            if op in ("+", "-", "!", "~"):
                value, unsigned = self.unary(live)
                if op == "-":
                    return _wrap(-value, unsigned), unsigned
                if op == "~":
                    return _wrap(~value, unsigned), unsigned
                if op == "!":
                    return int(value == 0), False
                return value, unsigned
            if op == "(":
                value = self.conditional(live)
                if self.peek_op() != ")":
                    self.fail(self.current(), "invalid #if expression")
                self.i += 1
                return value
        elif tok.kind == "num":
            literal = _int_literal(tok.text)
            if literal is not None:
                return literal
        elif tok.kind == "id":
            return 0, False
        elif tok.kind == "str" and tok.text[:1] == "'":
            literal = _char_literal(tok.text)
            if literal is not None:
                return literal
        self.fail(tok, "invalid #if expression")

    def apply(self, op: str, a: _Value, b: _Value, live: bool, tok: _Tok) -> _Value:
        if op in ("<<", ">>"):
            value, unsigned = a
            count = b[0]
            if count < 0:
                op = ">>" if op == "<<" else "<<"
                count = -count
            if op == "<<":
                result = 0 if count >= 64 else value << count
            else:
                result = (-1 if value < 0 else 0) if count >= 64 else value >> count
            return _wrap(result, unsigned), unsigned
        unsigned = a[1] or b[1]
        x = a[0] & _MASK if unsigned else a[0]
        y = b[0] & _MASK if unsigned else b[0]
        if op in ("/", "%"):
            if y == 0:
                if live:
                    self.fail(tok, "division by zero in #if")
                return 0, unsigned
            quotient = abs(x) // abs(y)
            if (x < 0) != (y < 0):
                quotient = -quotient
            result = quotient if op == "/" else x - y * quotient
        elif op == "*":
            result = x * y
        elif op == "+":
            result = x + y
        elif op == "-":
            result = x - y
        elif op == "&":
            result = x & y
        elif op == "|":
            result = x | y
        elif op == "^":
            result = x ^ y
        else:
            compare = {"<": x < y, "<=": x <= y, ">": x > y, ">=": x >= y, "==": x == y,
                       "!=": x != y}
            return int(compare[op]), False
        return _wrap(result, unsigned), unsigned


# --- preprocessor state ----------------------------------------------------------------------

class _Macro:
    """A definition: `params` is None for object-like; `pidx[k]` is body[k]'s parameter index."""

    __slots__ = ("name", "params", "variadic", "body", "pidx", "definition", "builtin",
                 "has_paste", "site")

    def __init__(self, name: str, params: tuple[str, ...] | None, variadic: bool,
                 body: list[_Tok], definition: Location | None, builtin: bool = False) -> None:
        self.name = name
        self.params = params
        self.variadic = variadic
        self.body = body
        index = {p: k for k, p in enumerate(params or ())}
        self.pidx = [index.get(t.text, -1) if t.kind == "id" else -1 for t in body]
        self.definition = definition
        self.builtin = builtin
        self.has_paste = any(t.kind == "op" and t.text == "##" for t in body)
        self.site = MacroSite(name, definition)

    def same_as(self, other: _Macro) -> bool:
        """C's rule for a harmless redefinition: same parameters, same tokens and spacing."""
        if (self.params != other.params or self.variadic != other.variadic
                or len(self.body) != len(other.body)):
            return False
        return all(a.text == b.text and (k == 0 or a.space == b.space)
                   for k, (a, b) in enumerate(zip(self.body, other.body, strict=True)))


class _Cond:
    """One open `#if` group: where it started, whether a branch is live or was taken."""

    __slots__ = ("kind", "loc", "state", "else_loc")

    def __init__(self, kind: str, loc: Location, state: int) -> None:
        self.kind = kind
        self.loc = loc
        self.state = state
        self.else_loc: Location | None = None


class _FileState:
    """A file on the include stack; `delta`/`pname` hold what `#line` asked to report."""

    __slots__ = ("file", "path", "real", "text", "lines", "index", "conds", "in_comment",
                 "comment_loc", "delta", "pname")

    def __init__(self, file: SourceFile, path: str, real: str, text: _Lines) -> None:
        self.file = file
        self.path = path
        self.real = real
        self.text = text
        self.lines = text.lines
        self.index = 0
        self.conds: list[_Cond] = []
        self.in_comment = False
        self.comment_loc: Location | None = None
        self.delta: int | None = None
        self.pname = file.path

    @property
    def live(self) -> bool:
        return not self.conds or self.conds[-1].state == _TAKING


class _Ctx:
    """Where an expansion happens: for error locations, `__LINE__`, and `defined` in #if.

    `where` is the invocation (or directive) itself; a text run gives (row, col)
    and the Location is only built if an error needs it.
    """

    __slots__ = ("st", "ln", "_where", "line", "in_if")

    def __init__(self, st: _FileState | None, ln: _Line | None,
                 where: Location | tuple[int, int] | None, line: int, in_if: bool) -> None:
        self.st = st
        self.ln = ln
        self._where = where
        self.line = line
        self.in_if = in_if

    @property
    def where(self) -> Location | None:
        where = self._where
        if isinstance(where, tuple):
            st = self.st
            assert st is not None
            presumed = None if st.delta is None else (st.pname, where[0] + st.delta)
            where = self._where = Location(st.file, where[0], where[1], None, presumed)
        return where


class _Stream:
    """Source tokens after a macro name in text, pulled only when an invocation needs them."""

    __slots__ = ("pp", "st", "ln", "pos", "read")

    def __init__(self, pp: _Preprocessor, st: _FileState, ln: _Line, pos: int) -> None:
        self.pp = pp
        self.st = st
        self.ln = ln
        self.pos = pos
        self.read = False  # did the expansion look at what follows the invocation?

    def next(self) -> _Tok | None:
        """The next token, reading on to following lines; None at end of file."""
        self.read = True
        ln = self.ln
        lines = self.st.lines
        space = False
        while True:
            text = ln.text
            if self.pos >= len(text):
                if ln.next >= len(lines):
                    return None
                ln.advance_to(lines, ln.next)
                self.pos = 0
                space = True
                continue
            m = _TOKEN_RE.match(text, self.pos)
            kind = m.lastgroup or "op"
            if kind == "ws" or kind == "cm":
                space = True
                self.pos = m.end()
                continue
            if kind == "ucm":
                if not ln.close_comment(self.pos, lines):
                    self.pp.fail("unterminated /* comment", self.pp.loc(self.st, ln, self.pos))
                continue
            self.pos = m.end()
            return _Tok(kind, m.group(), space, _EMPTY, m.start() + ln.base)

    def peek_paren(self) -> bool:
        """Is `(` the next token?  If it is on a later line, move there (nothing between)."""
        self.read = True
        ln = self.ln
        text = ln.text
        p = _SKIP_RE.match(text, self.pos).end()
        if p < len(text) and not text.startswith("/*", p):
            return text[p] == "("
        found = _find_paren(self.st.lines, ln.next, p < len(text))
        if found is None:
            return False
        ln.advance_to(self.st.lines, found[0])
        self.pos = found[1]
        return True


class _Preprocessor:
    def __init__(self, file: SourceFile, include_dirs: Sequence[str | Path]) -> None:
        self.main = file
        self.include_dirs = [str(d) for d in include_dirs]
        self.main_dir = os.path.dirname(file.path)
        self._roots: list[str] | None = None
        self._real_folders: dict[str, str] = {}
        self.macros: dict[str, _Macro] = {
            name: _Macro(name, None, False, [], None, builtin=True) for name in _BUILTINS}
        self.diagnostics: list[Diagnostic] = []
        self.tested: list[tuple[str, Location]] = []  # names conditionals test for definition
        self.in_keywords = False  # inside a surface's Keywords block (README "Keywords")
        self.out: list[str] = []
        self.n = 0
        self.smap = SourceMap()
        self.files: list[str] = []
        self.stack: list[_FileState] = []
        self.once: set[str] = set()
        self.cache: dict[str, tuple[SourceFile, _Lines]] = {}
        self.steps = 0
        self.pushed = False
        self.facts = _Facts()  # what the run asked the file system (`preprocess`'s reuse)
        # The spelling of object-like macros expanded in text, while the definitions stay
        # the same: a macro used on many lines (a root signature, a constant) is expanded
        # once.  Only kept when the expansion read nothing after the name and used no
        # `__LINE__`/`__FILE__` (`in_place`).
        self.spelled: dict[str, str] = {}
        self.in_place = False
        # The macro names (and `Keywords`) each stretch of a text names, while the
        # definitions stay the same: a stretch is searched again after each line that
        # names one, and intersecting it with the macro table each time grew with both.
        self.stretch_hits: dict[tuple[_Lines, int], frozenset[str]] = {}
        self.next_names = _NextNames()  # where a few names are next found in one stretch
        self.table_version = 0  # bumped at each change of the macro table

    # -- real paths (`#pragma once`, include cycles, the include-directory check)

    @property
    def roots(self) -> list[str]:
        """The real main folder and include folders (worked out at the first include)."""
        if self._roots is None:
            self._roots = [self.real_folder(self.main_dir or "."),
                           *(self.real_folder(d) for d in self.include_dirs)]
        return self._roots

    def real_folder(self, folder: str) -> str:
        """`os.path.realpath(folder)`, once per folder and run (it costs a system call per
        path component)."""
        found = self._real_folders.get(folder)
        if found is None:
            found = self._real_folders[folder] = self.facts.ask(_realpath, folder)
        return found

    def real_path(self, path: str) -> str:
        """`os.path.realpath` of an existing file: a file that is no symbolic link is an
        entry of its folder's real path."""
        folder, name = os.path.split(path)
        if name not in ("", ".", "..") and not self.facts.ask(os.path.islink, path):
            return os.path.join(self.real_folder(folder or "."), name)
        return self.facts.ask(_realpath, path)

    # -- errors and locations

    def fail(self, message: str, where: Location | None,
             notes: Iterable[Note] = ()) -> NoReturn:
        raise CompileError(Diagnostic.error(message, where, notes))

    def warn(self, message: str, where: Location | None) -> None:
        self.diagnostics.append(Diagnostic.warning(message, where))

    def location(self, st: _FileState, row: int, col: int) -> Location:
        presumed = None if st.delta is None else (st.pname, row + st.delta)
        return Location(st.file, row, col, None, presumed)

    def loc(self, st: _FileState, ln: _Line, off: int) -> Location:
        row, col = ln.at(off)
        return self.location(st, row, col)

    def at(self, ctx: _Ctx, pos: int) -> Location | None:
        """Location of a token's global offset, or the expansion's own place."""
        if pos >= 0 and ctx.st is not None and ctx.ln is not None:
            row, col = ctx.ln.at_global(pos)
            return self.location(ctx.st, row, col)
        return ctx.where

    def reported_line(self, st: _FileState, row: int) -> int:
        return row if st.delta is None else row + st.delta

    # -- driver

    def define_all(self, defines: Mapping[str, str]) -> None:
        """Command-line macros, as `-D` gives them: {"NAME": "VAL"}, a value of None meaning
        "1"; a key still in `NAME=VAL` form is split; keys like `F(x)` are function-like.
        """
        for key, value in defines.items():
            name = str(key)
            if "=" in name:
                name, _, value = name.partition("=")
            elif value is None:
                value = "1"
            text, open_ = _clean(f"{name} {value}".replace("\r", " ").replace("\n", " "))
            if open_ >= 0:
                self.fail("unterminated /* comment", None)
            self.define(text, 0, None, None, None)

    def run(self) -> None:
        file = self.main
        path = file.path
        real = self.real_path(path) if self.facts.ask(os.path.exists, path) else path
        text = _lines_of(file.text)
        self.cache[real] = (file, text)
        self.files.append(real)
        self.smap.add_file(file)
        self.stack.append(_FileState(file, path, real, text))
        while self.stack:
            st = self.stack[-1]
            if st.index < len(st.lines):
                self.pushed = False
                self.process(st)
                if self.pushed:
                    continue
            self.finish(st)

    def finish(self, st: _FileState) -> None:
        if st.in_comment:
            self.fail("unterminated /* comment", st.comment_loc)
        if st.conds:
            cond = st.conds[-1]
            self.fail(f"unterminated #{cond.kind}", cond.loc)
        self.stack.pop()

    def process(self, st: _FileState) -> None:
        """Run through `st` until its end or until an `#include` pushes another file."""
        lines = st.lines
        text = st.text
        n = len(lines)
        i = st.index
        while i < n:
            if st.in_comment:
                i = self.comment_lines(st, i)
                continue
            k, end = text.stretch(i)
            if i < end:
                if not st.live:
                    i = end
                    continue
                if not self.in_keywords:
                    hit = self.first_named(text, k, i, end)
                    if hit > i:
                        self.copy_lines(st, i, hit)
                        i = hit
                    if i == end:
                        continue
                i = self.text_line(st, i, 0)
            elif self.is_directive(lines[i]):
                i = self.directive(st, i)
                if self.pushed:
                    break
            elif st.live:
                i = self.text_line(st, i, 0)
            else:
                i = self.skip_line(st, i, 0)
        st.index = i

    def first_named(self, text: _Lines, k: int, i: int, end: int) -> int:
        """The first of lines `i..end-1` (in stretch `k`) that may name a macro or open a
        surface's `Keywords` block, or `end`: the lines before it need no work.  With few
        macros defined each is looked for; else the stretch's names tell which it names."""
        macros = self.macros
        starts, joined = text.starts, text.joined
        if len(macros) < _FEW_MACROS:
            names: Iterable[str] = (*macros, "Keywords")
            key: object = (text, k, self.table_version)
        else:
            hits = self.stretch_hits.get((text, k))
            if hits is None:  # once per stretch while the macros stay the same
                hits = frozenset(n for n in text.names(k) if n in macros or n == "Keywords")
                self.stretch_hits[(text, k)] = hits
            if not hits:
                return end
            if len(hits) > _SEARCHED_NAMES:  # an alternation of many names is slow to search
                return next((j for j in range(i, end) if not hits.isdisjoint(
                    _IDENT_RE.findall(joined, starts[j], starts[j + 1]))), end)
            if len(hits) > _FOUND_ONE_BY_ONE:
                found = _first_name(hits, joined, starts[i], starts[end])
                return end if found < 0 else bisect_right(starts, found) - 1
            names, key = hits, (text, k, self.table_version)
        found = self.next_names.first(key, names, joined, starts[i], starts[end])
        return end if found < 0 else bisect_right(starts, found) - 1

    def copy_lines(self, st: _FileState, i: int, end: int) -> None:
        """Copy lines `i..end-1` as they are, with one segment for all of them."""
        text = st.text
        starts = text.starts
        presumed = None if st.delta is None else (st.pname, st.delta)
        self.smap.add(LineRun(self.n, st.file, starts, i, end - 1, presumed))
        self.out.append(text.joined[starts[i]:starts[end]])
        self.n += starts[end] - starts[i]

    @staticmethod
    def is_directive(line: str) -> bool:
        stripped = line.lstrip(_WS)
        if stripped[:1] == "#":
            return True
        if stripped[:2] == "/*":
            return _clean(stripped)[0].lstrip(_WS)[:1] == "#"
        return False

    def comment_lines(self, st: _FileState, i: int) -> int:
        """Lines inside a block comment: copied (or skipped) up to the one that closes it."""
        lines = st.lines
        live = st.live
        while i < len(lines):
            line = lines[i]
            end = line.find("*/")
            if end >= 0:
                st.in_comment = False
                return self.text_line(st, i, end + 2) if live else self.skip_line(st, i, end + 2)
            if live:
                self.segment(st, i + 1, 1)
                self.out.append(line)
                self.out.append("\n")
                self.n += len(line) + 1
            i += 1
        return i

    def skip_line(self, st: _FileState, i: int, start: int) -> int:
        """A line in a false group: only whether it leaves a comment open matters."""
        ln = _logical(st.lines, i)
        open_ = _open_comment(ln.text, start)
        if open_ >= 0:
            st.in_comment = True
            st.comment_loc = self.loc(st, ln, open_)
        return ln.next

    # -- output

    def segment(self, st: _FileState, row: int, col: int, macro: MacroSite | None = None) -> None:
        presumed = None if st.delta is None else (st.pname, row + st.delta)
        self.smap.add(Segment(self.n, st.file, row, col, macro is None, macro, presumed))

    def emit_run(self, st: _FileState, ln: _Line, a: int, b: int, force: bool = False) -> None:
        """Copy `ln.text[a:b]` with a verbatim segment at every physical-line change."""
        offs = ln.offs
        base = ln.base
        if a >= b:
            if force:
                row, col = ln.at(a)
                self.segment(st, row, col)
            return
        text = ln.text
        while a < b:
            k = bisect_right(offs, a + base) - 1
            end = offs[k + 1] - base if k + 1 < len(offs) else b
            end = min(end, b)
            self.segment(st, ln.rows[k], ln.cols[k] + a + base - offs[k])
            self.out.append(text[a:end])
            self.n += end - a
            a = end

    def emit_expansion(self, st: _FileState, row: int, col: int, site: MacroSite,
                       text: str, after: str) -> None:
        """Copy an expansion's spelling, spaced so it cannot merge with its neighbours."""
        before = self.out[-1][-1:] if self.out else ""
        if not text:
            # `-EMPTY-` must not become `--`.
            if not (before and after and _glues(before, after)):
                return
            text = " "
        else:
            if before and _glues(before, text[0]):
                text = " " + text
            if after and _glues(text[-1], after):
                text += " "
        self.segment(st, row, col, site)
        self.out.append(text)
        self.n += len(text)

    def text_line(self, st: _FileState, i: int, start: int) -> int:
        """A live line that may hold macros or comments; `start` skips a comment's tail."""
        ln = _logical(st.lines, i)
        text = ln.text
        macros = self.macros
        search = _SCAN_RE.search
        pos = start
        run = 0
        while True:
            m = search(text, pos)
            if m is None:
                break
            kind = m.lastgroup
            if kind == "id":
                name = m.group()
                mac = macros.get(name)
                if mac is None or self.in_keywords:
                    # a surface's `Keywords { ... }` names keywords: never expanded there
                    self.in_keywords = self.in_keywords or name == "Keywords"
                    pos = m.end()
                    continue
                at = m.start()
                row, col = ln.at(at)
                first = _Tok("id", name, False, _EMPTY, at + ln.base)
                stream = _Stream(self, st, ln, m.end())
                if mac.params is not None:
                    p = _SKIP_RE.match(text, m.end()).end()
                    if p < len(text) and text[p] != "(" and not text.startswith("/*", p):
                        pos = m.end()
                        continue
                    if p >= len(text) or text[p] != "(":
                        # The look-ahead may move `ln` to a later line: copy what precedes.
                        self.emit_run(st, ln, run, at)
                        run = at
                        if not stream.peek_paren():
                            pos = m.end()
                            continue
                self.emit_run(st, ln, run, at)
                spelled = self.spelled.get(name)
                if spelled is None:
                    ctx = _Ctx(st, ln, (row, col), self.reported_line(st, row), False)
                    self.in_place = False
                    spelled = _spell(self.expand([first], stream, ctx))
                    if mac.params is None and not stream.read and not self.in_place:
                        self.spelled[name] = spelled
                    text = ln.text
                pos = run = stream.pos
                self.emit_expansion(st, row, col, mac.site, spelled, text[pos:pos + 1])
            elif kind == "brace":
                self.in_keywords = False
                pos = m.end()
            elif kind == "ucm":
                st.in_comment = True
                st.comment_loc = self.loc(st, ln, m.start())
                pos = len(text)
                break
            else:
                pos = m.end()
        # Forced: after an expansion that ends the line (or on an empty logical line) the
        # newline still needs a verbatim segment of its own.
        self.emit_run(st, ln, run, len(text), force=True)
        self.out.append("\n")
        self.n += 1
        return ln.next

    # -- macro expansion

    def expand(self, pending: list[_Tok], source: _Stream | None, ctx: _Ctx) -> list[_Tok]:
        """Expand a token list (given reversed: a stack), reading on from `source` if needed."""
        self.steps = 0
        try:
            return self._expand(pending, source, ctx)
        except RecursionError:
            self.fail("macro expansion nested too deeply", ctx.where)

    def _expand(self, pending: list[_Tok], source: _Stream | None, ctx: _Ctx) -> list[_Tok]:
        out: list[_Tok] = []
        macros = self.macros
        while pending:
            tok = pending.pop()
            if tok.kind != "id":
                out.append(tok)
                continue
            name = tok.text
            if ctx.in_if and name == "defined":
                out.append(self.defined(tok, pending, ctx))
                continue
            mac = macros.get(name)
            if mac is None or name in tok.hs:
                out.append(tok)
                continue
            if mac.builtin:
                out.append(self.builtin(tok, ctx))
                continue
            if mac.params is None:
                body = self.subst(mac, None, tok.hs | {name}, tok, ctx)
            else:
                if pending:
                    nxt = pending[-1]
                    if nxt.kind != "op" or nxt.text != "(":
                        out.append(tok)
                        continue
                    pending.pop()
                elif source is None or not source.peek_paren():
                    out.append(tok)
                    continue
                else:
                    source.next()
                args, close = self.collect(mac, tok, pending, source, ctx)
                body = self.subst(mac, args, (tok.hs & close.hs) | {name}, tok, ctx)
            self.steps += 1
            if body:
                body[0].space = tok.space
                pending.extend(reversed(body))
                if len(pending) + len(out) > _MAX_TOKENS or self.steps > _MAX_STEPS:
                    self.fail(f"expansion of macro '{name}' is too large", self.at(ctx, tok.pos))
        return out

    def defined(self, tok: _Tok, pending: list[_Tok], ctx: _Ctx) -> _Tok:
        """`defined X` / `defined(X)`: its operand is read before macros could touch it."""
        operand = pending.pop() if pending else None
        paren = operand is not None and operand.kind == "op" and operand.text == "("
        if paren:
            operand = pending.pop() if pending else None
        if operand is None or operand.kind != "id":
            self.fail("invalid #if expression", self.at(ctx, (operand or tok).pos))
        if paren:
            close = pending.pop() if pending else None
            if close is None or close.kind != "op" or close.text != ")":
                self.fail("invalid #if expression", self.at(ctx, (close or operand).pos))
        self.tested.append((operand.text, self.at(ctx, operand.pos)))
        value = "1" if operand.text in self.macros else "0"
        return _Tok("num", value, tok.space, _EMPTY, tok.pos)

    def builtin(self, tok: _Tok, ctx: _Ctx) -> _Tok:
        self.in_place = True
        if tok.text == "__LINE__":
            return _Tok("num", str(ctx.line), tok.space, _EMPTY, tok.pos)
        st = ctx.st
        name = "" if st is None else st.pname
        return _Tok("str", _string_literal(name), tok.space, _EMPTY, tok.pos)

    def collect(self, mac: _Macro, tok: _Tok, pending: list[_Tok], source: _Stream | None,
                ctx: _Ctx) -> tuple[list[list[_Tok]], _Tok]:
        """The arguments of an invocation whose `(` was just read, and the closing `)`."""
        params = mac.params or ()
        named = len(params) - 1 if mac.variadic else len(params)
        args: list[list[_Tok]] = [[]]
        depth = 0
        while True:
            if pending:
                t = pending.pop()
            else:
                t = source.next() if source is not None else None
                if t is None:
                    self.fail(f"unterminated argument list invoking macro '{mac.name}'",
                              self.at(ctx, tok.pos))
            if t.kind == "op":
                text = t.text
                if text == "(":
                    depth += 1
                elif text == ")":
                    if depth == 0:
                        break
                    depth -= 1
                elif text == "," and depth == 0 and not (mac.variadic and len(args) > named):
                    args.append([])
                    continue
            args[-1].append(t)
        if not params:
            if len(args) == 1 and not args[0]:
                args = []
        elif mac.variadic and len(args) == named:
            args.append([])
        if len(args) != len(params):
            expected = f"at least {named}" if mac.variadic else str(len(params))
            self.fail(f"wrong number of arguments for macro '{mac.name}': expected {expected},"
                      f" got {len(args)}", self.at(ctx, tok.pos))
        return args, t

    def expand_arg(self, arg: list[_Tok], ctx: _Ctx) -> list[_Tok]:
        macros = self.macros
        if not any(t.kind == "id" and (t.text in macros or t.text == "defined") for t in arg):
            return arg
        return self._expand(arg[::-1], None, ctx)

    def subst(self, mac: _Macro, args: list[list[_Tok]] | None, hs: frozenset[str],
              inv: _Tok, ctx: _Ctx) -> list[_Tok]:
        """The body with arguments substituted, `#` and `##` applied, hide set `hs` added.

        Every token returned is a fresh object, so the caller may adjust it.
        """
        body = mac.body
        pidx = mac.pidx
        n = len(body)
        pos = inv.pos
        out: list[_Tok] = []
        expanded: dict[int, list[_Tok]] = {}
        last_param = len(mac.params) - 1 if mac.params else -1
        k = 0
        while k < n:
            t = body[k]
            p = pidx[k]
            if p >= 0 and args is not None:
                arg = args[p]
                pasted = ((k > 0 and body[k - 1].kind == "op" and body[k - 1].text == "##")
                          or (k + 1 < n and body[k + 1].kind == "op" and body[k + 1].text == "##"))
                # Unlike C, an argument beside `##` is macro-expanded too (fxc, glslang's
                # HLSL mode): `#define B(x) b##x` makes `B(SLOT)` `b3` when SLOT is 3.
                if p not in expanded:
                    expanded[p] = self.expand_arg(arg, ctx)
                arg = expanded[p]
                if arg:
                    for j, a in enumerate(arg):
                        out.append(_Tok(a.kind, a.text, t.space if j == 0 else a.space,
                                        a.hs | hs if a.hs else hs, a.pos))
                elif pasted:
                    out.append(_PLACEMARKER)
                k += 1
                continue
            if t.kind == "op":
                if t.text == "##":
                    out.append(_PASTE)
                    k += 1
                    continue
                if t.text == "#" and args is not None and k + 1 < n and pidx[k + 1] >= 0:
                    out.append(_Tok("str", _stringize(args[pidx[k + 1]]), t.space, hs, pos))
                    k += 2
                    continue
                if (t.text == "," and mac.variadic and args is not None and k + 2 < n
                        and body[k + 1].kind == "op" and body[k + 1].text == "##"
                        and pidx[k + 2] == last_param):
                    # GNU `, ## __VA_ARGS__`: the comma goes away with empty variadic args.
                    rest = args[last_param]
                    if rest:
                        out.append(_Tok("op", ",", t.space, hs, pos))
                        for j, a in enumerate(rest):
                            out.append(_Tok(a.kind, a.text, body[k + 2].space if j == 0
                                            else a.space, a.hs | hs if a.hs else hs, a.pos))
                    k += 3
                    continue
            out.append(_Tok(t.kind, t.text, t.space, hs, pos))
            k += 1
        if mac.has_paste:
            out = self.paste_all(out)
        return out

    @staticmethod
    def paste_all(items: list[_Tok]) -> list[_Tok]:
        """Apply `##` left to right; placemarkers stand for empty arguments (C99 6.10.3.3)."""
        res: list[_Tok] = []
        k = 0
        n = len(items)
        while k < n:
            t = items[k]
            if t.kind != "paste":
                res.append(t)
                k += 1
                continue
            lhs = res.pop() if res else _PLACEMARKER
            if k + 1 < n and items[k + 1].kind != "paste":
                rhs = items[k + 1]
                k += 2
            else:
                rhs = _PLACEMARKER
                k += 1
            if lhs.kind == "pm":
                res.append(rhs)
            elif rhs.kind == "pm":
                res.append(lhs)
            else:
                text = lhs.text + rhs.text
                m = _TOKEN_RE.match(text)
                kind = m.lastgroup if m is not None else None
                if m is not None and m.end() == len(text) and kind in ("id", "num", "str", "op"):
                    hs = lhs.hs if lhs.hs is rhs.hs else lhs.hs | rhs.hs
                    res.append(_Tok(kind, text, lhs.space, hs, lhs.pos))
                else:
                    # Not one token: keep both, as lenient compilers do.
                    res += (lhs, rhs)
        return [t for t in res if t.kind != "pm"]

    # -- directives

    def directive(self, st: _FileState, i: int) -> int:
        lines = st.lines
        raw = _logical(lines, i)
        clean, open_ = _clean(raw.text)
        while open_ >= 0:
            if not raw.close_comment(open_, lines):
                self.fail("unterminated /* comment", self.loc(st, raw, open_))
            clean, open_ = _clean(raw.text)
        nxt = raw.next
        h = len(clean) - len(clean.lstrip(_WS))
        where = self.loc(st, raw, h)
        p = _WS_RE.match(clean, h + 1).end()
        m = _IDENT_RE.match(clean, p)
        name = m.group() if m else ""
        after = m.end() if m else p
        if name in _CONDITIONALS:
            self.conditional(st, name, raw, clean, after, where)
            return nxt
        if not st.live:
            return nxt
        if name == "define":
            self.define(clean, after, st, raw, where)
        elif name == "undef":
            self.undef(st, raw, clean, after, where)
        elif name == "include":
            st.index = nxt
            self.include(st, raw, clean, after, where)
        elif name == "line":
            self.line_directive(st, raw, clean, after, where, nxt, linemarker=False)
        elif name in ("error", "warning"):
            message = " ".join(clean[after:].split()) or f"#{name}"
            if name == "error":
                self.fail(message, where)
            self.warn(message, where)
        elif name == "pragma":
            if clean[after:].split() == ["once"]:
                self.once.add(st.real)
            else:
                self.emit_run(st, raw, 0, len(raw.text), force=True)
                self.out.append("\n")
                self.n += 1
        elif name:
            self.fail(f"unknown preprocessor directive '#{name}'", where)
        else:
            toks = _lex(clean, after)
            if toks and toks[0].kind == "num":
                self.line_directive(st, raw, clean, after, where, nxt, linemarker=True)
            elif toks:
                self.fail(f"unknown preprocessor directive '#{toks[0].text}'", where)
        return nxt

    def extra_tokens(self, clean: str, after: int, name: str, where: Location) -> None:
        if clean[after:].strip(_WS + "\n"):
            self.warn(f"extra tokens at end of #{name} directive", where)

    def conditional(self, st: _FileState, name: str, raw: _Line, clean: str, after: int,
                    where: Location) -> None:
        conds = st.conds
        if name in ("if", "ifdef", "ifndef"):
            if not st.live:
                conds.append(_Cond(name, where, _DEAD))
                return
            taken = self.condition(st, name, raw, clean, after, where)
            conds.append(_Cond(name, where, _TAKING if taken else _WAITING))
            return
        if not conds:
            self.fail(f"#{name} without #if", where)
        top = conds[-1]
        if name == "endif":
            if top.state != _DEAD:
                self.extra_tokens(clean, after, name, where)
            conds.pop()
            return
        if top.else_loc is not None:
            self.fail(f"#{name} after #else", where, [Note("#else is here", top.else_loc)])
        if name == "else":
            if top.state != _DEAD:
                self.extra_tokens(clean, after, name, where)
            top.else_loc = where
            if top.state == _WAITING:
                top.state = _TAKING
            elif top.state == _TAKING:
                top.state = _DONE
            return
        if top.state == _WAITING:
            if self.condition(st, name[2:], raw, clean, after, where):
                top.state = _TAKING
        elif top.state == _TAKING:
            top.state = _DONE

    def condition(self, st: _FileState, kind: str, raw: _Line, clean: str, after: int,
                  where: Location) -> bool:
        """Evaluate `#if`/`#ifdef`/`#ifndef` (or the `#elif` forms, named without `el`)."""
        toks = _lex(clean, after)
        if kind != "if":
            if not toks or toks[0].kind != "id":
                self.fail(f"#{kind} expects a macro name", where)
            if len(toks) > 1:
                self.warn(f"extra tokens at end of #{kind} directive", where)
            self.tested.append((toks[0].text, where))
            return (toks[0].text in self.macros) == (kind == "ifdef")
        if not toks:
            self.fail("invalid #if expression", where)
        ctx = _Ctx(st, raw, where, self.reported_line(st, raw.rows[0]), True)
        expanded = self.expand(toks[::-1], None, ctx)

        def fail(tok: _Tok | None, message: str) -> NoReturn:
            if tok is None:
                self.fail(message, self.loc(st, raw, len(clean.rstrip())))
            self.fail(message, self.at(ctx, tok.pos))

        try:
            return _IfExpr(expanded, fail).evaluate() != 0
        except RecursionError:
            self.fail("#if expression nested too deeply", where)

    def define(self, text: str, p: int, st: _FileState | None, ln: _Line | None,
               where: Location | None) -> None:
        def at(pos: int) -> Location | None:
            return self.loc(st, ln, pos) if st is not None and ln is not None else None

        p = _WS_RE.match(text, p).end()
        m = _IDENT_RE.match(text, p)
        if m is None:
            if p >= len(text):
                self.fail("no macro name given in #define directive", where)
            self.fail("macro names must be identifiers", at(p))
        name = m.group()
        if name == "defined" or name in _BUILTINS:
            self.fail(f"'{name}' cannot be used as a macro name", at(p))
        p = m.end()
        params: tuple[str, ...] | None = None
        variadic = False
        if text.startswith("(", p):
            params, variadic, p = self.parameters(text, p + 1, at)
        body = _lex(text, p)
        if body:
            body[0].space = False
            for bad in (body[0], body[-1]):
                if bad.kind == "op" and bad.text == "##":
                    self.fail("'##' cannot appear at either end of a macro expansion",
                              at(bad.pos))
        if params is not None:
            for k, t in enumerate(body):
                if t.kind == "op" and t.text == "#" and (
                        k + 1 >= len(body) or body[k + 1].text not in params
                        or body[k + 1].kind != "id"):
                    self.fail("'#' is not followed by a macro parameter", at(t.pos))
        mac = _Macro(name, params, variadic, body, at(m.start()))
        old = self.macros.get(name)
        if old is not None:
            if old.same_as(mac):
                return
            self.diagnostics.append(Diagnostic.warning(
                f"'{name}' macro redefined", mac.definition,
                [Note("previous definition is here", old.definition)]))
        self.macros[name] = mac
        self.spelled.clear()
        self.stretch_hits.clear()
        self.table_version += 1

    def parameters(self, text: str, p: int, at: Callable[[int], Location | None]
                   ) -> tuple[tuple[str, ...], bool, int]:
        """Parse `a, b, ...)` after a function-like macro's `(`; returns the end offset."""
        params: list[str] = []
        ws = _WS_RE.match
        p = ws(text, p).end()
        if text.startswith(")", p):
            return (), False, p + 1
        while True:
            p = ws(text, p).end()
            if text.startswith("...", p):
                params.append("__VA_ARGS__")
                p = ws(text, p + 3).end()
                if not text.startswith(")", p):
                    self.fail("invalid macro parameter list", at(p))
                return tuple(params), True, p + 1
            m = _IDENT_RE.match(text, p)
            if m is None:
                self.fail("invalid macro parameter list", at(p))
            param = m.group()
            if param in params or param == "__VA_ARGS__":
                self.fail(f"duplicate or reserved macro parameter '{param}'", at(p))
            params.append(param)
            p = ws(text, m.end()).end()
            if text.startswith("...", p):
                p = ws(text, p + 3).end()
                if not text.startswith(")", p):
                    self.fail("invalid macro parameter list", at(p))
                return tuple(params), True, p + 1
            if text.startswith(",", p):
                p += 1
                continue
            if text.startswith(")", p):
                return tuple(params), False, p + 1
            self.fail("invalid macro parameter list", at(p))

    def undef(self, st: _FileState, raw: _Line, clean: str, after: int,
              where: Location) -> None:
        toks = _lex(clean, after)
        if not toks:
            self.fail("no macro name given in #undef directive", where)
        name = toks[0].text
        if toks[0].kind != "id":
            self.fail("macro names must be identifiers", self.loc(st, raw, toks[0].pos))
        if name == "defined" or name in _BUILTINS:
            self.fail(f"'{name}' cannot be used as a macro name", self.loc(st, raw, toks[0].pos))
        if len(toks) > 1:
            self.warn("extra tokens at end of #undef directive", where)
        if self.macros.pop(name, None) is not None:
            self.spelled.clear()
            self.stretch_hits.clear()
            self.table_version += 1

    def line_directive(self, st: _FileState, raw: _Line, clean: str, after: int,
                       where: Location, nxt: int, linemarker: bool) -> None:
        toks = _lex(clean, after)
        if not linemarker:
            ctx = _Ctx(st, raw, where, self.reported_line(st, raw.rows[0]), False)
            toks = self.expand(toks[::-1], None, ctx)
        if not toks or toks[0].kind != "num" or not _DIGITS_RE.fullmatch(toks[0].text):
            self.fail("#line directive requires a simple digit sequence", where)
        number = int(toks[0].text)
        if number > 2147483647:
            self.fail("line number out of range in #line directive", where)
        name = st.pname
        if len(toks) > 1:
            if toks[1].kind != "str" or toks[1].text[:1] != '"':
                self.fail("invalid filename in #line directive", where)
            name = _unquote(toks[1].text)
            if len(toks) > 2 and not linemarker:
                self.warn("extra tokens at end of #line directive", where)
        st.delta = number - (nxt + 1)
        st.pname = name

    # -- includes

    def include(self, st: _FileState, raw: _Line, clean: str, after: int,
                where: Location) -> None:
        p = _WS_RE.match(clean, after).end()
        header = _header_name(clean[p:])
        if header is None:
            toks = _lex(clean, p)
            if toks:
                ctx = _Ctx(st, raw, where, self.reported_line(st, raw.rows[0]), False)
                header = _header_name(_spell(self.expand(toks[::-1], None, ctx)))
        if header is None:
            self.fail('#include expects "FILENAME" or <FILENAME>', where)
        name, angled, rest = header
        if rest.strip(_WS + "\n"):
            self.warn("extra tokens at end of #include directive", where)
        here = os.path.dirname(st.path)
        dirs = self.include_dirs + [here] if angled else [here] + self.include_dirs
        found = None
        # Windows code writes `..\common.h`; a backslash is a folder separator here too.
        path = name.replace("\\", "/")
        for folder in dirs:
            candidate = os.path.join(folder, path)
            if name and self.facts.ask(_is_file, candidate):
                found = candidate
                break
        if found is None:
            searched = ", ".join(d or "." for d in dirs)
            self.fail(f"cannot find include file '{name}'", where,
                      [Note(f"searched: {searched}")])
        real = self.real_path(found)
        if not any(_within(real, root) for root in self.roots):
            self.fail(f"include '{name}' resolves outside the include directories", where,
                      [Note("include directories: " + ", ".join(self.roots))])
        if real in self.once:
            return
        on_stack = [s.real for s in self.stack]
        if real in on_stack or real in self.cache:
            guard = self.guard_of(real)
            if guard is not None and guard in self.macros:
                return
            if real in on_stack:
                chain = on_stack[on_stack.index(real):] + [real]
                self.fail("include cycle: " + " -> ".join(self.display(c) for c in chain), where)
        if len(self.stack) >= _MAX_INCLUDE_DEPTH:
            self.fail(f"#include nested more than {_MAX_INCLUDE_DEPTH} levels deep", where)
        cached = self.cache.get(real)
        if cached is None:
            try:
                source = SourceFile.read(found)
            except OSError as exc:
                self.fail(f"cannot read include file '{name}': {exc.strerror or exc}", where)
            self.facts.asked.append((_read_text, found, source.text))
            cached = self.cache[real] = (source, _lines_of(source.text))
            self.files.append(real)
            self.smap.add_file(source)
        self.stack.append(_FileState(cached[0], found, real, cached[1]))
        self.pushed = True

    def display(self, real: str) -> str:
        """A file name for messages: relative to the first root that holds it."""
        for root in self.roots:
            if _within(real, root):
                return os.path.relpath(real, root)
        return real

    def guard_of(self, real: str) -> str | None:
        return self.cache[real][1].guard()


def _within(path: str, root: str) -> bool:
    if path == root:
        return True
    return path.startswith(root if root.endswith(os.sep) else root + os.sep)


def _include_guard(lines: list[str]) -> str | None:
    """X if the file is `#ifndef X` ... `#endif` with only comments and blanks outside."""
    guard = None
    depth = 0
    closed = False
    in_comment = False
    i = 0
    while i < len(lines):
        ln = _logical(lines, i)
        i = ln.next
        text = ln.text
        if in_comment:
            end = text.find("*/")
            if end < 0:
                continue
            text = text[end + 2:]
            in_comment = False
        clean, open_ = _clean(text)
        in_comment = open_ >= 0
        stripped = clean.strip(_WS)
        if not stripped:
            continue
        if closed or stripped[0] != "#":
            if guard is None or closed:
                return None
            continue
        words = stripped[1:].replace("(", " ( ").replace(")", " ) ").replace("!", " ! ").split()
        if not words:
            continue
        if guard is None:
            if words[0] == "ifndef" and len(words) >= 2:
                guard = words[1]
            elif words[:3] == ["if", "!", "defined"] and len(words) >= 4:
                guard = words[4] if words[3] == "(" and len(words) >= 5 else words[3]
            else:
                return None
            depth = 1
        elif depth == 1 and words[0] in ("else", "elif", "elifdef", "elifndef"):
            return None
        elif words[0] in ("if", "ifdef", "ifndef"):
            depth += 1
        elif words[0] == "endif":
            depth -= 1
            closed = depth == 0
    return guard if closed else None
