"""Inputs mutation fuzzing of corpus shaders found translated to GLSL that glslang
rejects (an internal error): writes to what cannot be written, repeated qualifiers,
array sizes that are not constants."""

from __future__ import annotations

from translate_checks import refusal, translated

from shadergen.build.translate import translate


def test_writing_the_result_of_an_expression_is_an_error(tmp_path) -> None:
    for expression in ("++!x", "--(x + y)", "(x ? y : z)++", "++(float)x"):
        line, said = refusal(tmp_path, "float4 main(float4 p : POSITION) : SV_Position\n"
                                       "{\n    float x = p.x, y = p.y, z = p.z;\n"
                                       f"    {expression};\n    return p * x;\n}}\n", "vs")
        assert (line, said) == (4, "cannot assign to the result of an expression"), expression


def test_writing_a_read_only_resource_is_an_error(tmp_path) -> None:
    for declaration, write, kind in [
            ("Texture2D<float4> t : register(t0);", "t[id.xy] = 1;", "Texture2D"),
            ("StructuredBuffer<uint> t : register(t0);", "InterlockedAdd(t[0], 1);",
             "StructuredBuffer"),
            ("Buffer<float> t : register(t0);", "t[id.x] += 2;", "Buffer")]:
        line, said = refusal(tmp_path, f"{declaration}\n[numthreads(1, 1, 1)]\n"
                                       "void main(uint3 id : SV_DispatchThreadID)\n"
                                       f"{{\n    {write}\n}}\n")
        assert line == 5
        assert said.endswith(f"'t' is a read-only {kind}"), said


def test_writes_to_rw_resources_stay_allowed(tmp_path) -> None:
    source = ("struct S { uint a; float b; };\nRWStructuredBuffer<S> s : register(u0);\n"
              "RWTexture2D<float4> t : register(u1);\nRWBuffer<uint> b : register(u2);\n"
              "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
              "{\n    s[id.x].b = 1; InterlockedAdd(s[0].a, 1u); t[id.xy].x = 2;"
              " b[id.x] += 3;\n}\n")
    assert translated(tmp_path, source, "cs").text


def test_repeated_and_split_qualifiers(tmp_path) -> None:
    path = tmp_path / "vs.hlsl"
    path.write_text("static const const float k = 2;\n"
                    "void f(in out float x, const const float y, out in float z)"
                    " { x += y; z = 1; }\n"
                    "float4 main(float4 p : POSITION) : SV_Position\n"
                    "{ const const float a = p.x; float b = a, c; f(b, p.y, c);"
                    " return p * b * c * k; }\n")
    glsl = translate(path, "vs", "main").text  # glslang compiles it
    assert "void f(inout float x, const float y, inout float z)" in glsl
    assert "const const" not in glsl


def test_an_array_size_that_is_not_a_constant(tmp_path) -> None:
    line, said = refusal(tmp_path, "cbuffer C : register(b0) { int count; };\n"
                                   "float4 main(float4 p : COLOR0) : SV_Target\n"
                                   "{\n    float w[count];\n    w[0] = p.x;\n"
                                   "    return p * w[0];\n}\n", "ps")
    assert (line, said) == (4, "array size must be a constant integer expression")


def test_an_array_without_a_size(tmp_path) -> None:
    source = ("RWStructuredBuffer<float> o : register(u0);\ngroupshared float2 d[];\n"
              "static const float k[] = { 1, 2 };\n[numthreads(4, 1, 1)]\n"
              "void main(uint i : SV_GroupIndex)\n{\n    d[i] = k[i % 2];\n    o[i] = d[i].x;\n}\n")
    assert refusal(tmp_path, source) == (2, "the array 'd' has no size")


def test_an_array_size_that_is_not_positive(tmp_path) -> None:
    for size in ("0", "-2", "1 - 1"):
        line, said = refusal(tmp_path, "float4 main(float4 p : COLOR0) : SV_Target\n"
                                       f"{{\n    float w[{size}];\n    return p;\n}}\n", "ps")
        assert line == 3 and said.startswith("array size must be a positive integer"), said


def test_a_cast_that_adds_components_is_an_error(tmp_path) -> None:
    for cast, source in [("(float4)q", "float3"), ("(min16float4)q", "float3"),
                         ("(float3x3)m", "float2x2"), ("(float2x2)q", "float3")]:
        line, said = refusal(tmp_path, "float4 main(float3 p : POSITION) : SV_Position\n"
                                       "{\n    float3 q = p; float2x2 m = p.x;\n"
                                       f"    return length(({cast})[0]).xxxx;\n}}\n", "vs")
        assert line == 4, cast
        assert said.startswith(f"cannot cast from '{source}' to "), said


def test_casts_that_splat_truncate_or_reshape_stay_allowed(tmp_path) -> None:
    source = ("float4 main(float3 p : POSITION) : SV_Position\n{\n"
              "    float1 one = p.x; float2x2 m = (float2x2)p.xyzz;\n"
              "    return (float4)one + (float4)m + (float4)p.x + float4((float2)p, 0, 1)"
              " + ((float1x4)p.xyzx)._m00_m01_m02_m03;\n}\n")
    assert translated(tmp_path, source, "vs").text


def test_a_constant_index_out_of_bounds_is_an_error(tmp_path) -> None:
    for index, what in [("a[~0]", "index -1 is out of bounds for 'float[3]'"),
                        ("a[N]", "index 3 is out of bounds for 'float[3]'"),
                        ("p[4]", "index 4 is out of bounds for 'float4'"),
                        ("m[1 + 1].x", "index 2 is out of bounds for 'float2x2'")]:
        line, said = refusal(tmp_path, "static const int N = 3;\n"
                                       "float4 main(float4 p : POSITION) : SV_Position\n"
                                       "{\n    float a[3] = { 1, 2, 3 }; float2x2 m = p.x;\n"
                                       f"    return p * {index};\n}}\n", "vs")
        assert (line, said) == (5, what), index


def test_indices_in_bounds_or_not_constant_stay_allowed(tmp_path) -> None:
    source = ("static const int N = 2;\nfloat4 main(float4 p : POSITION, uint i : INDEX)"
              " : SV_Position\n{\n    float a[3] = { 1, 2, 3 }; float2x2 m = p.x;\n"
              "    return p * a[N] * a[i] * p[3] * m[1].y * m[i % 2].x;\n}\n")
    assert translated(tmp_path, source, "vs").text


def test_an_integer_literal_beyond_32_bits_is_an_error(tmp_path) -> None:
    for literal in ("99999999999", "4294967296", "0x100000000"):
        line, said = refusal(tmp_path, "float4 main(float4 p : POSITION) : SV_Position\n"
                                       f"{{\n    uint k = {literal};\n    return p * k;\n}}\n",
                             "vs")
        assert (line, said) == (3, f"the integer literal '{literal}' does not fit in 32 bits")
    source = ("float4 main(float4 p : POSITION) : SV_Position\n"
              "{\n    uint k = 4294967295u ^ 0xFFFFFFFF ^ 037777777777;\n"
              "    return p * k;\n}\n")
    assert translated(tmp_path, source, "vs").text


def test_a_repeated_case_value_or_default_is_an_error(tmp_path) -> None:
    body = ("float4 main(float4 p : POSITION, int i : INDEX) : SV_Position\n{\n    float g = 1;\n"
            "    switch (i)\n    {\n    case 1: g = 2; break;\n    LABELS g = 3; break;\n"
            "    default: g = 4; break;\n    }\n    return p * g;\n}\n")
    for labels, said in [("case 2: case 0x1:", "duplicate case value 1"),
                         ("case N + 1:", "duplicate case value 1"),
                         ("default:", "'default' is already a label of this switch")]:
        source = "static const int N = 0;\n" + body.replace("LABELS", labels)
        line, message = refusal(tmp_path, source, "vs")
        assert (line, message) == (8 if labels != "default:" else 9, said), labels


def test_a_variable_or_member_of_type_void_is_an_error(tmp_path) -> None:
    for declaration, use, name in [("cbuffer C : register(b0) { void v; float4 a; };", "a",
                                    "v"),
                                   ("struct S { float b; void q[2]; };", "(S)0", "q"),
                                   ("static void w;", "w", "w")]:
        line, said = refusal(tmp_path, f"{declaration}\n"
                                       "float4 main(float4 p : POSITION) : SV_Position\n"
                                       f"{{\n    {use};\n    return p;\n}}\n", "vs")
        assert (line, said) == (1, f"'{name}' cannot be of type 'void' (only a function "
                                   "returns void)"), declaration


def test_a_constant_texel_offset_outside_the_immediate_range_is_an_error(tmp_path) -> None:
    head = ("Texture2D<float4> t : register(t0);\nTexture2DMS<float4> m : register(t1);\n"
            "SamplerState s : register(s0);\n"
            "float4 main(float4 p : TEXCOORD0) : SV_Target\n{\n")
    for call, said in [("t.Sample(s, p.xy, int2(100, 0))", "100 of 'Sample'"),
                       ("t.SampleLevel(s, p.xy, 0, int2(-9, 7))", "-9 of 'SampleLevel'"),
                       ("t.Load(int3(0, 0, 0), int2(8, 1))", "8 of 'Load'"),
                       ("m.Load(int2(0, 0), 3, int2(1, -12))", "-12 of 'Load'")]:
        line, message = refusal(tmp_path, f"{head}    return {call};\n}}\n", "ps")
        assert (line, message) == (6, f"the texel offset {said} is outside [-8, 7]"), call
    # the edges, a gather's wider range, a sample index
    source = (f"{head}    return t.Sample(s, p.xy, int2(-8, 7)) + m.Load(int2(0, 0), 3)"
              " + t.Gather(s, p.xy, int2(20, -32));\n}\n")
    assert translated(tmp_path, source, "ps").text


def test_an_initializer_list_with_too_many_components_is_an_error(tmp_path) -> None:
    for init, said in [("float2 v[2] = { p, p };", "8 components for a 'float2[2]' of 4"),
                       ("float2 v[2] = { p.xy, p.zw, p.x };",
                        "5 components for a 'float2[2]' of 4"),
                       ("float2x2 v[1] = { p, 1 };", "5 components for a 'float2x2[1]' of 4")]:
        line, message = refusal(tmp_path, "float4 main(float4 p : POSITION) : SV_Position\n"
                                          f"{{\n    {init}\n    return p;\n}}\n", "vs")
        assert (line, message) == (3, f"too many values in the initializer list: {said}"), init
    # as many as the target holds, with or without inner braces
    source = ("float4 main(float4 p : POSITION) : SV_Position\n{\n"
              "    float2 v[2] = { p.xy, p.zw }; float4 q = { p.x, p.yz, 1 };\n"
              "    float2 w[2] = { { 1, 2 }, { p.x, 3 } };\n"
              "    return q + float4(v[1], w[1]);\n}\n")
    assert translated(tmp_path, source, "vs").text


def test_a_compound_bitwise_or_shift_of_a_float_is_an_error(tmp_path) -> None:
    for write, said in [("n >>= p.xyz;", "'>>=' needs integer operands, not 'float3' and "
                                          "'float3'"),
                        ("k &= 3.5;", "'&=' needs integer operands, not 'int' and 'float'")]:
        line, message = refusal(tmp_path, "float4 main(float4 p : POSITION) : SV_Position\n"
                                          "{\n    float3 n = p.xyz; int k = 1;\n"
                                          f"    {write}\n    return p * n.x * k;\n}}\n", "vs")
        assert (line, message) == (4, f"operator {said}"), write
    source = ("float4 main(float4 p : POSITION) : SV_Position\n{\n    uint u = 3; u <<= 2;"
              " bool b = true; b |= p.x > 0; int k = 6; k ^= 3;\n"
              "    return p * u * b * k;\n}\n")
    assert translated(tmp_path, source, "vs").text


def test_a_double_pixel_shader_output_is_refused_by_name(tmp_path) -> None:
    line, message = refusal(tmp_path, "struct O { float4 a : SV_Target0; double2 c : SV_Target1; };"
                                      "\nO main(float4 p : TEXCOORD0)\n"
                                      "{\n    O o; o.a = p; o.c = p.xy;\n    return o;\n}\n", "ps")
    assert (line, message) == (1, "cannot translate to GLSL: the double output 'SV_Target1' of "
                                  "a pixel shader (a render target holds float, int or uint "
                                  "values)")


def test_a_statement_attributes_argument_is_checked_in_its_scope(tmp_path) -> None:
    """glslang reads `[unroll(steps)]` as an expression: with no `steps` the pruned HLSL
    failed in glslang (exit 3), though the GLSL, which drops the attribute, compiled."""
    body = ("RWStructuredBuffer<float> B : register(u0);\nstatic const int N = 2;\n"
            "[numthreads(8, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
            "    float s = 0;\n    ATTRIBUTE for (int i = 0; i < 4; ++i) s += i;\n"
            "    B[id.x] = s;\n}\n")
    for attribute in ("[unroll(steps)]", "[loop] [unroll(N + steps)]"):
        line, message = refusal(tmp_path, body.replace("ATTRIBUTE", attribute))
        assert (line, message) == (7, "use of undeclared identifier 'steps'"), attribute
    for attribute in ("[unroll(N * 2)]", "[unroll]", "[fastopt] [loop]"):
        path = tmp_path / "attribute.hlsl"
        path.write_text(body.replace("ATTRIBUTE", attribute))
        assert translate(path, "cs", "main", target="spirv").spirv, attribute
