"""`shadergen translate` coverage of constructs public shaders use: each a small program
of our own whose GLSL glslang compiles and, where it runs, runs like glslang →
SPIRV-Cross's translation of the same HLSL (floats within 1e-5, integers exactly)."""

from __future__ import annotations

import pytest
from translate_checks import TOLERANCE, assert_equal, refusal, run_compute

from shadergen.build.translate import translate

ARRAY_TYPEDEFS = """
struct P { float4 pos : SV_Position; float2 uv : TEXCOORD0; };
typedef P grid_t[2][3];
typedef float row_t[4];
typedef row_t rows_t[2];
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
float sum(row_t r) { return r[0] + r[1] + r[2] + r[3]; }
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    grid_t g;
    rows_t rs = { { 1, 2, 3, 4 }, { 5, 6, 7, 8 } };
    for (int x = 0; x < 2; ++x)
        for (int y = 0; y < 3; ++y)
        {
            g[x][y].pos = In[id.x] * (x + y);
            g[x][y].uv = float2(x, y);
        }
    row_t r = rs[id.x % 2];
    Out[id.x] = g[1][2].pos + g[0][1].uv.xyxy + sum(r) + rs[1][id.x % 4];
}
"""


def test_array_typedefs_spell_their_dimensions_after_the_name(tmp_path):
    text = run_compute(tmp_path, ARRAY_TYPEDEFS).text
    assert "P g[2][3];" in text and "float sum(float r[4])" in text
    assert "float rs[2][4] = float[2][4](float[4](1, 2, 3, 4)" in text


def test_array_typedef_outside_a_declaration_is_a_located_error(tmp_path):
    line, message = refusal(
        tmp_path, "typedef float row_t[2];\nRWStructuredBuffer<float> O : register(u0);\n"
        "row_t make() { row_t r = { 1, 2 }; return r; }\n"
        "[numthreads(1, 1, 1)]\nvoid main() { O[0] = make()[1]; }\n")
    assert line == 3 and "the array typedef 'row_t' outside a declaration" in message


DEFAULTS = """
StructuredBuffer<int4> In : register(t0);
RWStructuredBuffer<int4> Out : register(u0);
static const int bias = -4;
int4 pick(int4 p0, int4 p1 = int4(-1, -2, -3, bias), int p2[2] = { 1, 2 }, int p3 = abs(bias))
{
    return p0 + p1 * p2[1] + p2[0] + p3;
}
int4 pick(int4 p0, bool flip, bool twice = false) { return flip ? -p0 : (twice ? 2 * p0 : p0); }
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    int both[2] = { 3, (int)id.x };
    Out[id.x] = pick(In[id.x]) + pick(In[id.x], In[id.x + 8]) + pick(In[id.x], 1, both)
              + pick(In[id.x], true) + pick(In[id.x], false, true);
}
"""


def test_default_arguments_are_checked_where_declared_and_spelled_out(tmp_path):
    """A default may be an initializer list and name globals the body does not use."""
    text = run_compute(tmp_path, DEFAULTS).text
    assert "const int bias = -4;" in text
    assert "pick(In[id.x], ivec4(-1, -2, -3, bias), int[2](1, 2), abs(bias))" in text


DEGENERATE = """
cbuffer Transforms : register(b0)
{
    float2x1 toX;
    float2x1 toY;
    float1x3 row;
    row_major float3x1 column;
    float4 k;
};
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float4 v = In[id.x];
    float1x3 r = row * v.x + 1;
    float3x1 c = column - (float3x1)2;
    float2x1 m = { v.y, v.z };
    half1x1 one = (half1x1)v.w;
    bool2x1 big = m > toX;
    float x = v.x * toX[0] + toX[1] + r._m02 + r._13 + c._21 + c[2] + toY._m10 + one._11;
    float3 whole = r[0] + c._m00_m10_m20;
    Out[id.x] = float4(x, big[1] ? m._21 : -1, c._m00, one) + whole.xyzx + k;
}
"""


def test_one_row_and_one_column_matrices_are_vectors(tmp_path):
    """`float2x1`, `float1x3`, `half1x1` are the vector (or scalar) of their elements:
    `m[r]` of a one-column matrix is component r, `m[0]` of a one-row matrix the whole
    vector, `_mRC` component r + c; cbuffer members are read from fxc's registers.
    glslang 13.1 makes invalid SPIR-V of these (`OpTypeMatrix %v3float 1`) and cannot
    construct or cast to them, so the reference is numpy."""
    import numpy as np

    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(DEGENERATE)
    translation = translate(path, "cs", "main")
    assert "vec3 r = " in translation.text and "float one = " in translation.text
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    got = written["Out"].view(np.float32)[:32].reshape(8, 4)
    v = resources.buffers["In"].view(np.float32)[:32].reshape(8, 4)
    constants = resources.constants
    to_x, to_y = constants["toX"].ravel(), constants["toY"].ravel()
    r = constants["row"].reshape(1, 3) * v[:, :1] + 1
    c = constants["column"].ravel() - 2
    m = v[:, 1:3]
    x = v[:, 0] * to_x[0] + to_x[1] + 2 * r[:, 2] + c[1] + c[2] + to_y[1] + v[:, 3]
    expected = np.column_stack([x, np.where(m[:, 1] > to_x[1], m[:, 1], -1),
                                np.full(8, c[0]), v[:, 3]]) + (r + c)[:, [0, 1, 2, 0]] \
        + constants["k"]
    np.testing.assert_allclose(got, expected, rtol=1e-6, atol=TOLERANCE)


@pytest.mark.parametrize("body, message", [
    ("float2x1 m = In[0].xy; float1 d = mul(In[0].xy, m); Out[0] = d;",
     "'mul' of a one-row or one-column matrix"),
    ("float1x3 r = In[0].xyz; Out[0] = r[id.x].xxxx;",
     "an index other than a literal 0 into a 'float1x3'"),
])
def test_what_one_row_matrices_cannot_do_is_a_located_error(tmp_path, body, message):
    line, text = refusal(tmp_path, "StructuredBuffer<float4> In : register(t0);\n"
                          "RWStructuredBuffer<float4> Out : register(u0);\n"
                          "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
                          "{\n    " + body + "\n}\n")
    assert line == 6 and message in text


@pytest.mark.parametrize("source, stage, line, message", [
    ("struct T { float f : F; float4 n : N; };\nT main(T t : myInput) : SV_Target0\n"
     "{ return t; }\n", "ps", 2, "the semantic 'myInput' on a whole struct ('T')"),
])
def test_struct_semantics_are_located_errors(tmp_path, source, stage, line, message):
    """glslang places a struct with a semantic at one location (its fields' semantics
    ignored); GLSL has no struct inputs of a vertex shader nor outputs of a pixel shader.
    (Structs with resource members: test_translate_resource_members.py.)"""
    found, text = refusal(tmp_path, source, stage)
    assert found == line and message in text


MEMBER_FUNCTIONS = """
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
float twice(float a) { return 2 * a; }
struct Accumulator
{
    float4 sum;
    float weight;
    void add(float4 v, float w) { sum += v * w; this.weight += w; }
    float4 mean() { return weight > 0 ? sum / weight : later(); }
    float4 later() { return (float4)twice(weight) - 1; }
    static float scale(float x) { return 3 * x; }
};
Accumulator make(float w) { Accumulator a; a.sum = 0; a.weight = w; return a; }
struct Pair { Accumulator a[2]; };
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    Accumulator acc = make(0);
    Pair p;
    p.a[1] = make(0.5f);
    for (uint i = 0; i < 4; ++i)
    {
        acc.add(In[id.x * 4 + i], Accumulator::scale(i));
        p.a[1].add(In[id.x + i], 1);
    }
    Accumulator none = make(0);
    Out[id.x] = acc.mean() + p.a[1].mean() + none.mean();
}
"""


def test_member_functions_are_functions_of_the_object(tmp_path):
    """Fields and `this` inside a member function, sibling calls (declared after the
    caller), static member functions (`S::f`), calls on array elements.  (glslang 13.1
    cannot link a member function calling an overload of itself, nor a static one
    returning its own struct.)"""
    text = run_compute(tmp_path, MEMBER_FUNCTIONS).text
    assert "void Accumulator_add(inout Accumulator this_, vec4 v, float w)" in text
    assert "this_.sum += v * vec4(w);" in text or "this_.sum +=" in text
    assert "Accumulator_add(p.a[1], In[id.x + i], " in text
    assert "Accumulator_add(acc, In[id.x * uint(4) + i], Accumulator_scale(float(i)))" in text


def test_member_function_of_a_value_is_a_located_error(tmp_path):
    source = MEMBER_FUNCTIONS.replace("none.mean()", "make(0).mean()")
    line, message = refusal(tmp_path, source)
    assert line == source.splitlines().index(
        "    Out[id.x] = acc.mean() + p.a[1].mean() + make(0).mean();") + 1
    assert "a member function called on something that is not a variable" in message


BUFFER_PARAMETERS = """
ByteAddressBuffer Positions : register(t0);
StructuredBuffer<float4> Weights : register(t1);
StructuredBuffer<float4> Biases : register(t2);
RWByteAddressBuffer Bytes : register(u0);
RWStructuredBuffer<float4> Out : register(u2);
float3 position(ByteAddressBuffer b, uint i) { return asfloat(b.Load3(i * 12)); }
float4 weigh(StructuredBuffer<float4> w, ByteAddressBuffer b, uint i)
{
    return w[i] * position(b, i).xyzx;
}
[numthreads(1, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    for (uint i = 0; i < 16; ++i)
    {
        float4 v = weigh(Weights, Positions, i) + weigh(Biases, Positions, i + 1);
        float3 p = position(Positions, i) * 2;
        Bytes.Store3(i * 12, asuint(p));
        Out[i] = v;
    }
}
"""


def test_buffers_passed_to_functions_are_copies_per_buffer(tmp_path):
    """GLSL passes no buffers: a function with buffer parameters is printed once per set
    of buffers its calls pass (through callers), its body naming them."""
    text = run_compute(tmp_path, BUFFER_PARAMETERS).text
    assert "vec3 position(uint i)" in text
    assert "vec4 weigh_Weights_Positions(uint i)" in text
    assert "vec4 weigh_Biases_Positions(uint i)" in text


def test_append_buffer_parameters_keep_their_counter(tmp_path):
    """An Append buffer passed to a function appends through the global's counter.
    (glslang 13.1 makes SPIR-V spirv-val rejects of this, so it is checked by running
    against numpy: one thread appends the positive values in order.)"""
    import numpy as np

    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "append.hlsl"
    path.write_text("StructuredBuffer<float4> In : register(t0);\n"
                    "AppendStructuredBuffer<float4> Found : register(u0);\n"
                    "void keep(AppendStructuredBuffer<float4> list, float4 v)\n"
                    "{ if (v.x > 0) list.Append(v); }\n[numthreads(1, 1, 1)]\n"
                    "void main() { for (uint i = 0; i < 32; ++i) keep(Found, In[i]); }\n")
    translation = translate(path, "cs", "main")
    assert "void keep(vec4 v)" in translation.text
    resources = seeded_resources(translation.bindings)
    resources.buffers["Found_count"][:] = 0
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    values = resources.buffers["In"].view(np.float32)[:128].reshape(32, 4)
    kept = values[values[:, 0] > 0]
    assert written["Found_count"][0] == len(kept)
    np.testing.assert_array_equal(written["Found"].view(np.float32)[:4 * len(kept)],
                                  kept.ravel())


def test_a_buffer_argument_that_is_not_a_named_buffer_is_a_located_error(tmp_path):
    source = BUFFER_PARAMETERS.replace("weigh(Biases, Positions, i + 1)",
                                       "weigh(i > 2 ? Biases : Weights, Positions, i + 1)")
    line, message = refusal(tmp_path, source)
    assert "a buffer argument that is not a named buffer" in message
    assert line == source.splitlines().index(
        "        float4 v = weigh(Weights, Positions, i) + weigh(i > 2 ? Biases : Weights, "
        "Positions, i + 1);") + 1


COMMENTED = """// A blur: the weights and the image.
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);

/* How much each neighbour counts,
   nearest first. */
static const float weights[3] = { 0.5f, 0.3f, 0.2f };

struct Tap
{
    float w;     // weight
    int offset;  // in elements
    // one tap's share
    float4 total() { return w * In[offset]; }
};

// Runs once per element (caf\u00e9).
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    // accumulate the taps
    float4 sum = 0;
    for (int i = 0; i < 3; ++i)  // three taps
    {
        Tap t; t.w = weights[i]; t.offset = id.x + i;
        sum += t.total(); /* one tap */
    }
    for (int j = 0; j < 2; ++j) sum *= 0.5f;  // halved twice
    Out[id.x] = sum;
}
"""


def test_comments_before_and_after_declarations_and_statements_are_kept(tmp_path):
    """Comments on lines of their own directly above a declaration, field or statement
    print above it; one after the code of a one-line node prints after it (of a longer
    node, above it); non-ASCII becomes `?`."""
    path = tmp_path / "commented.hlsl"
    path.write_text(COMMENTED)
    text = translate(path, "cs", "main").text  # compiled by glslang before it returns
    lines = [line.strip() for line in text.splitlines()]
    expect = [
        ("/* How much each neighbour counts,", "nearest first. */",
         "const float weights[3] = float[3](0.5f, 0.3f, 0.2f);"),
        ("float w;  // weight",), ("int offset;  // in elements",),
        ("// one tap's share", "vec4 Tap_total(inout Tap this_)"),
        ("// Runs once per element (caf?).", "void main_hlsl(uvec3 id)"),
        ("// accumulate the taps", "vec4 sum = vec4(0);"),
        ("// three taps", "for (int i = 0; i < 3; ++i)"),
        ("sum += Tap_total(t);  /* one tap */",),
    ]
    for run in expect:
        start = lines.index(run[0])
        assert tuple(lines[start:start + len(run)]) == run, (run, lines[start:start + 4])
    assert "halved twice" in text and text.count("halved twice") == 1


UNROLLED = """
Texture2D<float4> Tex : register(t0);
SamplerState pointClamp : register(s0);
RWStructuredBuffer<float4> Out : register(u0);
[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float2 uv = (id.xy + 0.5f) / 8.0f;
    float4 sum = 0;
LOOPS
    Out[id.x + id.y * 16] = sum;
}
"""
LOOPS = """    for (int y = -1; y <= 1; y++)
        for (int x = -1; x <= 1; x++)
            sum += Tex.SampleLevel(pointClamp, uv, 0, int2(x, y)) * (x + 2);
    for (uint i = 0; i < 4; i += 2)
    {
        float4 t = Tex.Load(int3(id.xy, 0), int2(i, 1));
        sum += t;
    }"""
BY_HAND = "\n".join(
    [f"    sum += Tex.SampleLevel(pointClamp, uv, 0, int2({x}, {y})) * ({x} + 2);"
     for y in (-1, 0, 1) for x in (-1, 0, 1)] +
    [f"    sum += Tex.Load(int3(id.xy, 0), int2({i}, 1));" for i in (0, 2)])


def test_loops_over_texel_offsets_are_unrolled(tmp_path):
    """fxc unrolls a counted loop whose texel offsets follow the counter; GLSL needs the
    offset constant, so each copy of the body has the counter as a `const`.  SPIRV-Cross
    keeps glslang's variable offset (Mesa refuses it), so the reference is SPIRV-Cross's
    GLSL of the same loops unrolled by hand."""
    from shadergen.build.translate import compile_pruned
    from shadergen.render.core.compute import dispatch, seeded_resources
    from shadergen.render.crosscheck import compare_written, oracle_glsl_from_spirv

    looped, by_hand = tmp_path / "looped.hlsl", tmp_path / "by_hand.hlsl"
    looped.write_text(UNROLLED.replace("LOOPS", LOOPS))
    by_hand.write_text(UNROLLED.replace("LOOPS", BY_HAND))
    ours = translate(looped, "cs", "main")
    assert ours.text.count("const int x = ") == 9 and "const uint i = 2u;" in ours.text
    reference = translate(by_hand, "cs", "main")
    oracle = oracle_glsl_from_spirv(compile_pruned(reference.hlsl, "comp", "main"))
    resources = seeded_resources(ours.bindings)
    rows = compare_written(dispatch(ours.text, ours.bindings, resources, (2, 2, 1)),
                           dispatch(oracle, reference.bindings, resources, (2, 2, 1),
                                    oracle=True), {"Out"})
    assert_equal(rows)


def test_a_loop_over_offsets_that_cannot_be_unrolled_is_a_located_error(tmp_path):
    source = UNROLLED.replace("LOOPS", "    for (int x = 0; x < (int)id.x; x++)\n"
                              "        sum += Tex.SampleLevel(pointClamp, uv, 0, int2(x, 0));")
    line, message = refusal(tmp_path, source)
    assert line == 11 and "a 'SampleLevel' offset that is not a constant expression" in message


def test_get_sample_position_reads_the_standard_patterns(tmp_path):
    """`Texture2DMS.GetSamplePosition(i)` is D3D's standard pattern for the texture's
    sample count (glslang's table).  The compute harness binds no multisample textures, so
    this checks the translation compiles and calls the pattern with the count and index."""
    path = tmp_path / "positions.hlsl"
    path.write_text("Texture2DMS<float4> Ms : register(t0);\n"
                    "Texture2DMSArray<float4> Layers : register(t1);\n"
                    "RWStructuredBuffer<float2> Out : register(u0);\n"
                    "[numthreads(16, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Ms.GetSamplePosition(id.x) + Layers.GetSamplePosition(1); }\n")
    text = translate(path, "cs", "main").text
    assert "shadergen_sample_position(textureSamples(Ms_texel), int(id.x))" in text
    assert "shadergen_sample_position(textureSamples(Layers_texel), 1)" in text
    assert "ivec2(4, 4), ivec2(-4, -4)," in text  # the 2-sample pattern starts the table


def test_vector_condition_with_scalar_branches_selects_per_component(tmp_path):
    """`bool4 ? float : float` is a float4 (each branch splatted, one pick per component)."""
    text = run_compute(tmp_path, "StructuredBuffer<float4> In : register(t0);\n"
                "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(8, 1, 1)]\n"
                "void main(uint3 id : SV_DispatchThreadID)\n{\n    float4 v = In[id.x];\n"
                "    Out[id.x] = (v > 0.25f ? v.y : v.x) + (v < 0 ? 1 : -2);\n}\n").text
    assert "mix(vec4(v.x), vec4(v.y), greaterThan(v, vec4(0.25f)))" in text


CBUFFER_ELEMENTS = """
cbuffer Constants : register(b0)
{
    int4 rect;
    int2 offset;
    float2 scaleX;
    float2 scaleY;
    uint3 counts;
};
RWStructuredBuffer<float4> Out : register(u0);
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint i = id.x % 2;
    float x = scaleX[0] * id.x + scaleX[1];
    float y = scaleY[1] - scaleY[i] + rect[2] - rect[i];
    Out[id.x] = float4(x, y, scaleX[i] + offset[1 - i], counts[2] + counts[i]);
}
"""


def test_elements_of_vector_cbuffer_members_read_their_own_components(tmp_path):
    """`scaleX[0]` of a float2 at .zw: printed as `.zw[0]`, Mesa read the register's `.x`
    (a miscompile found by a public DFT shader), so an element reads its component."""
    text = run_compute(tmp_path, CBUFFER_ELEMENTS).text
    assert "cb_Constants[1].z * " in text and ".zw[" not in text


@pytest.mark.parametrize("body, line, message", [
    ("int2x2 m = int2x2(1, 3, 5, 7);\n    Out[0] = m[0].x;", 6, "the matrix type 'int2x2'"),
    ("float2x2 k = In[0].xyzw;\n    bool2x2 b = k > 0;\n    Out[0] = b[0].x;", 7,
     "the matrix type 'bool2x2'"),
    ("float2x2 k = In[0].xyzw;\n    if (k < 2.0) Out[0] = 1;", 7, "comparing matrices with '<'"),
])
def test_integer_and_bool_matrices_are_located_errors(tmp_path, body, line, message):
    found, text = refusal(tmp_path, "StructuredBuffer<float4> In : register(t0);\n"
                                    "RWStructuredBuffer<int> Out : register(u0);\n"
                                    "[numthreads(1, 1, 1)]\nvoid main()\n{\n"
                                    f"    {body}\n}}\n")
    assert message in text
    assert found == line


@pytest.mark.parametrize("newline", ["\r", "\r\n", "\n"])
def test_comments_of_cr_and_crlf_files_end_at_their_line(tmp_path, newline):
    path = tmp_path / "lines.hlsl"
    path.write_bytes(newline.join([
        "float f(float x) { return x; } // after f", "// before g", "float g(float x)",
        "{", "    return f(x) * 2; /* in g */", "}",
        "float4 main(float4 p : POSITION) : SV_Position { return p * g(p.x); }", ""]).encode())
    text = translate(path, "vs", "main").text
    assert "return x;  // after f\n}\n\n// before g\nfloat g(float x)" in text
    assert "return f(x) * float(2);  /* in g */\n}" in text
    assert "\r" not in text


def test_wide_double_inputs_take_two_locations_as_in_glslang(tmp_path):
    """A `double3`/`double4` (and each row of a double matrix with three or four columns)
    takes two locations: numbered as one, the next input overlapped it (glslang rejected
    the GLSL). The locations are glslang's own (its SPIR-V through SPIRV-Cross)."""
    import re

    from shadergen.build.translate import compile_pruned
    from shadergen.render.crosscheck import oracle_glsl_from_spirv

    path = tmp_path / "doubles.ps.hlsl"
    path.write_text("float4 main(double3 a : TEXCOORD0, double4 b : TEXCOORD1, float c : "
                    "TEXCOORD2, double2x3 m : TEXCOORD3, float e : TEXCOORD5) : SV_Target\n"
                    "{\n    return float4((float3)a + (float3)b.xyz + (float3)m[1], c + e);\n}\n")
    translation = translate(path, "ps", "main")

    def inputs(text: str) -> list[int]:
        return [int(n) for n in re.findall(r"layout\(location = (\d+)\) (?:flat )?in ", text)]

    oracle = oracle_glsl_from_spirv(compile_pruned(translation.hlsl, "frag", "main"))
    assert inputs(translation.text) == inputs(oracle) == [0, 2, 4, 5, 9]


def test_typed_buffers_run_both_ways_through_buffer_textures(tmp_path):
    """SPIRV-Cross writes typed buffers as samplerBuffer / imageBuffer (ours are storage
    blocks): the harness binds them as buffer textures over the same GL buffers, so the
    two programs are compared (unbound, the oracle wrote nothing and every program with a
    typed buffer differed). A resource named by a GLSL keyword (`buffer`) is SPIRV-Cross's
    `_buffer`."""
    from translate_checks import translated

    source = ("Buffer<float4> Positions : register(t0);\nBuffer<uint> Ids : register(t1);\n"
              "Buffer<float3> Colors : register(t2);\n"
              "RWBuffer<uint2> Pairs : register(u0);\nRWBuffer<float> Weights : register(u1);\n"
              "RWByteAddressBuffer buffer : register(u2);\n"
              "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
              "    if (id.y != 0) return;  // one writer per element\n"
              "    Pairs[id.x] = uint2(Ids[id.x], Ids[id.x + 1] * 2);\n"
              "    Weights[id.x] = dot(Positions[id.x], 1) + Colors[id.x].y;\n"
              "    buffer.Store(id.x * 4, Ids[id.x] + 3);\n}\n")
    run_compute(tmp_path, source)
    text = translated(tmp_path, source).text
    assert "buffer Pairs_buffer { uvec2 Pairs[]; }" in text


def test_a_static_local_its_function_writes_is_refused(tmp_path):
    """HLSL's static local keeps its value between calls; printed as a plain GLSL local it
    started again at each call (glslang's staticFuncInit test gave 45 for 60). One the
    function only reads is the same as a plain local."""
    body = ("float count()\n{\n    static float n = 2.0;\n    WRITE\n    return n;\n}\n"
            "RWStructuredBuffer<float> Out : register(u0);\n[numthreads(64, 1, 1)]\n"
            "void main(uint3 id : SV_DispatchThreadID)\n{\n"
            "    if (id.y == 0) Out[id.x] = count() + count() * id.x;\n}\n")
    for write in ("n += 10.0;", "n++;", "sincos(n, n, n);"):
        line, message = refusal(tmp_path, body.replace("WRITE", write))
        assert (line, message) == (3, "cannot translate to GLSL: the static local 'n', which its "
                                      "function writes (GLSL has no static locals: its value "
                                      "would not last from one call to the next)"), write
    run_compute(tmp_path, body.replace("WRITE", "float m = n * 2;"))


def test_cbuffers_at_one_register_of_different_spaces_get_bindings_of_their_own(tmp_path):
    """`register(b0)` and `register(b0, space1)` (SaschaWillems' inline uniform blocks): one
    GL binding point held both, so one cbuffer was read for the other."""
    source = ("cbuffer A : register(b0) { float4 a; };\n"
              "cbuffer B : register(b0, space1) { float4 b; };\n"
              "cbuffer C : register(b1) { float4 c; };\n"
              "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(64, 1, 1)]\n"
              "void main(uint3 id : SV_DispatchThreadID) { Out[id.x] = a + 2 * b + 3 * c; }\n")
    translation = run_compute(tmp_path, source)
    assert [(cb["name"], cb["binding"]) for cb in translation.bindings["constant_buffers"]] \
        == [("A", 0), ("B", 2), ("C", 1)]


def test_a_constant_buffer_template_is_a_cbuffer_at_its_register(tmp_path):
    """`ConstantBuffer<T> CB : register(b1)` (SM 5.1, D3D12 samples) is `cbuffer CB :
    register(b1) { T CB; }`: it was a struct global in `$Globals`, at another register
    and under another name (and the oracle's uniforms were not found)."""
    source = ("struct Params { float2 invLow; float stepSize; float4 tint; };\n"
              "ConstantBuffer<Params> CB : register(b1);\n"
              "cbuffer Other : register(b0) { float4 k; };\n"
              "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(64, 1, 1)]\n"
              "void main(uint3 id : SV_DispatchThreadID)\n"
              "{ Out[id.x] = CB.tint * CB.stepSize + CB.invLow.xyxy + k; }\n")
    translation = run_compute(tmp_path, source)
    cbuffers = {cb["name"]: cb for cb in translation.bindings["constant_buffers"]}
    assert set(cbuffers) == {"CB", "Other"} and cbuffers["CB"]["register"] == "b1"
    assert [m["name"] for m in cbuffers["CB"]["members"]] == ["CB.invLow", "CB.stepSize",
                                                              "CB.tint"]
    assert "cbuffer CB : register(b1)" in translate(tmp_path / "rule.hlsl", "cs", "main",
                                                    target="hlsl").text


def test_sample_and_centroid_inputs_are_driven_with_their_qualifiers(tmp_path):
    """The cross-check's driving vertex shader writes each input with the pixel shader's
    own qualifiers: Mesa does not link a plain output to a `sample` input (TheRealMJP's
    BakingLab failed so)."""
    from translate_checks import assert_equal

    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "qualified.ps.hlsl"
    path.write_text("float4 main(sample float2 uv : TEXCOORD0, centroid float3 n : NORMAL,\n"
                    "            noperspective float w : TEXCOORD1) : SV_Target\n"
                    "{\n    return float4(uv * w, n.x + n.y, 1);\n}\n")
    rows, _ = crosscheck_pixel(path, "main")
    assert_equal(rows)


def test_a_texture_in_a_cbuffer_is_refused_by_name(tmp_path):
    """A texture declared inside a cbuffer (fxc and glslang hoist it) was an internal error
    in the cbuffer layout."""
    line, message = refusal(tmp_path, "cbuffer C : register(b0) { float4 k; Texture2D t; };\n"
                            "SamplerState S : register(s0);\n"
                            "float4 main(float2 uv : TEXCOORD0) : SV_Target"
                            " { return t.Sample(S, uv) * k; }\n", "ps")
    assert (line, message) == (1, "the Texture2D 't' declared inside cbuffer 'C' is not "
                                  "supported (fxc and glslang take it as a global of its own: "
                                  "declare it outside the block)")
