"""Lark LALR glue: the type-name lexer hack and syntax-error diagnostics.

The grammar itself lives in `grammars/hlsl.lark`; the tree builder in
`ast_builder.py` is handed to Lark as its transformer, so the parser builds
AST nodes directly at each reduction and no intermediate parse tree exists.
Text is read by the hand-written lexer (`lexer.py`), which feeds Lark's parser state;
on a syntax error it is read again with Lark's own contextual lexer, whose errors the
diagnostics here are worded from.
"""

from __future__ import annotations

import bisect
import contextlib
import functools
import hashlib
import os
import re
import sys
import time
from collections.abc import Iterator
from operator import attrgetter
from pathlib import Path
from typing import Any

import lark
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from shadergen.frontend import ast, ast_builder, reductions
from shadergen.frontend.ast import TranslationUnit
from shadergen.frontend.ast_builder import AstBuilder
from shadergen.frontend.lexer import BUILT_TOKENS, FastLexer, LexFailure
from shadergen.frontend.type_names import BUILTIN_TYPE_NAMES, SURFACE_TYPE_NAMES
from shadergen.util import resources
from shadergen.util.collector import collector_paused, promote_survivors
from shadergen.util.diagnostics import CompileError, Diagnostic, Note
from shadergen.util.source import SourceMap, Span

_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
# Searched without a leading `\b`, which would stop the regex engine from scanning ahead for
# the literal (measured: 20x slower); `_starts_word` checks the boundary instead.  The name is
# a look-ahead, so a match inside a word (`construct Foo`) consumes only `struct` and the
# search goes on to a `struct` keyword right after it.
_STRUCT_NAME = re.compile(r"struct(?=\s+([A-Za-z_][A-Za-z0-9_]*))")
_TYPEDEF = re.compile(r"typedef\b")
_WORD_CHAR = re.compile(r"\w")
_TYPEDEF_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|[^\sA-Za-z0-9_]")
_IDENT_START = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_")


class TypeNames:
    """The classic C "lexer hack": retype IDENTIFIER to TYPE_NAME for names that are types.

    A grammar where `(Foo)x` is a cast and `Foo x;` a declaration cannot be
    LALR(1) unless the lexer knows which names are types.  Built-in and
    surface type names are known up front (`_KNOWN_TYPE_NAMES`, never copied); `struct` and
    `typedef` add names to `names` as the lexer passes their declarations (HLSL, like C,
    declares before use).
    The check runs inline in the hand-written lexer (`lexer.py`), and as Lark's
    lexer callback for IDENTIFIER on the diagnostic path, which sees the token and,
    through `text`, what precedes it.
    """

    def __init__(self) -> None:
        self.release()

    def release(self) -> None:
        """Drop the last parse's text and names."""
        self.text = ""
        self.names: set[str] = set()
        self._comment_starts: list[int] = []
        self._comment_ends: list[int] = []
        self._declared: set[int] = set()

    def reset(self, text: str) -> None:
        self.text = text
        self.names = set()
        self._comment_starts: list[int] = []
        self._comment_ends: list[int] = []
        if "/" in text:
            for match in _COMMENT.finditer(text):
                self._comment_starts.append(match.start())
                self._comment_ends.append(match.end())
        # Where `struct` and `typedef` declare names: found once here, so the callback for
        # the (far more common) other identifiers is one set lookup.
        self._declared = {m.start(1) for m in _STRUCT_NAME.finditer(text)
                          if _starts_word(text, m.start()) and not self._in_comment(m.start())
                          } if "struct" in text else set()
        if "typedef" in text:
            self._declared |= self._typedef_names()

    def __call__(self, token: Any) -> Any:
        value = token.value
        if value in _KNOWN_TYPE_NAMES or value in self.names:
            text = self.text
            before = token.start_pos - 1
            while before >= 0 and text[before] in " \t\r\n":
                before -= 1
            if before < 0 or text[before] != "." or self._in_comment(before):
                token.type = "TYPE_NAME"
        elif token.start_pos in self._declared:
            self.names.add(value)
        return token

    def _in_comment(self, offset: int) -> bool:
        """Is `offset` inside a comment (the preprocessor keeps comments in its output)?"""
        index = bisect.bisect_right(self._comment_starts, offset) - 1
        return index >= 0 and offset < self._comment_ends[index]

    def _typedef_names(self) -> set[int]:
        """Start offsets of the names `typedef` statements declare: the identifiers outside
        brackets of any kind followed by `;`, `,` or `[` (`typedef struct { float x; } A, B[2];`
        declares A and B)."""
        text = self.text
        found: set[int] = set()
        for typedef in _TYPEDEF.finditer(text):
            if not _starts_word(text, typedef.start()) or self._in_comment(typedef.start()):
                continue
            depth = 0
            previous = None
            for token in _TYPEDEF_TOKEN.finditer(text, typedef.end()):
                value = token.group()
                if self._comment_starts and self._in_comment(token.start()):
                    continue
                if previous is not None and depth == 0 and value in ";,[":
                    found.add(previous)
                previous = token.start() if depth == 0 and value[0] in _IDENT_START else None
                if value in "{[(<":  # `<...>`: template arguments (`matrix<float, 4, 4>`)
                    depth += 1
                elif value in "}])>":
                    depth -= 1
                elif value == ";" and depth <= 0:
                    break
        return found


_KNOWN_TYPE_NAMES = BUILTIN_TYPE_NAMES | SURFACE_TYPE_NAMES


def _starts_word(text: str, offset: int) -> bool:
    """Whether a word starts at `offset` (what a leading `\\b` would check there)."""
    return offset == 0 or _WORD_CHAR.match(text, offset - 1) is None


class _AlwaysAcceptIdentifiers:
    """Asks Lark's contextual lexer to lex IDENTIFIER in every parser state.

    A state that wants a type but no plain identifier would otherwise have no
    IDENTIFIER pattern, and a type name (lexed as IDENTIFIER, then retyped)
    would not lex there.  Lark takes this setting only from a post-lexer; the
    post-lexer wrapper itself is removed again once the parser is built.
    """

    always_accept = ("IDENTIFIER",)

    def process(self, stream: Iterator[Any]) -> Iterator[Any]:
        return stream


_TYPE_NAMES = TypeNames()


def _lark_plugins() -> dict:
    """lark-cython's lexer and parser loop when installed (about 1.45x faster), else pure Lark."""
    if os.environ.get("SHADERGEN_PURE_LARK"):
        return {}
    try:
        import lark_cython
    except ImportError:
        return {}
    return lark_cython.plugins


@functools.lru_cache(maxsize=1)
def _parser() -> lark.Lark:
    """The grammar's LALR parser, its table read from the user's cache folder when there
    (`resources.cache_folder`).

    The load builds tens of thousands of small objects and frees almost none: the cyclic
    collector is paused meanwhile (as during a parse), which was a tenth of the load, and
    the long-lived result moved to the oldest generation without a walk."""
    with collector_paused():
        parser = _loaded_parser()
        promote_survivors()
    return parser


def _loaded_parser() -> lark.Lark:
    plugins = _lark_plugins()
    grammar = resources.grammar_text("hlsl.lark")
    options = {"parser": "lalr", "lexer": "contextual", "postlex": _AlwaysAcceptIdentifiers(),
               "lexer_callbacks": {"IDENTIFIER": _TYPE_NAMES}, "transformer": AstBuilder(),
               "maybe_placeholders": True, "_plugins": plugins}
    folder = resources.cache_folder("grammar")
    if folder is None:
        parser = lark.Lark(grammar, **options)
    else:
        parser = _cached_lark(grammar, folder, "cython" if plugins else "lark", options)
    parser.parser.lexer = parser.parser.lexer.lexer
    conf = getattr(parser.parser, "parser_conf", None)
    if conf is not None:  # an optimisation of Lark's internals: skipped if they change
        reductions.light_expansions(conf.callbacks)
        reductions.install(conf.callbacks, parser.parser.parser._parse_table)
        # The parser shifts the node of a token the lexer built it for (lexer.py), not the
        # token.
        for kind in BUILT_TOKENS:
            conf.callbacks[kind] = attrgetter("node")
    return parser


_TABLE_KEPT_S = 24 * 3600  # a table not written for this long is another grammar's, gone


def _cached_lark(grammar: str, folder: Path, flavour: str, options: dict[str, Any]
                ) -> lark.Lark:
    """Lark with its table cache in `folder` (Lark's `cache=`), one file per grammar text,
    Lark version, Python version and `flavour` (which parser loop loads it).

    Lark checks the file's own key (grammar, options, versions) on reading and builds the
    table again when the file is stale or damaged (a half-written one, which a process
    starting beside the one writing it may read, fails the same way); where it cannot
    write, it goes on without.  A changed grammar's table goes to a new file, not over one
    another process reads; then the tables of this flavour and Python that no process has
    written for a day are removed (two checkouts or interpreters sharing the folder keep
    theirs)."""
    python = "py{}{}".format(*sys.version_info[:2])
    key = hashlib.sha256(f"{grammar}|{lark.__version__}".encode())
    path = folder / f"hlsl-{flavour}-{python}-{key.hexdigest()[:16]}.lark-cache"
    if not path.exists():
        with contextlib.suppress(OSError):
            stale = time.time() - _TABLE_KEPT_S
            for old in folder.glob(f"hlsl-{flavour}-{python}-*.lark-cache"):
                if old.stat().st_mtime < stale:
                    old.unlink()
    return lark.Lark(grammar, cache=str(path), **options)


def _fast_lexer() -> FastLexer:
    """The hand-written lexer over the current parser (rebuilt when `_parser` is)."""
    return _fast_lexer_for(_parser())


@functools.lru_cache(maxsize=1)
def _fast_lexer_for(parser: lark.Lark) -> FastLexer:
    plugins = _lark_plugins()
    token = plugins["LexerThread"]._Token if plugins else lark.Token
    conf = getattr(parser.parser, "parser_conf", None)
    # Operands built by the lexer only where the parser shifts their nodes (see `_parser`).
    builds_operands = conf is not None and BUILT_TOKENS[0] in conf.callbacks
    return FastLexer(parser, token, cython=bool(plugins), known_types=_KNOWN_TYPE_NAMES,
                     operands=ast_builder if builds_operands else None)


def parse_text(text: str, source_map: SourceMap | None) -> TranslationUnit:
    """Parse preprocessed text into a TranslationUnit; syntax errors raise CompileError.

    One parse at a time per process (the lexer hack and the builder keep per-parse
    state in module globals); builds run in parallel as processes.
    """
    parser = _parser()
    AstBuilder.source_map = source_map
    _TYPE_NAMES.reset(text)
    # The parse allocates hundreds of thousands of small objects and frees almost
    # none: the cyclic collector would rescan the growing tree again and again
    # (measured: ~40% of the parse).  The tree holds no cycles, so it is paused.
    with collector_paused():
        try:
            try:
                return _fast_lexer().parse(text, _TYPE_NAMES)
            except (LexFailure, UnexpectedInput):
                # Lark's own lexer reads the text again, for its exact diagnostic.
                _TYPE_NAMES.reset(text)
            return parser.parse(text)
        except UnexpectedInput as error:
            raise CompileError(_syntax_diagnostic(error, text, source_map)) from None
        except RecursionError:
            raise CompileError(Diagnostic.error(
                "expression nested too deeply", Span(source_map, 0, 1))) from None
        finally:
            _TYPE_NAMES.release()
            promote_survivors()  # the new tree is long-lived

_EXPECTED_WORDS = {
    "SEMICOLON": "';'", "RPAR": "')'", "LPAR": "'('", "RBRACE": "'}'", "LBRACE": "'{'",
    "RSQB": "']'", "LSQB": "'['", "COMMA": "','", "COLON": "':'", "EQUAL": "'='",
    "MORETHAN": "'>'", "LESSTHAN": "'<'", "DOT": "'.'", "QMARK": "'?'",
    "IDENTIFIER": "an identifier", "TYPE_NAME": "a type", "INT": "an integer",
    "FLOAT": "a number", "STRING": "a string",
}


def _describe_expected(expected: set[str]) -> str:
    words = sorted({_EXPECTED_WORDS.get(name, "") for name in expected} - {""})
    expression_start = {"IDENTIFIER", "INT", "FLOAT", "LPAR"}
    if expression_start <= expected:
        operand_words = ("an identifier", "an integer", "a number", "a string", "a type", "'('")
        words = [w for w in words if w not in operand_words]
        words.insert(0, "an expression")
    if not words:
        return "something else"
    if len(words) > 4:
        words = words[:4] + ["..."]
    return " or ".join(words) if len(words) <= 2 else ", ".join(words)


def _syntax_diagnostic(error: UnexpectedInput, text: str,
                       source_map: SourceMap | None) -> Diagnostic:
    if isinstance(error, UnexpectedCharacters):
        offset = error.pos_in_stream
        char = text[offset] if offset < len(text) else ""
        if char == "\0":
            what = "NUL byte"
        elif char == "\ufffd":
            what = "byte that is not valid UTF-8"
        elif char == '"':
            what = "unterminated string"
        else:
            what = f"character {char!r}"
        return Diagnostic.error(f"unexpected {what}", Span(source_map, offset, offset + 1))
    if isinstance(error, UnexpectedEOF) or (
            isinstance(error, UnexpectedToken) and error.token.type == "$END"):
        expected = set(error.expected)
        offset = len(text.rstrip())
        wanted = "'}'" if "RBRACE" in expected else _describe_expected(expected)
        return Diagnostic.error(f"unexpected end of file: expected {wanted}",
                                Span(source_map, offset, offset + 1))
    assert isinstance(error, UnexpectedToken)
    token = error.token
    expected = set(error.expected)
    offset = token.start_pos or 0
    found = f"'{token.value}'"
    notes: list[Note] = []
    if "SEMICOLON" in expected and token.type != "SEMICOLON":
        previous = _previous_token_end(text, offset)
        message = f"expected ';' {_what_ends_here(error)}"
        if _in_render_type(error):
            message = ("expected ';' after a render type name (one name per entry: "
                       "'RenderType { alphatest; twosided; };')")
        span = Span(source_map, previous, previous + 1)
        notes.append(Note(f"before {found}", Span(source_map, offset, offset + 1).begin))
        return Diagnostic.error(message, span, notes)
    message = f"expected {_describe_expected(expected)} before {found}"
    if token.type == "TYPE_NAME":
        message = f"unexpected type name {found}: expected {_describe_expected(expected)}"
    return Diagnostic.error(message, Span(source_map, offset, offset + 1), notes)


_VALUE_TOKENS = frozenset({"IDENTIFIER", "INT", "FLOAT", "TRUE", "FALSE", "STRING", "RPAR", "RSQB",
                           "INCDEC"})


def _in_render_type(error: UnexpectedToken) -> bool:
    """Whether the parser is inside a `RenderType { ... }` block."""
    stack = getattr(getattr(error, "state", None), "value_stack", None) or []
    return any(getattr(t, "value", None) == "RenderType" for t in stack)


def _what_ends_here(error: UnexpectedToken) -> str:
    """'after expression' / 'at end of declaration', from the top of the parser's value stack."""
    state = getattr(error, "state", None)
    stack = getattr(state, "value_stack", None)
    if not stack:
        return "here"
    top = stack[-1]
    if isinstance(top, reductions.Expansion) and top.children:
        top = top.children[-1]  # an operator chain not reduced yet: `a + b` before a `}`
    if isinstance(top, ast.Expr) or getattr(top, "type", None) in _VALUE_TOKENS:
        return "after expression"
    closes_declaration = getattr(top, "type", "") == "RBRACE"
    if closes_declaration or isinstance(top, ast.Declarator | ast.InitList | list):
        return "at end of declaration"
    if getattr(top, "type", None) in ("BREAK", "CONTINUE", "DISCARD", "RETURN"):
        return f"after '{top}'"
    return "here"


def _previous_token_end(text: str, offset: int) -> int:
    """Where a missing ';' belongs: just after the last non-blank before the bad token."""
    index = offset - 1
    while index > 0 and text[index] in " \t\r\n":
        index -= 1
    return min(index + 1, offset)
