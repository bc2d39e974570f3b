"""Blanking what an entry point cannot reach, before parsing (for `translate`).

A plain HLSL file often holds many entry points and the helpers and structs of all of
them (an effect file, a shared include): translating one entry parses and checks
everything, most of which the translation then prunes.  This pass reads the
preprocessed text once with a small scanner and finds the top-level function
definitions (a `{` after a parameter list, with no `=` and no `struct`/`cbuffer`-like
word before it) and struct declarations (`struct NAME { ... };`, declaring no
variable).  It keeps those whose name is reachable from the roots through the
identifiers that kept ones, and everything else at file scope, mention (strings
included: `[patchconstantfunc("HSConst")]`), and overwrites the others by spaces,
newlines kept, so every offset and line of the text (and its source map) stays where
it was.  The file's hull shaders (a `[patchconstantfunc]` attribute) are always kept: a
domain shader's GLSL takes its spacing and winding from them.  Preprocessor lines left
in the text (`#pragma`) are skipped.

Over-approximation is safe (a kept function is parsed and pruned as before); the
scanner gives up (returns the text unchanged) when braces or parentheses do not
balance.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

# The scanner steps through brackets, `;`, `=`, comments, preprocessor lines and strings
# one by one; the names of the code between them are found by one regex call per stretch
# (a number's letters are no name).  In a block only braces count.
_TOKEN = re.compile(r'//[^\n]*|/\*[\s\S]*?\*/|^[ \t]*#[^\n]*|"(?:[^"\\\n]|\\.)*"'
                    r"|[{}()\[\];=]", re.MULTILINE)
_BLOCK_TOKEN = re.compile(r'//[^\n]*|/\*[\s\S]*?\*/|^[ \t]*#[^\n]*|"(?:[^"\\\n]|\\.)*"|[{}]',
                          re.MULTILINE)
_CODE_NAMES = re.compile(r"\d[\w.]*|([A-Za-z_]\w*)")
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
# Blocks at file scope that are not function bodies (their contents count as file scope).
_BLOCK_WORDS = frozenset({"struct", "class", "interface", "cbuffer", "tbuffer", "namespace",
                          "typedef", "technique", "technique10", "technique11", "pass"})
_HULL = "patchconstantfunc"


@dataclass
class _Function:
    name: str
    start: int
    end: int
    names: set[str] = field(default_factory=set)
    hull: bool = False  # a hull shader: `[patchconstantfunc]` in its header


class _Unbalanced(Exception):
    """Brackets that do not pair: the text is left as it is (the parser reports it)."""


def blank_unreached(text: str, roots: Iterable[str]) -> str:
    """`text` with every function definition and struct the `roots` cannot reach blanked
    out."""
    try:
        functions, file_scope = _scan(text)
    except _Unbalanced:
        return text
    by_name: dict[str, list[_Function]] = {}
    for function in functions:
        by_name.setdefault(function.name, []).append(function)
    reached: set[str] = set()
    pending = [*roots, *file_scope, *(f.name for f in functions if f.hull)]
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
    search = _TOKEN.search
    code_names = _CODE_NAMES.findall
    position = 0
    start = 0          # where the current top-level declaration began
    names: list[str] = []
    blocky = False     # a struct/cbuffer-like word at depth 0: not a function
    called: str | None = None  # the name before the declaration's first `(` at depth 0
    previous: str | None = None  # the last token, if it was a name
    depth = 0          # () and [] nesting in the declaration
    assigned = False
    struct: tuple[_Function, int] | None = None  # `struct NAME {...}` and its names' count
    while (match := search(text, position)) is not None:
        found = code_names(text, position, match.start())
        if found:
            previous = found[-1] or None  # "" is a number
            if "" in found:
                found = [name for name in found if name]
            if depth == 0 and not _BLOCK_WORDS.isdisjoint(found):
                blocky = True
            names += found
        position = match.end()
        head = text[match.start()]
        if head in "/# \t":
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
            else:
                file_scope.update(names)
            start, names, blocky, called, assigned = position, [], False, None, False
            struct = None
        elif head == "{" and depth == 0:
            body = _block(text, position)
            position = body.end
            if called is not None and not assigned and not blocky:
                functions.append(_Function(called, start, body.end, {*names, *body.names},
                                           _HULL in names))
                start, names, blocky, called, assigned = body.end, [], False, None, False
            else:
                if len(names) == 2 and names[0] == "struct":
                    struct = (_Function(names[1], start, body.end, body.names),
                              2 + len(body.names))
                names += body.names
        elif head == "}":
            raise _Unbalanced
        elif head == '"':
            in_string = _IDENTIFIER.findall(match.group())
            if in_string:
                if depth == 0 and in_string[0] in _BLOCK_WORDS:
                    blocky = True
                names += in_string
        previous = None
    if depth != 0:
        raise _Unbalanced
    file_scope.update(names)
    return functions, file_scope


@dataclass
class _Body:
    end: int
    names: set[str]


def _block(text: str, position: int) -> _Body:
    """Read to the `}` that closes a block opened just before `position`: its end and names.

    Only braces, comments, strings and preprocessor lines are stepped through one by
    one; the names of the code between them are found by one regex call per stretch
    (a body is most of a file's text and most of its tokens)."""
    depth = 1
    names: set[str] = set()
    code_names = _CODE_NAMES.findall
    for match in _BLOCK_TOKEN.finditer(text, position):
        names.update(code_names(text, position, match.start()))
        position = match.end()
        head = text[match.start()]
        if head == "{":
            depth += 1
        elif head == "}":
            depth -= 1
            if depth == 0:
                names.discard("")  # what a number gives
                return _Body(position, names)
        elif head == '"':
            names.update(_IDENTIFIER.findall(match.group()))
    raise _Unbalanced


def _blank(text: str) -> str:
    """`text` as spaces, its newlines kept (a regex replacing character by character is
    several times slower)."""
    return "\n".join(" " * len(line) for line in text.split("\n"))
