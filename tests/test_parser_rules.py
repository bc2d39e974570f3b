"""Parser rules that golden dumps alone would not prove: precedence by evaluation, the
type-name lexer hack, contextual keywords, and spans."""

from __future__ import annotations

import operator
import re

import pytest
from conftest import GRAMMAR_CASES

from shadergen import parse
from shadergen.frontend import ast
from shadergen.frontend.ast_builder import _flatten
from shadergen.util.diagnostics import CompileError
from shadergen.util.source import Span

_OPERATORS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "<<": operator.lshift,
              ">>": operator.rshift, "&": operator.and_, "|": operator.or_, "^": operator.xor,
              "==": operator.eq, "!=": operator.ne, "<": operator.lt, ">": operator.gt,
              "<=": operator.le, ">=": operator.ge}


class _Evaluator:
    """Evaluates integer/bool expressions with C semantics, to check the tree's grouping."""

    def __init__(self, env: dict[str, int]) -> None:
        self.env = env

    def __call__(self, e: ast.Expr) -> int:
        if isinstance(e, ast.Literal):
            return {"true": 1, "false": 0}.get(e.text) if e.kind == "bool" else int(e.text, 0)
        if isinstance(e, ast.Identifier):
            return self.env[e.name]
        if isinstance(e, ast.Unary):
            if e.op in ("++", "--"):
                self.env[e.operand.name] += 1 if e.op == "++" else -1
                return self.env[e.operand.name]
            value = self(e.operand)
            return {"-": -value, "+": value, "!": int(not value), "~": ~value}[e.op]
        if isinstance(e, ast.Postfix):
            value = self.env[e.operand.name]
            self.env[e.operand.name] += 1 if e.op == "++" else -1
            return value
        if isinstance(e, ast.Conditional):
            return self(e.then) if self(e.cond) else self(e.else_)
        if isinstance(e, ast.Assign):
            value = self(e.value)
            if e.op != "=":
                value = self._binary(e.op[:-1], self.env[e.target.name], value)
            self.env[e.target.name] = value
            return value
        if isinstance(e, ast.Binary):
            if e.op == "&&":
                return int(bool(self(e.left)) and bool(self(e.right)))
            if e.op == "||":
                return int(bool(self(e.left)) or bool(self(e.right)))
            return self._binary(e.op, self(e.left), self(e.right))
        raise AssertionError(f"cannot evaluate {type(e).__name__}")

    @staticmethod
    def _binary(op: str, a: int, b: int) -> int:
        if op == "/":
            return int(a / b)
        if op == "%":
            return a - int(a / b) * b
        return int(_OPERATORS[op](a, b))


def test_precedence_case_evaluates_to_the_values_in_its_comments():
    """Each `rN = expr; // ... = V` line: evaluating our tree gives V (checked by gcc)."""
    path = GRAMMAR_CASES / "precedence.hlsl"
    expected: dict[str, int] = {}
    for line in path.read_text().splitlines():
        match = re.match(r"\s*(?:int|bool) (r\d+) = .*//.*?(-?\d+|true|false)\s*$", line)
        if match:
            value = match.group(2)
            expected[match.group(1)] = {"true": 1, "false": 0}.get(value) \
                if value in ("true", "false") else int(value)
    assert len(expected) >= 14
    function = parse(path).decls[0]
    evaluate = _Evaluator({"a": 10, "b": 3, "c": 2, "d": 5, "e": 7, "t": 1, "f": 0})
    got = {}
    for stmt in function.body.stmts:
        if isinstance(stmt, ast.DeclStmt):
            for declarator in stmt.decl.declarators:
                if declarator.init is not None:
                    got[declarator.name] = evaluate(declarator.init)
                evaluate.env[declarator.name] = got.get(declarator.name, 0)
        elif isinstance(stmt, ast.ExprStmt):
            evaluate(stmt.expr)
    assert {name: got[name] for name in expected} == expected
    assert evaluate.env["x"] == 6 and evaluate.env["y"] == 4


def _init(source: str) -> ast.Expr:
    unit = parse(source)
    function = next(d for d in unit.decls if isinstance(d, ast.FunctionDecl))
    return function.body.stmts[-1].decl.declarators[0].init


def test_struct_name_makes_a_cast_and_a_variable_makes_a_subtraction():
    cast = _init("struct Foo { float a; }; void f() { float x; Foo y = (Foo)-x; }")
    assert isinstance(cast, ast.Cast) and cast.type.name == "Foo"
    sub = _init("void f() { float a, x; float y = (a)-x; }")
    assert isinstance(sub, ast.Binary) and sub.op == "-"


def test_a_struct_right_after_a_word_ending_in_struct_declares_its_type():
    """`construct`/`destruct` end in "struct": their match must not swallow the keyword
    after them (the struct's name then never became a type: a syntax error)."""
    for word in ("construct", "destruct", "obstruct(1)"):
        cast = _init(f"// {word}\nstruct Foo {{ float a; }}; void f() {{ float x; "
                     "Foo y = (Foo)-x; }")
        assert isinstance(cast, ast.Cast) and cast.type.name == "Foo"


def test_typedef_names_become_types_after_their_declaration():
    unit = parse("typedef float4 Color, Tint[2]; Color c; Tint t;"
                 " float4 g(Color x) { return (Color)x; }")
    assert [d.type.name for d in unit.decls[1:3]] == ["Color", "Tint"]
    assert isinstance(unit.decls[3].body.stmts[0].value, ast.Cast)


def test_type_names_in_comments_and_after_a_dot_stay_names():
    unit = parse("// struct Fake; typedef float Bogus;\n"
                 "struct S { float texture; };\n"
                 "float f(S s) { float Fake = 1, Bogus = 2; return s.texture + Fake + Bogus; }")
    ret = unit.decls[1].body.stmts[-1].value
    assert isinstance(ret.left.left, ast.Member) and ret.left.left.name == "texture"


def test_contextual_keywords_are_identifiers_elsewhere():
    unit = parse("float f(float sample, float line, float point) "
                 "{ float linear = sample + line; return linear * point; }")
    names = {n.name for n in ast.walk(unit) if isinstance(n, ast.Identifier)}
    assert names == {"sample", "line", "point", "linear"}


def test_nested_template_closes_with_double_angle():
    unit = parse("Texture2D<vector<float, 4>> t; Texture2DMS<float4, 8> ms;")
    assert unit.decls[0].type.args[0].name == "vector"
    assert unit.decls[0].type.args[0].args[1] == 4
    assert unit.decls[1].type.args[1] == 8


def test_shift_operators_still_work_after_templates():
    expr = _init("Texture2D<float4> t; void f() { uint a; uint b = a >> 2 << 1; }")
    assert expr.op == "<<" and expr.left.op == ">>"


def test_spans_point_at_the_original_text(tmp_path):
    path = tmp_path / "s.hlsl"
    path.write_text("#define K 2\nfloat f(float x)\n{\n  return x *\n    K;\n}\n")
    function = parse(path).decls[0]
    ret = function.body.stmts[0]
    assert (ret.span.line, ret.span.column) == (4, 3)
    assert (ret.span.end_line, ret.span.end_column) == (5, 6)
    literal = ret.value.right
    assert literal.span.begin.macro.name == "K"
    assert (literal.span.line, literal.span.column) == (5, 5)
    assert (function.span.line, function.body.span.end_line) == (2, 6)


@pytest.mark.parametrize(("source", "message"), [
    ("float a + b = c;", "expected"),
    ("void f() { float a, b, c; a + b = c; }", "expression is not assignable"),
    ("void f(float) {}", "expected a parameter name after 'float'"),
])
def test_invalid_forms_are_diagnosed(source, message):
    with pytest.raises(CompileError) as error:
        parse(source)
    assert message in error.value.diagnostics[0].message


def test_a_span_given_by_position_is_the_span_and_never_a_field():
    """The span is each node class's last parameter, which the builder passes by position:
    a span in a field's place (a node built with a field left out) would show here."""
    assert ast.Identifier("x").span is None
    span = Span(None, 0, 1)
    node = ast.Declarator("x", [], [], None, None, None, span)
    assert node.span is span and node.sampler_state is None
    for path in sorted(GRAMMAR_CASES.glob("*.hlsl")):
        for node in ast.walk(parse(path)):
            assert isinstance(node.span, Span), (path.name, node)
            for name in node._child_fields:
                value = getattr(node, name)
                items = value if isinstance(value, list) else [value]
                assert not any(isinstance(item, Span) for item in items), (path.name, node, name)


_SPANNED = ("struct S { float4 v; float4 get() { return v; } };\n"
            "[numthreads(8, 1, 1)] [[vk::binding(0, 1)]] float g(float a, float b) {\n"
            "  S s; float x = 1, y, z <float k = 1;>, w = f(a, b) * 2;\n"
            "  return f() + f(a, b) + float2(a, b).x + float2().x + s.get().x + s.v.get2(a)\n"
            "    + (a < b ? a : b);\n"
            "}\n"
            "struct { float q; } t; typedef struct { int n; } N; static float h(float c);"
            " float m(float c);\n")


@pytest.mark.parametrize(("kind", "texts"), [
    (ast.Call, ["f(a, b", "f", "f(a, b"]),  # to the last argument, or the name
    (ast.Construct, ["float2(a, b", "float2"]),
    (ast.MethodCall, ["s.get", "s.v.get2(a"]),
    (ast.Attribute, ["[numthreads(8, 1, 1)]", "[[vk::binding(0, 1)]]"]),
    # to the value, else back to the annotations (to the last one's value) or the name
    (ast.Declarator, ["v", "s", "x = 1", "y", "z <float k = 1", "w = f(a, b) * 2", "q", "t",
                      "n"]),
    (ast.Conditional, ["a < b ? a : b"]),
    (ast.StructDecl, [_SPANNED[:_SPANNED.index(";\n") + 1], "struct { float q; } t;",
                      "typedef struct { int n; } N;"]),
    # from the attributes or the return type to the body, else (a prototype) to the last
    # parameter; a member function's span is its return type (its `_Method` has none)
    (ast.FunctionDecl, ["float4", _SPANNED[_SPANNED.index("[num"):_SPANNED.index("}\nstruct") + 1],
                        "float h(float c", "float m(float c"]),
])
def test_spans_of_calls_declarators_and_operators(kind, texts) -> None:
    """The spans the builder takes from a node's bounding children without a search: each
    covers the text the generic search (first positioned child to last) gives."""
    tree = parse(_SPANNED)
    found = [_SPANNED[node.span.start:node.span.end] for node in ast.walk(tree)
             if type(node) is kind]
    assert found == texts


def test_declarations_spread_and_empty_ones_dropped() -> None:
    """A struct with a variable (two declarations from one rule) is spread into its block
    and the translation unit; a stray `;` declares nothing; a list with neither is kept."""
    tree = parse("struct A { float x; } a;; float f() { struct B { float y; } b; return b.y; }")
    assert [type(decl) for decl in tree.decls] == [ast.StructDecl, ast.VarDecl,
                                                   ast.FunctionDecl]
    assert [type(stmt) for stmt in tree.decls[2].body.stmts] == [ast.StructDecl, ast.DeclStmt,
                                                                  ast.Return]
    items = [ast.EmptyStmt()]
    assert _flatten(items) is items
    assert _flatten([None, [*items, items[0]], None]) == [items[0], items[0]]
