"""Semantic analysis: types, symbols, conversions made explicit, and each diagnostic."""

from __future__ import annotations

import pytest
from conftest import CORPUS, ROOT, SAMPLES

from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.check import check
from shadergen.semantics.checker import _Checker
from shadergen.util.test_support import corpus_header


def _errors(source: str) -> list[str]:
    return [d.message for d in check(source).errors]


def _only_error(source: str):
    errors = check(source).errors
    assert len(errors) == 1, [d.message for d in errors]
    return errors[0]


# ---------------------------------------------------------------- clean on real code


@pytest.mark.parametrize("path", sorted(CORPUS.glob("*.hlsl")), ids=lambda p: p.name)
def test_corpus_checks_clean(path):
    _, _, includes, defines = corpus_header(path)
    checked = check(path, include_dirs=includes, defines=defines)
    assert [str(d.location) + " " + d.message for d in checked.errors] == []


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.surf.hlsl")), ids=lambda p: p.name)
def test_samples_check_clean(path):
    checked = check(path, include_dirs=[SAMPLES])
    assert [str(d.location) + " " + d.message for d in checked.errors] == []
    assert checked.surface is not None


# ---------------------------------------------------------------- types and conversions


def _function(source: str):
    checked = check(source)
    assert checked.errors == [], [d.message for d in checked.errors]
    function = [d for d in checked.unit.decls if isinstance(d, ast.FunctionDecl)][-1]
    return checked, function


def test_expression_types():
    checked, f = _function(
        "float4x4 m; float4 g(float3 p, int i, Texture2D<float> t, SamplerState s) {"
        " float4 a = mul(float4(p, 1), m); float b = dot(p, p); int3 c = int3(i, i, i) << 1;"
        " float d = t.Sample(s, p.xy); return a + b + (float4)c.xyzx + d; }")
    types = {d.declarators[0].name: checked.model.type_of(_unwrap(d.declarators[0].init))
             for d in (s.decl for s in f.body.stmts if isinstance(s, ast.DeclStmt))}
    assert {k: str(v) for k, v in types.items()} == {
        "a": "float4", "b": "float", "c": "int3", "d": "float"}


def _unwrap(e):
    while isinstance(e, ast.Convert):
        e = e.operand
    return e


def test_implicit_conversions_become_convert_nodes():
    checked, f = _function("void g(float4 v, int i) { float4 a = 1; float3 b = v; float c = i; }")
    inits = [s.decl.declarators[0].init for s in f.body.stmts]
    assert [(c.kind, str(c.type)) for c in inits] == [
        ("splat", "float4"), ("truncate", "float3"), ("convert", "float")]
    warnings = [d.message for d in checked.diagnostics if d.severity.value == "warning"]
    assert warnings == ["implicit truncation of vector type from 'float4' to 'float3'"]


def test_binary_operands_are_converted_to_the_common_type():
    checked, f = _function("float3 g(float3 v, int i) { return v * i; }")
    product = f.body.stmts[0].value
    assert isinstance(product.right, ast.Convert) and str(product.right.type) == "float3"
    assert str(checked.model.type_of(product)) == "float3"


def test_swizzles_and_matrix_elements():
    checked, f = _function("float4 g(float4 v, float4x4 m) {"
                           " float2 a = v.zw; float3 b = v.rgb; float c = m._m23;"
                           " float2 d = m._11_22; float4 e = m[1]; return float4(a, c, d.x); }")
    assert [str(checked.model.type_of(s.decl.declarators[0].init)) for s in f.body.stmts[:5]] == [
        "float2", "float3", "float", "float2", "float4"]


def test_user_overloads_pick_the_best_match():
    checked, f = _function("float h(float x) { return x; } int h(int x) { return x; }"
                           " void g() { float a = h(1.0f); int b = h(2); }")
    calls = [s.decl.declarators[0].init for s in f.body.stmts]
    assert [checked.model.symbols[id(_unwrap(c))].signature() for c in calls] == [
        "float h(float)", "int h(int)"]


def test_typedefs_structs_and_arrays():
    checked, f = _function("struct L { float3 dir; float4 color[2]; }; typedef L Light;"
                           " float3 g(Light l[4]) { return l[2].color[1].rgb * l[0].dir; }")
    assert str(checked.model.type_of(f.body.stmts[0].value)) == "float3"


def test_legacy_for_loop_scope_is_a_warning():
    checked = check("int g() { for (int i = 0; i < 4; i++) {} return i; }")
    assert checked.errors == []
    assert any("legacy HLSL scope" in d.message for d in checked.diagnostics)


# ---------------------------------------------------------------- diagnostics


def test_unknown_identifier_suggests_a_name():
    error = _only_error("float g(float radius) { return raduis * 2; }")
    assert error.message == "use of undeclared identifier 'raduis'; did you mean 'radius'?"
    assert (error.location.line, error.location.column) == (1, 32)


def test_wrong_argument_count_lists_candidates():
    error = _only_error("float h(float a, float b) { return a + b; }\nfloat g() { return h(1); }")
    assert error.message == "wrong number of arguments to 'h': 1 given, expected 2"
    assert error.location.line == 2
    assert [n.message for n in error.notes] == ["candidate: float h(float, float)"]


def test_wrong_argument_type():
    error = _only_error("struct S { float a; }; float h(S s) { return s.a; }"
                        " float g(float x) { return h(x); }")
    assert error.message == "no overload of 'h' takes (float)"


def test_intrinsic_arity_and_mismatch_list_candidates():
    assert "wrong number of arguments to 'lerp'" in _only_error(
        "float g(float a) { return lerp(a, a); }").message
    error = _only_error("float3 g(float2 a) { return cross(a, a); }")
    assert error.message.startswith("no overload of 'cross'")
    assert any("cross" in n.message for n in error.notes)


def test_ambiguous_user_overload():
    error = _only_error("void h(int a, float b) {} void h(float a, int b) {}"
                        " void g() { h(1, 2); }")
    assert error.message == "call to 'h' is ambiguous"
    assert len(error.notes) == 2


@pytest.mark.parametrize(("expr", "message"), [
    ("v.xyrg", "invalid swizzle '.xyrg': 'xyzw' and 'rgba' cannot be mixed"),
    ("v.xyzwx", "invalid swizzle '.xyzwx': at most 4 components"),
    ("v.qq", "invalid swizzle '.qq' on 'float2'"),
    ("v.z", "invalid swizzle '.z': 'float2' has 2 components"),
])
def test_invalid_swizzles(expr, message):
    assert _errors(f"float g(float2 v) {{ return {expr}.x; }}")[0] == message


def test_write_mask_may_not_repeat():
    assert _errors("void g(inout float4 v) { v.xx = 1; }") == [
        "write mask '.xx' names a component twice"]


@pytest.mark.parametrize(("source", "fragment"), [
    ("static const float k = 1; void g() { k = 2; }", "'k' is const"),
    ("float u; void g() { u = 2; }", "'u' is a uniform"),
    ("cbuffer C { float4 tint; }; void g() { tint.r = 1; }", "'tint' is a uniform"),
    ("void g() { 1 = 2; }", "cannot assign to a literal"),
])
def test_assignments_to_read_only_targets(source, fragment):
    assert fragment in _only_error(source).message


def test_assignment_to_surface_input():
    error = _only_error(SURFACE.replace("output.uv0 = input.uv0;",
                                        "input.uv0 = 0; output.uv0 = input.uv0;"))
    assert "cannot assign to 'input.uv0': 'input' is the function's input" in error.message


def test_missing_return():
    error = _only_error("float g(float x)\n{\n    if (x > 0) return 1;\n}\n")
    assert error.message == "function 'g' does not return a value on every path"
    assert error.location.line == 1


def test_returns_through_if_else_and_switch_are_complete():
    assert _errors("int g(int x) { if (x) return 1; else return 2; }") == []
    assert _errors("int g(int x) { switch (x) { case 0: return 1; default: return 2; } }") == []


def test_recursion_shows_the_cycle():
    error = _only_error("float a(float x);\nfloat b(float x) { return a(x); }\n"
                        "float a(float x) { return b(x); }\n")
    assert error.message in ("recursion is not allowed in HLSL: b -> a -> b",
                             "recursion is not allowed in HLSL: a -> b -> a")


@pytest.mark.parametrize("body", [
    "return tex + 1;", "return s * 2;", "float4 v = tex; return v;",
])
def test_textures_and_samplers_are_not_values(body):
    errors = _errors(f"Texture2D tex; SamplerState s; float4 g() {{ {body} }}")
    assert any("cannot be used as a value" in e or "cannot convert" in e for e in errors), errors


# ---------------------------------------------------------------- surface rules

SURFACE = """
TextureResource { Texture2D diffuseTex; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.uv0 = input.uv0;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb;
    return output;
}
"""


def test_surface_fields_are_collected_with_types():
    checked = check(SURFACE)
    assert checked.errors == []
    uses = {(u.struct, u.name, str(u.type), u.write) for u in checked.surface.uses}
    assert uses == {
        ("VTX_FUNC_INPUT", "position", "float3", False),
        ("VTX_FUNC_INPUT", "uv0", "float2", False),
        ("VTX_FUNC_OUTPUT", "position", "float4", True),
        ("VTX_FUNC_OUTPUT", "uv0", "float2", True),
        ("SUF_FUNC_INPUT", "uv0", "float2", False),
        ("SUF_FUNC_OUTPUT", "diffuse", "float3", True),
    }
    assert checked.surface.vertex_outputs == {"position": T.VectorType(T.FLOAT, 4),
                                              "uv0": T.VectorType(T.FLOAT, 2)}


def test_unknown_vertex_input_lists_the_available_fields():
    error = _only_error(SURFACE.replace("input.uv0;\n    return", "input.nromal;\n    return"))
    assert error.message == ("'VTX_FUNC_INPUT' has no field 'nromal' (did you mean 'normal'?);"
                             " available: position, normal, tangent, uv0, uv1, color")


def test_surface_input_field_not_written_by_the_vertex_function():
    error = _only_error(SURFACE.replace("input.uv0).rgb", "input.uv1).rgb"))
    assert error.message == (
        "'SUF_FUNC_INPUT' has no field 'uv1'; vtxFunc writes: position, uv0; derived inputs: "
        "worldPos, viewDir, worldNormal, worldRefl, screenPos, color, isFrontFace")


def test_entry_point_signature():
    error = _only_error(SURFACE.replace("SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)",
                                        "SUF_FUNC_OUTPUT sufFunc(VTX_FUNC_INPUT input)"))
    assert "surface entry 'sufFunc' must be declared as" in error.message


def test_surface_without_surface_function():
    error = _only_error(SURFACE[:SURFACE.index("SUF_FUNC_OUTPUT sufFunc")])
    assert "surface file defines no 'sufFunc'" in error.message


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.surf.hlsl")), ids=lambda p: p.name)
def test_sample_expression_types_match_golden(path, golden):
    checked = check(path, include_dirs=[SAMPLES])
    name = path.name.removesuffix(".surf.hlsl") + ".types"
    golden.check(ROOT / "tests" / "golden" / "types" / name, checked.model.dump(checked.unit))


def test_redefinition_in_one_scope_is_an_error_but_shadowing_is_not():
    error = _only_error("void g() { float a = 1; int a = 2; }")
    assert error.message == "redefinition of 'a'"
    assert error.notes[0].message == "previous definition is here"
    assert _errors("float a; void g() { float a = 1; { int a = 2; } }") == []


def test_a_struct_defined_twice_is_an_error():
    error = _only_error("struct X { float a; float m() { return a; } };\n"
                        "struct X { float b; };\n")
    assert error.message == "redefinition of struct 'X'" and error.location.line == 2


def test_prototype_default_arguments_apply_to_the_definition():
    assert _errors("float h(float x, float s = 2.0f);\n"
                   "float h(float x, float s) { return x * s; }\n"
                   "float g() { return h(1) + h(1, 3); }") == []


def test_texture_mips_and_samples_index_like_arrays():
    checked, f = _function("Texture2D<float4> t; Texture2DMS<float, 4> ms;"
                           " float4 g(uint2 p) { return t.mips[1][p] + ms.sample[2][p]; }")
    assert str(checked.model.type_of(_unwrap(f.body.stmts[0].value))) == "float4"


def test_engine_names_are_only_predeclared_for_surfaces():
    assert _errors("float4 g(float3 p) { return mul(float4(p, 1), worldViewProj); }") == [
        "use of undeclared identifier 'worldViewProj'"]


@pytest.mark.parametrize("source", [
    # each once a false error (glslang accepts all of them)
    "float4 g(float3 v, float4x4 m) { return mul(v, m); }",
    "static const uint N = 3; uint pick(float t[3]) { return t[0] > 1; }"
    " uint g() { float a[N]; a[0] = a[1] = a[2] = 2; return pick(a); }",
    "float k[] = { 1, 2, 3 }; float sum3(float t[3]) { return t[0] + t[1] + t[2]; }"
    " float g() { return sum3(k); }",
    "float max(float3 v) { return max(max(v.x, v.y), v.z); } float g(float3 c) { return max(c); }",
    "float3 g(float x) { float1 k = x; float3 v = k; return v; }",
    "Texture2D<float> t; int g() { int w, h; t.GetDimensions(w, h); return w + h; }",
    "float g() { struct Local { float a; }; Local l; l.a = 1; return l.a; }",
])
def test_formerly_false_errors(source):
    assert _errors(source) == []


def test_struct_member_functions_see_the_fields():
    checked, f = _function("struct Shape { float r; float area() { return 3.14f * r * r; }"
                           " float scaled(float k) { return area() * k; } };"
                           " float g() { Shape s; s.r = 2; return s.scaled(2); }")
    assert str(checked.model.type_of(_unwrap(f.body.stmts[-1].value))) == "float"
    assert _only_error("struct Shape { float r; float area() { return r; } };"
                       " float g() { Shape s; return s.area(1); }").message == \
        "wrong number of arguments to 'Shape.area': 1 given, expected 0"


@pytest.mark.parametrize(("source", "message"), [
    ("void g() { const float a = 1; a++; }", "'a' is const"),
    ("cbuffer C { float k; }; void g() { k--; }", "'k' is a uniform"),
    ("float g(const float x) { x = 2; return x; }", "'x' is const"),
    ("void h(out float y) { y = 1; } float g(const float x) { h(x); return x; }", "'x' is const"),
    ("void g() { break; }", "'break' outside a loop or switch"),
    ("void g(int i) { switch (i) { case 0: continue; } }", "'continue' outside a loop"),
    ("struct S { float a; float a; };", "duplicate field 'a' in struct 'S'"),
])
def test_more_invalid_constructs(source, message):
    assert message in _only_error(source).message


@pytest.mark.parametrize("body", [
    "for (; true; ) { x += 1; if (x > 3) return x; }",
    "do { x += 1; return x; } while (x > 0);",
    "while (1) { if (x > 3) return x; x += 1; }",
])
def test_loops_that_only_exit_by_returning(body):
    assert _errors(f"float g(float x) {{ {body} }}") == []


def test_a_loop_that_can_break_does_not_count_as_returning():
    assert _errors("float g(float x) { while (true) { if (x > 1) break; return x; } }") == [
        "function 'g' does not return a value on every path"]


def test_conditions_are_converted_to_bool_explicitly():
    checked, f = _function("float g(float x, int3 m) { if (x) return 1; bool3 b = !m;"
                           " return b.x ? 2 : 3; }")
    condition = f.body.stmts[0].cond
    assert isinstance(condition, ast.Convert) and str(condition.type) == "bool"
    negated = f.body.stmts[1].decl.declarators[0].init
    assert isinstance(negated.operand, ast.Convert) and str(negated.operand.type) == "bool3"


def test_copies_of_surface_inputs_may_be_written():
    source = SURFACE.replace("output.uv0 = input.uv0;",
                             "VTX_FUNC_INPUT copy = input; copy.uv0 *= 2; output.uv0 = copy.uv0;")
    assert _errors(source) == []


def test_a_binary_typed_from_the_cache_converts_and_reports_as_the_first():
    # the second `v * i` (and the second translation) takes its types from the checker's
    # per-process table: the operand is still converted, the bad operands still reported
    for _ in range(2):
        checked, f = _function("float3 g(float3 v, int i) { float3 a = v * i; return v * i; }")
        for product in (f.body.stmts[0].decl.declarators[0].init, f.body.stmts[1].value):
            assert isinstance(product.right, ast.Convert) and product.right.kind == "splat"
            assert str(checked.model.type_of(product)) == "float3"
        source = "int g(float a, float b) { return (a & b) + (a & b); }"
        assert _errors(source) == ["operator '&' needs integer operands, not 'float' and "
                                   "'float'"] * 2
        truncating = check("float2 g(float3 v, float2 w) { return (v + w) + (v + w); }")
        assert [d.message for d in truncating.diagnostics] == [
            "implicit truncation of vector type from 'float3' to 'float2'"] * 2


def test_a_conversion_found_in_the_cache_converts_and_reports_as_the_first():
    # the conversion of a pair of numeric types is kept per process: every later use (a
    # second site, a second check) still gets its Convert node, its warning or its error;
    # an equal type built apart (not the shared instance) converts to nothing, as before
    for _ in range(2):
        checked, f = _function("void g(float4 v, float3x3 m) { float3 a = v; float3 b = v;"
                               " float c = (float1)v.x; float4 d = 2; }")
        inits = [s.decl.declarators[0].init for s in f.body.stmts]
        assert [c.kind if isinstance(c, ast.Convert) else None for c in inits] == [
            "truncate", "truncate", "convert", "splat"]
        assert [d.message for d in checked.diagnostics] == [
            "implicit truncation of vector type from 'float4' to 'float3'"] * 2
        assert _errors("float4 g(float3x3 m) { float4 a = m; return m; }") == [
            "cannot convert from 'float3x3' to 'float4'"] * 2
    assert T.VectorType(T.FLOAT, 3) is not T.vector_type(T.FLOAT, 3)
    value = ast.Identifier("v")
    converted = _Checker(None).coerce(value, T.VectorType(T.FLOAT, 3), T.vector_type(T.FLOAT, 3),
                                      value)
    assert converted is value


def test_numeric_types_are_one_instance_per_shape_and_still_compare_by_value():
    assert T.numeric_type_by_name("float3") is T.vector_type(T.FLOAT, 3) is \
        T.with_scalar(T.vector_type(T.INT, 3), T.FLOAT)
    assert T.make_shape(T.HALF, (2, 2)) is T.numeric_type_by_name("half2x2")
    assert T.scalar_type("dword") is not T.UINT  # a name, not a spelling, is the key
    assert T.vector_type(T.FLOAT, 9) == T.VectorType(T.FLOAT, 9)  # not kept, equal all the same
    assert T.VectorType(T.FLOAT, 3) == T.vector_type(T.FLOAT, 3)


def test_scopes_put_back_what_an_inner_declaration_hid():
    checked, f = _function("float a; int g() { int a = 1; { float a = 2; { bool a = true; } }"
                           " a = 3; return a; }")
    target = f.body.stmts[2].expr.target
    assert str(checked.model.type_of(target)) == "int"
    assert checked.model.symbols[id(target)].kind == "local"
    assert _errors("void g(float x) { float x = 1; }") == ["redefinition of 'x'"]
    assert _errors("void g() { float t = 1; } static float u = t;") == [
        "use of undeclared identifier 't'"]
    assert _errors("float g() { for (int i = 0; i < 2; i++) { float k = i; } return k; }") == [
        "use of undeclared identifier 'k'"]


def test_a_member_function_sees_fields_and_globals_but_no_enclosing_function_locals():
    assert _errors("static float k = 2; struct S { float r; float m(float r) { return r * k; } };"
                   " float g() { S s; s.r = 1; return s.m(3); }") == []
    assert _errors("float g() { float hidden = 1; struct L { float m() { return hidden; } };"
                   " L l; return l.m(); }") == ["use of undeclared identifier 'hidden'"]
    # an enclosing local named like a global: the method sees the global (an int: `k % 2`
    # would be an error on the float local), and the function's locals are gone after it
    assert _errors("static int k = 3; float g() { float k = 1; { struct L { int m() {"
                   " return k % 2; } }; L l; k = l.m(); } return k; }"
                   " int h() { return k % 2; }") == []
    assert _errors("float g() { float local = 1; return local; } float h() { return local; }"
                   ) == ["use of undeclared identifier 'local'"]


def test_arguments_are_converted_only_where_their_type_differs():
    checked, f = _function("float h(float3 a, float b, out float c) { c = b; return a.x; }"
                           " float g(float3 v, int i, float x) { float o;"
                           " return h(v, i, o) + h(v, x, o) + lerp(v, v, i).x + pow(x, v.x); }")
    calls = [n for n in ast.walk(f.body) if isinstance(n, ast.Call)]
    kinds = [[a.kind if isinstance(a, ast.Convert) else None for a in c.args] for c in calls]
    assert kinds == [[None, "convert", None], [None, None, None], [None, None, "splat"],
                     [None, None]]
    assert _errors("void h(out float c) { c = 1; } void g() { h(2); }") == [
        "cannot assign to a literal"]


def test_equal_types_hash_alike_and_key_the_same_cache_entries():
    pairs = [(T.VectorType(T.ScalarType("float"), 3), T.vector_type(T.FLOAT, 3)),
             (T.MatrixType(T.ScalarType("half"), 2, 4), T.matrix_type(T.HALF, 2, 4)),
             (T.ScalarType("uint"), T.UINT)]
    for built, kept in pairs:
        assert built == kept and built is not kept and hash(built) == hash(kept)
        assert {kept: 1}[built] == 1
    assert T.vector_type(T.FLOAT, 3) != T.vector_type(T.INT, 3)
    assert T.ArrayType(pairs[0][0], 2) == T.ArrayType(pairs[0][1], 2)
    assert hash(T.ArrayType(pairs[0][0], 2)) == hash(T.ArrayType(pairs[0][1], 2))
