"""The printer: print(parse(x)) re-parses to an equal tree, with parentheses only where needed."""

from __future__ import annotations

import pytest
from conftest import CORPUS, GRAMMAR_CASES, SAMPLES

from shadergen import parse
from shadergen.frontend.printer import print_hlsl

FILES = sorted([*SAMPLES.glob("*.hlsl"), *GRAMMAR_CASES.glob("*.hlsl"), *CORPUS.glob("*.hlsl")])


def _include_dirs(path):
    return [path.parent, path.parent / "include"]


@pytest.mark.parametrize("path", FILES, ids=[f"{p.parent.name}/{p.name}" for p in FILES])
def test_round_trip(path):
    tree = parse(path, include_dirs=_include_dirs(path))
    printed = print_hlsl(tree)
    again = parse(printed)
    assert again == tree
    assert print_hlsl(again) == printed, "printing is not a fixed point"


def _expr(text: str) -> str:
    printed = print_hlsl(parse(f"void f() {{ x = {text}; }}"))
    line = next(line for line in printed.splitlines() if "x = " in line)
    return line.strip()[len("x = "):-1]


@pytest.mark.parametrize(("source", "expected"), [
    ("(a - b) - c", "a - b - c"),
    ("a - (b - c)", "a - (b - c)"),
    ("(a + b) * c", "(a + b) * c"),
    ("a + (b * c)", "a + b * c"),
    ("a << (1 + 2)", "a << 1 + 2"),
    ("(a << 1) + 2", "(a << 1) + 2"),
    ("a | (b ^ (c & d))", "a | b ^ c & d"),
    ("(a ? b : c) ? d : e", "(a ? b : c) ? d : e"),
    ("a ? b : (c ? d : e)", "a ? b : c ? d : e"),
    ("-(-a)", "- -a"),
    ("-(a * b)", "-(a * b)"),
    ("(-a) * b", "-a * b"),
    ("!(a == b)", "!(a == b)"),
    ("(float3)(a + b)", "(float3)(a + b)"),
    ("(float3)a.xyz", "(float3)a.xyz"),
    ("((float4)a).x", "((float4)a).x"),
    ("(a = b)", "a = b"),
    ("f((a, b))", "f((a, b))"),
    ("(1.0f).xxx", "(1.0f).xxx"),
    ("y += (z = 1)", "y += z = 1"),
    # postfix forms bind tighter than any operator; an operator's operand of them is bare
    ("-(a.x)", "-a.x"), ("-(a[1])", "-a[1]"), ("-(f(a))", "-f(a)"), ("(a++) * b", "a++ * b"),
    ("(float3)(t.Sample(s, uv))", "(float3)t.Sample(s, uv)"), ("!(float2(a, b))", "!float2(a, b)"),
    ("(a + b).x", "(a + b).x"), ("(-a)[0]", "(-a)[0]"), ("(a ? b : c).x", "(a ? b : c).x"),
])
def test_parentheses_where_precedence_needs_them(source, expected):
    assert _expr(source) == expected


def test_literals_keep_their_spelling():
    assert _expr("1.0f + 2h + .5 + 5. + 1e-3 + 0x1Fu + 017 + 3u") == \
        "1.0f + 2h + .5 + 5. + 1e-3 + 0x1Fu + 017 + 3u"


def test_declaration_order_and_names_are_kept():
    source = ("float b; struct S { float3 p : POSITION; }; float a;"
              " float4 f(S s) : SV_Target { return 0; }")
    printed = print_hlsl(parse(source))
    order = [printed.index(word) for word in ("float b;", "struct S", "float a;", "float4 f(S s)")]
    assert order == sorted(order)


def test_declarators_keep_dims_semantics_registers_and_annotations():
    source = ("static const float2 k[] = { float2(1, 2), { 3, 4 } };\n"
              "cbuffer C : register(b1) { row_major float4x4 m : packoffset(c0); };\n"
              "Texture2D<float4> t : register(t3);\n"
              'float g <string UIName = "Gloss"; float UIMin = 0;> = 0.5;\n')
    printed = print_hlsl(parse(source))
    assert "static const float2 k[] = { float2(1, 2), { 3, 4 } };" in printed
    assert "cbuffer C : register(b1)" in printed
    assert "row_major float4x4 m : packoffset(c0);" in printed
    assert "Texture2D<float4> t : register(t3);" in printed
    assert 'float g <string UIName = "Gloss"; float UIMin = 0;> = 0.5;' in printed


def test_a_converted_comma_keeps_its_parentheses(tmp_path):
    # the checker wraps an implicitly converted `(a, b)` in a Convert, printed bare in
    # HLSL: unparenthesised, `t = a, b;` assigns a (and `f(a, b)` calls another overload)
    from shadergen.build.translate import translate

    path = tmp_path / "comma.hlsl"
    path.write_text("float f(float x) { return x; }\n"
                    "float4 main() : SV_Target {\n"
                    "    int a = 1, b = 2; float t; t = (a, b); float u = (a, b);\n"
                    "    return f((a, b)) + t + (t > 0 ? (a, b) : t) + u; }\n")
    hlsl = translate(path, "ps", "main", validate=False, target="hlsl").hlsl
    assert "t = (a, b);" in hlsl and "float u = (a, b);" in hlsl
    assert "f((a, b))" in hlsl and "? (a, b) :" in hlsl
