"""The hand-written lexer (frontend/lexer.py) must read exactly what Lark's contextual lexer reads.

Each input is parsed twice, once through the fast lexer and once through Lark's own
lexer, and the trees (structure and every node's span) must be equal; on invalid input
both paths must give the same diagnostic, because the fast path hands errors to Lark.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from shadergen.frontend import ast
from shadergen.frontend import parser as parser_module
from shadergen.frontend.lexer import LexFailure, _lark_order
from shadergen.frontend.parse import preprocess_source
from shadergen.util.diagnostics import CompileError

ROOT = Path(__file__).resolve().parents[1]
INPUTS = sorted([*ROOT.glob("tests/grammar_cases/*.hlsl"), *ROOT.glob("tests/hlsl/**/*.hlsl"),
                 *ROOT.glob("tests/surfaces/**/*.hlsl"), *ROOT.glob("samples/*.hlsl")])


def _lark_parse(text: str) -> ast.TranslationUnit:
    """Lark's own contextual lexer and parser, the reference the fast lexer must match."""
    parser_module._TYPE_NAMES.reset(text)
    try:
        return parser_module._parser().parse(text)
    finally:
        parser_module._TYPE_NAMES.reset("")


def _fast_parse(text: str) -> ast.TranslationUnit:
    parser_module._parser()
    parser_module._TYPE_NAMES.reset(text)
    try:
        return parser_module._fast_lexer().parse(text, parser_module._TYPE_NAMES)
    finally:
        parser_module._TYPE_NAMES.reset("")


def _spans(unit: ast.Node) -> list[tuple[str, int, int]]:
    found = []
    stack = [unit]
    while stack:
        node = stack.pop()
        if node.span is not None:
            found.append((type(node).__name__, node.span.start, node.span.end))
        stack.extend(node.children())
    return found


def _assert_same(text: str) -> None:
    reference = _lark_parse(text)
    fast = _fast_parse(text)
    assert fast == reference
    assert _spans(fast) == _spans(reference)


@pytest.mark.parametrize("path", INPUTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_files_read_the_same(path: Path) -> None:
    try:
        text = preprocess_source(path, [path.parent, path.parent / "include"]).text
        _lark_parse(text)
    except Exception:  # noqa: BLE001 - inputs meant to fail (or needing defines) are covered below
        pytest.skip("not valid on its own")
    _assert_same(text)


@pytest.mark.parametrize("text", [
    # `>>` closing two template argument lists is two `>` tokens.
    "Texture2D<vector<float, 4>> t; Buffer<vector<uint,2>>b;",
    # Soft keywords as names: modifiers and FX words outside the places they are keywords.
    "float line = 1; float sample = 2; float point, triangle, linear, centroid;"
    " float f() { return line + sample * point - triangle; }",
    "float g(in float in_, out float register_) { register_ = in_; return 0; }",
    # A struct's name after `.` is a member, elsewhere a type.
    "struct Foo { float x; }; struct Bar { Foo f; }; float h(Bar b) { return b . Foo.x; }",
    # Unary and binary `-`, `+`, `!`, `~`, comparison versus shift versus template brackets.
    "int k(int a, int b) { return -a - -b + +a + !b - ~a >> 1 >= a << 2 <= b > a < b; }",
    "void m() { int a = 1; a >>= 2; a <<= 1; a -= -1; a++; --a; a = a ? a : -a; }",
    # Numbers: `3.xx` is 3 swizzled, `.5`, `1e3`, `2.f`, `0x1Fu`, `1.5h`.
    "float4 n() { return float4(3.xx, .5, 1e3) + 2.f + 0x1Fu + 1.5h; }",
    # Comments between any tokens, at the end, and inside expressions across lines.
    "float /* a */ x // b\n = 1 /* c */ + // d\n 2; // end\n/* tail */\n",
    "",
    "  \n// only a comment\n",
    "[[vk::binding(0, 1)]] Texture2D t : register(t0); [numthreads(8, 8, 1)] void cs() {}",
    'float4 s() { printf_like("a" "b"); return 0; }',
    "#pragma pack_matrix(row_major)\nrow_major float4x4 M; typedef float2 F2; F2 q;",
    "typedef struct { float x; } Anon, Arr[2]; Anon a; Arr b;",
    # Member chains the lexer builds itself, up to a method call, with comments and blanks
    # between, keywords as members, indexing and `++` after them.
    "struct S { float4 v; float sample; float line; }; struct T { S s[2]; S u; };"
    " Texture2D t; SamplerState ss;"
    " float4 p(T a, S b) { b.v.x++; b.sample = b.line; a.s[0].v.xy = a.u.v.zw;"
    " return b.v.xyzw + b . /* c */ v.x + b.// d\n v.y + t.Sample(ss, b.v.xy) + b.v.xxxx"
    " .Length() + (b).v + 3.xx.x; }",
    # Declarations the lexer builds itself (`T name;`, `T name : SEMANTIC;`) in structs,
    # cbuffers, globals and blocks, and the ones it leaves to the parser.
    "struct V2 { float x; }; struct V { float4 pos : SV_Position; float2 uv /* c */ : TEXCOORD0;"
    " float line; V2 w; };"
    " cbuffer C : register(b0) { float4x4 M; float4 tint : packoffset(c4); float a, b; };"
    " Texture2D tex : register(t0); float4 g; float4 h : SEMANTIC; static float s;"
    " float4 f(V v) : SV_Target { float4 a; float b : X; float4 c = a; V d; return a + c; }",
    # Local declarations whose `T name =` the lexer builds, with more declarators after.
    "float g() { float x = 1, y, z[2] = { 1, 2 }; float2 w = { x, y }; bool e = x == y;"
    " const float k = 2; float4 q /* c */ = float4(x, y, k, e); return q.x + w.y; }",
    # Parameters the lexer builds (`T name`, `T name : SEMANTIC`) and the ones it leaves.
    "struct P { float x; }; float4 h(float4 p : SV_Position, float2 uv, P v, in float3 n :"
    " NORMAL, float line, float a = 1, float b[2], float c : C /* c */ ) : SV_Target"
    " { return p; } void k(void) {} float m(P q) { return q.x; }",
])
def test_tricky_tokens_read_the_same(text: str) -> None:
    _assert_same(text)


@pytest.mark.parametrize("text", [
    "float x = 1 @ 2;",            # a character no token starts with
    "float x = 1; /* unterminated",
    'float x = "unterminated;',
    "float x = ;",                 # a token the parser does not expect
    "float x",                     # end of file
    "Texture2D<float4>> t;",
    "float f() { return a.; }",
])
def test_errors_are_lark_diagnostics(text: str) -> None:
    with pytest.raises((LexFailure, Exception)):
        _fast_parse(text)
    with pytest.raises(CompileError) as error:
        parser_module.parse_text(text, None)
    expected = parser_module._syntax_diagnostic
    try:
        _lark_parse(text)
    except Exception as lark_error:  # noqa: BLE001 - the UnexpectedInput Lark raises
        assert error.value.diagnostics[0].message == expected(lark_error, text, None).message
    else:
        pytest.fail("Lark accepted the text")


def test_frequent_tokens_go_first_only_where_no_other_terminal_could_match() -> None:
    """The master pattern tries identifiers and brackets first, but not `.`, which also
    starts a number (`.5`), nor `=`, which also starts `==`."""
    order = parser_module._fast_lexer().order
    assert order[:2] == ["IDENTIFIER", "LPAR"]
    assert order.index("FLOAT") < order.index("DOT")
    assert order.index("BINOP2") < order.index("EQUAL")
    for text in (".5", "==", "a", "(", "<<=", "::"):
        assert _first_token(text)[0] == _lark_first(text)


def test_fixed_tokens_take_the_kind_of_the_first_terminal_with_their_text() -> None:
    """Brackets and operators close no group of the master pattern: their kind is looked up
    by their text.  Each string of each such terminal, alone and before what could extend
    it, reads as the terminal Lark's order matches first, with the same text (`<` is
    BINOP1, not LESSTHAN; `<<=` one ASSIGN_OP; `.` a DOT but `.5` a FLOAT)."""
    fixed = parser_module._fast_lexer()._fixed
    assert {"(", "<", "<<=", "::", "."} <= fixed.keys() and "0" not in fixed
    for string in fixed:
        for text in (string, string + "=", string + string, string + "5", string + "x"):
            if text.startswith(("//", "/*")):
                continue  # a comment
            kind, value = _first_token(text)
            expected = _lark_first(text)
            pattern = parser_module._parser().lexer_conf.terminals_by_name[expected].pattern
            assert (kind, value) == (expected, re.match(pattern.to_regexp(), text).group())


def _first_token(text: str) -> tuple[str, str]:
    """The kind and text of the first token the lexer reads in `text`."""
    tokens: list = []
    parser_module._fast_lexer().scan(text, tokens)
    return tokens[0].type, tokens[0].value


def _lark_first(text: str) -> str:
    """The terminal Lark's own order matches first at the start of `text` (keywords, which
    the master pattern reads as identifiers, left out)."""
    conf = parser_module._parser().lexer_conf
    for terminal in _lark_order(list(conf.terminals)):
        keyword = terminal.pattern.type == "str" and terminal.pattern.value.isalpha()
        if (terminal.name not in conf.ignore and not keyword
                and re.match(terminal.pattern.to_regexp(), text)):
            return terminal.name
    raise AssertionError(text)
