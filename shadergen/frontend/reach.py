"""Blanking what an entry point cannot reach, before parsing (for `translate`).

A plain HLSL file often holds many entry points and the helpers and structs of all of
them (an effect file, a shared include): translating one entry parses and checks
everything, most of which the translation then prunes.  This pass reads the
preprocessed text once with a small scanner and finds the top-level function
definitions (a `{` after a parameter list, with no `=` and no `struct`/`cbuffer`-like
word before it) and struct declarations (`struct NAME { ... };`, declaring no
variable) and globals that take no register (`_global`).  It keeps those whose name is
reachable from the roots through the identifiers that kept ones, and everything else at
file scope, mention (strings included: `[patchconstantfunc("HSConst")]`), and overwrites
the others by spaces, newlines kept, so every offset and line of the text (and its
source map) stays where it was.  The file's hull shaders (a `[patchconstantfunc]`
attribute) are kept for a domain shader (`hulls`): its GLSL takes its spacing and
winding from them.  Preprocessor lines left in the text (`#pragma`) are skipped.

Over-approximation is safe (a kept function is parsed and pruned as before); the
scanner gives up (returns the text unchanged) when braces or parentheses do not
balance.  What the scan finds depends on the text alone and is kept per process, keyed
by the text: the entry points of one file (with the same defines) share one scan.  A
function body's names are read only when a walk reaches the function (the scan notes
where they are): most of an effect file's text is in bodies its entry never reaches.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from shadergen.frontend.lexemes import STRING
from shadergen.util.text_cache import MISSING, TextCache

# The scanner searches for the characters that can start a token it steps through
# (brackets, `;`, `=`, comments, preprocessor lines, strings; in a block only braces and
# what hides them): a one-class search is several times faster than one for the tokens.
# The names of the code between two tokens are found by one regex call (a number's
# letters are no name).
_MARK = re.compile(r'[{}()\[\];="/#]')
_BLOCK_MARK = re.compile(r'[{}"/#]')
_COMMENT = re.compile(r"//[^\n]*|/\*[\s\S]*?\*/")
_STRING = re.compile(STRING)
# At file scope a run of comments (a licence header) or of strings (a root signature's
# pieces) is one step: only blanks lie between them.
_COMMENT_RUN = re.compile(rf"(?:{_COMMENT.pattern})(?:\s*(?:{_COMMENT.pattern}))*")
_STRING_RUN = re.compile(rf"{_STRING.pattern}(?:\s*{_STRING.pattern})*")
_CODE_NAMES = re.compile(r"(?=\w)(?:\d[\w.]*|([A-Za-z_]\w*))")
# The same for ASCII text (where it means the same), a quarter faster.
_ASCII_CODE_NAMES = re.compile(_CODE_NAMES.pattern, re.ASCII)
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
# Blocks at file scope that are not function bodies (their contents count as file scope).
_BLOCK_WORDS = frozenset({"struct", "class", "interface", "cbuffer", "tbuffer", "namespace",
                          "typedef", "technique", "technique10", "technique11", "pass"})
# Blocks at file scope that end their declaration at their `}` (a `;` after one is an empty
# declaration): the code after `cbuffer CB { ... }` starts a declaration of its own.
_CLOSED_BY_BRACE = frozenset({"cbuffer", "tbuffer", "namespace", "technique", "technique10",
                              "technique11"})
_TYPE_WORDS = frozenset({"struct", "class", "interface", "typedef"})
_HULL = "patchconstantfunc"
# A global that takes no register, so dropping it moves no other global's binding: a
# static or groupshared variable (of any type), or one of a numeric type (it goes to
# $Globals, which holds only the reached ones).  One declarator, no template type.
_NO_REGISTER = frozenset({"static", "groupshared"})
_MODIFIERS = frozenset({"static", "const", "groupshared", "uniform", "extern", "volatile",
                        "precise", "row_major", "column_major", "snorm", "unorm"})
_NUMERIC = re.compile(r"(?:bool|u?int|dword|half|float|double|min16float|min10float|min16u?int"
                      r"|min12int)(?:[1-4](?:x[1-4])?)?|(?:u?int|float)(?:16|32|64)_t"
                      r"|matrix|vector")
_GLOBAL = re.compile(rf"""\s*(?P<modifiers>(?:(?:{"|".join(sorted(_MODIFIERS))})\s+)*)
    (?P<type>[A-Za-z_]\w*)\s+
    (?P<name>[A-Za-z_]\w*)\s*(?:\[[^\[\]]*\]\s*)*       # name[N][M]
    (?::\s*[A-Za-z_]\w*\s*(?:\([^()]*\)\s*)?)?           # : SEMANTIC, : register(c0)
    (?P<init>=[\s\S]*)?;""", re.X)
_INNERMOST = re.compile(r"\([^()\[\]{}]*\)|\[[^()\[\]{}]*\]|\{[^()\[\]{}]*\}")


class _Function:
    """A top-level definition the pass may blank: a function, a struct or a register-less
    global (the name kept from when only functions were), its span and the names it
    mentions.  A function's body's names are read when a walk first reaches it (`later`):
    most of an effect file's text is in bodies no entry point reaches."""

    __slots__ = ("name", "start", "end", "hull", "_names", "_later")

    def __init__(self, name: str, start: int, end: int, names: set[str],
                 hull: bool = False, later: Callable[[], set[str]] | None = None) -> None:
        self.name = name
        self.start = start
        self.end = end
        self.hull = hull  # a hull shader: `[patchconstantfunc]` in its header
        self._names = names
        self._later = later

    @property
    def names(self) -> set[str]:
        if self._later is not None:
            self._names = self._names.union(self._later())
            self._later = None
        return self._names


class _Unbalanced(Exception):
    """Brackets that do not pair: the text is left as it is (the parser reports it)."""


@dataclass
class _Scanned:
    """What the scan found: the definitions, by name, and the names always reached."""

    functions: list[_Function]
    by_name: dict[str, list[_Function]]
    always: set[str]  # the names used at file scope
    hulls: list[str]  # the hull shaders' names


_SCANNED: TextCache[_Scanned | None] = TextCache(1 << 21)  # characters of texts scanned


def _scanned(text: str) -> _Scanned | None:
    """The scan of `text` (None if its brackets do not balance), from a per-process cache
    keyed by the text: translating several entry points of one file scans it once."""
    kept = _SCANNED.get(text)
    if kept is not MISSING:
        return kept  # type: ignore[return-value]
    try:
        functions, file_scope = _scan(text)
    except _Unbalanced:
        found = None
    else:
        by_name: dict[str, list[_Function]] = {}
        for function in functions:
            by_name.setdefault(function.name, []).append(function)
        found = _Scanned(functions, by_name, file_scope,
                         [f.name for f in functions if f.hull])
    _SCANNED.put(text, found, len(text))
    return found


def blank_unreached(text: str, roots: Iterable[str], hulls: bool = True) -> str:
    """`text` with every definition the `roots` cannot reach blanked out; `hulls`: the
    hull shaders are roots too (a domain shader reads them)."""
    scanned = _scanned(text)
    if scanned is None:
        return text
    functions, by_name = scanned.functions, scanned.by_name
    reached: set[str] = set()
    pending = [*roots, *scanned.always, *(scanned.hulls if hulls else ())]
    while pending:
        name = pending.pop()
        if name in reached:
            continue
        reached.add(name)
        for function in by_name.get(name, ()):
            pending.extend(function.names - reached)
    dropped = [f for f in functions if f.name not in reached]
    if not dropped:
        return text
    pieces, position = [], 0
    for function in dropped:
        pieces += [text[position:function.start],
                   _blank(text[function.start:function.end])]
        position = function.end
    pieces.append(text[position:])
    return "".join(pieces)


def _scan(text: str) -> tuple[list[_Function], set[str]]:
    """The file's top-level function definitions and the names used outside them."""
    functions: list[_Function] = []
    file_scope: set[str] = set()
    search = _MARK.search
    code_names = (_ASCII_CODE_NAMES if text.isascii() else _CODE_NAMES).findall
    position = gap = 0  # where to search on; where the code not yet read for names begins
    start = 0          # where the current top-level declaration began
    names: list[str] = []
    blocky = False     # a struct/cbuffer-like word at depth 0: not a function
    called: str | None = None  # the name before the declaration's first `(` at depth 0
    previous: str | None = None  # the last token, if it was a name
    depth = 0          # () and [] nesting in the declaration
    assigned = False
    struct: tuple[_Function, int] | None = None  # `struct NAME {...}` and its names' count
    globals_ = True    # unreached globals may be dropped (no annotation seen)
    while (match := search(text, position)) is not None:
        at = match.start()
        head = text[at]
        position = at + 1
        if head in '/"#':
            end = _skipped(text, at, _COMMENT_RUN, _STRING_RUN)
            if end < 0:
                continue  # a `/` that divides, a stray quote or `#`: code
            position = end
        found = code_names(text, gap, at) if at > gap else None
        gap = position
        if found:
            previous = found[-1] or None  # "" is a number
            if "" in found:
                found = [name for name in found if name]
            if depth == 0 and not _BLOCK_WORDS.isdisjoint(found):
                blocky = True
            names += found
        if head in "/#":
            continue
        if head in "([":
            if head == "(" and depth == 0 and called is None and previous is not None:
                called = previous
            depth += 1
        elif head in ")]":
            depth -= 1
            if depth < 0:
                raise _Unbalanced
        elif head == "=" and depth == 0:
            assigned = True
        elif head == ";" and depth == 0:
            if struct is not None and len(names) == struct[1]:  # `struct NAME {...};` alone
                struct[0].end = position
                functions.append(struct[0])
            elif globals_ and (declared := _global(text, start, position, names)) is not None:
                functions.append(_Function(declared, start, position, set(names)))
            else:
                file_scope.update(names)
            # A `<` left open is an annotation (`float x < string s = "a"; > ;`: its `;` ends
            # no declaration) or unsure (`1 << 4`): no global after it is dropped.
            globals_ = globals_ and text.count("<", start, position) <= text.count(
                ">", start, position)
            start, names, blocky, called, assigned = position, [], False, None, False
            struct = None
        elif head == "{" and depth == 0:
            body = _block(text, position)
            position = gap = body.end
            if called is not None and not assigned and not blocky:
                functions.append(_Function(called, start, body.end, set(names), _HULL in names,
                                           functools.partial(body.names, text, code_names)))
                start, names, blocky, called, assigned = body.end, [], False, None, False
            elif _closed_by_brace(names):
                file_scope.update(names, body.names(text, code_names))
                start, names, blocky, called, assigned = body.end, [], False, None, False
                struct = None
            else:
                inside = body.names(text, code_names)
                if len(names) == 2 and names[0] == "struct":
                    struct = (_Function(names[1], start, body.end, inside), 2 + len(inside))
                names += inside
        elif head == "}":
            raise _Unbalanced
        elif head == '"':
            if depth:  # a run's strings hold its names (only blanks lie between them)
                names += _IDENTIFIER.findall(text, at, position)
            else:  # at depth 0 a string opening with a block word makes the declaration blocky
                for string in _STRING.finditer(text, at, position):
                    in_string = _IDENTIFIER.findall(string.group())
                    if in_string:
                        if in_string[0] in _BLOCK_WORDS:
                            blocky = True
                        names += in_string
        previous = None
    if depth != 0:
        raise _Unbalanced
    file_scope.update(names)
    file_scope.update(name for name in code_names(text, gap) if name)
    return functions, file_scope


def _global(text: str, start: int, end: int, names: list[str]) -> str | None:
    """The name a file-scope declaration `text[start:end]` (to its `;`) declares, if it is
    one global that takes no register (`_NO_REGISTER`, `_NUMERIC`); None for anything else
    (kept as file scope, as when unsure: a string or preprocessor line in it, several
    declarators)."""
    if not names or not (names[0] in _MODIFIERS or _NUMERIC.fullmatch(names[0])):
        return None
    code = text[start:end]
    if "/" in code:
        code = _COMMENT.sub(" ", code)
    if '"' in code or "#" in code or (found := _GLOBAL.fullmatch(code)) is None:
        return None
    if not (_NO_REGISTER.intersection(found["modifiers"].split())
            or _NUMERIC.fullmatch(found["type"])):
        return None
    init = found["init"]
    return None if init is not None and _several(init) else found["name"]


def _several(initializer: str) -> bool:
    """Whether an initializer (from its `=` to the `;`) has a `,` outside brackets: the
    declaration goes on to another declarator."""
    while True:  # innermost brackets out, one level a pass, till none is left
        initializer, count = _INNERMOST.subn("", initializer)
        if not count:
            return "," in initializer


def _closed_by_brace(names: list[str]) -> bool:
    """Whether a declaration whose block just closed ends there: a cbuffer, namespace or
    technique, not a struct (`struct S { ... } s;` goes on to its variables)."""
    return not _CLOSED_BY_BRACE.isdisjoint(names) and _TYPE_WORDS.isdisjoint(names)


def _skipped(text: str, at: int, comment: re.Pattern[str] = _COMMENT,
             string: re.Pattern[str] = _STRING) -> int:
    """The end of the comment, string or preprocessor line that starts at `at` (a `/`, `"`
    or `#`), or -1 if none does."""
    if text[at] == "#":
        line = text.rfind("\n", 0, at) + 1
        if text[line:at].strip(" \t"):
            return -1
        end = text.find("\n", at)
        return len(text) if end < 0 else end
    found = (comment if text[at] == "/" else string).match(text, at)
    return -1 if found is None else found.end()


@dataclass
class _Body:
    """A block read to its `}`: its end, and where its names are (the code between what
    hides names, the strings), read by `names` when they are needed."""

    end: int
    code: list[tuple[int, int]]
    strings: list[tuple[int, int]]

    def names(self, text: str, code_names: Callable[[str, int, int], list[str]]) -> set[str]:
        names: set[str] = set()
        for start, end in self.code:
            names.update(code_names(text, start, end))
        names.discard("")  # what a number gives
        for start, end in self.strings:
            names.update(_IDENTIFIER.findall(text, start, end))
        return names


def _block(text: str, position: int) -> _Body:
    """Read to the `}` that closes a block opened just before `position` (a body is most of
    a file's text and of its tokens: only braces and what hides them are stepped
    through)."""
    depth = 1
    code: list[tuple[int, int]] = []
    strings: list[tuple[int, int]] = []
    search = _BLOCK_MARK.search
    gap = position
    while (match := search(text, position)) is not None:
        at = match.start()
        head = text[at]
        position = at + 1
        if head == "{":
            depth += 1
        elif head == "}":
            depth -= 1
            if depth == 0:
                code.append((gap, at))
                return _Body(position, code, strings)
        else:
            end = _skipped(text, at)
            if end >= 0:
                code.append((gap, at))
                if head == '"':
                    strings.append((at, end))
                position = gap = end
    raise _Unbalanced


# Every byte but the newline, to a space (only ASCII text is translated by it).
_SPACES = bytes(code if code == ord("\n") else ord(" ") for code in range(256))


def _blank(text: str) -> str:
    """`text` as spaces, its newlines kept: ASCII text by one `bytes.translate` of its
    bytes (measured: the reach pass 5.7 % fewer instructions than with `str.translate`,
    which looks each character up in a mapping); other text line by line (a
    regex replacing character by character is several times slower, a loop over the lines
    in Python twice as slow)."""
    if text.isascii():
        return text.encode("ascii").translate(_SPACES).decode("ascii")
    return "\n".join(map(" ".__mul__, map(len, text.split("\n"))))
