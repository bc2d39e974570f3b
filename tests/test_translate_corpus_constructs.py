"""`shadergen translate` of constructs found in the public corpus's failures: each a small
program of our own run both ways (shadergen's GLSL and glslang → SPIRV-Cross's GLSL of the
same HLSL, floats within 1e-5, integers exactly), and the refusals that stay."""

from __future__ import annotations

import json

import numpy as np
import pytest
from translate_checks import TOLERANCE, refusal, run_compute

from shadergen.build.translate import translate

TEXTURE_ARRAYS = """
cbuffer C : register(b0) { uint which; uint count; };
static const int SHADOWS = 2;
Texture2D<float4> Layers[3] : register(t1);
Texture2D<float> Shadows[SHADOWS] : register(t4);
SamplerState pointClamp : register(s0);
RWStructuredBuffer<float4> Out : register(u0);
float shadow(int i, float2 uv)
{
    Texture2D<float> map = Shadows[i];
    return map.SampleLevel(pointClamp, uv, 0) + map.Load(int3(3, 4, 0));
}
[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float2 uv = (float2(id.x % 8, id.x / 8) + 0.5f) / 8.0f;
    float4 r = Layers[which % 3].SampleLevel(pointClamp, uv, 0)
        + Layers[2].Load(int3(id.x % 16, 1, 0)) - Layers[0][uint2(id.x % 16, 5)];
    uint w, h;
    Layers[1].GetDimensions(w, h);
    r.x += w + shadow(1, uv) + Layers[count % 2].GatherRed(pointClamp, uv).y;
    Out[id.x] = r;
}
"""


def test_texture_arrays_are_arrays_of_combined_samplers(tmp_path):
    """`Texture2D t[3]` with constant and uniform indices, a local texture standing for an
    element; every element bound to its own data, at consecutive slots."""
    translation = run_compute(tmp_path, TEXTURE_ARRAYS)
    text = translation.text
    assert "uniform sampler2D Layers_pointClamp[3];" in text
    assert "textureLod(Layers_pointClamp[floatBitsToUint(cb_C[0].x) % uint(3)]" in text
    assert "texelFetch(Layers_texel[2]" in text and "texelFetch(Layers_texel[0]" in text
    assert "Shadows_pointClamp[i]" in text and " map" not in text
    textures = translation.bindings["textures"]
    assert [(t["name"], t["register"]) for t in textures] == [
        ("Layers[0]", "t1"), ("Layers[1]", "t2"), ("Layers[2]", "t3"),
        ("Shadows[0]", "t4"), ("Shadows[1]", "t5")]
    units = {p["name"]: (p["unit"], p["count"])
             for p in translation.bindings["combined_samplers"]}
    assert units == {"Layers_pointClamp": (0, 3), "Layers_texel": (3, 3),
                     "Shadows_pointClamp": (6, 2), "Shadows_texel": (8, 2)}
    json.dumps(translation.bindings)


def test_texture_array_elements_read_their_own_textures(tmp_path):
    """The cross-check binds each element to its own seeded data: the difference of two
    elements' texels is that of their data (not zero, as one unit for all would give)."""
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text("Texture2D<float4> Layers[3] : register(t0);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n"
                    "[numthreads(16, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Layers[2].Load(int3(id.x, 1, 0))"
                    " - Layers[0][uint2(id.x, 1)]; }\n")
    translation = translate(path, "cs", "main", [], {})
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    expected = resources.textures["Layers[2]"][1] - resources.textures["Layers[0]"][1]
    got = written["Out"].view(np.float32).reshape(-1, 4)[:16]
    np.testing.assert_allclose(got, expected, rtol=1e-6)
    assert np.abs(expected).max() > 0.1


@pytest.mark.parametrize("source, line, message", [
    ("Texture2D Ts[] : register(t0);\nSamplerState S;\nRWStructuredBuffer<float4> O;\n"
     "[numthreads(1, 1, 1)]\nvoid main() { O[0] = Ts[0].SampleLevel(S, 0.5f, 0); }\n",
     1, "the unbounded resource array 'Ts'"),
    ("Texture2D T;\nSamplerState Ss[2];\nRWStructuredBuffer<float4> O;\n"
     "[numthreads(1, 1, 1)]\nvoid main() { O[0] = T.SampleLevel(Ss[1], 0.5f, 0); }\n",
     2, "the resource array 'Ss' (only arrays of sampled textures are translated)"),
    ("Texture2D Ts[2];\nSamplerState S;\nRWStructuredBuffer<float4> O;\n"
     "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
     "{ uint i = id.x; Texture2D t = Ts[i]; i++; O[0] = t.SampleLevel(S, 0.5f, 0); }\n",
     6, "the local texture 't': 'i' is written in its function"),
])
def test_resource_arrays_and_local_textures_glsl_cannot_hold_are_located_errors(
        tmp_path, source, line, message):
    found, text = refusal(tmp_path, source)
    assert found == line and message in text


def test_nested_matrix_initializers_are_flat_lists(tmp_path):
    """A matrix initializer with inner braces (rows) is its flat list of components."""
    text = run_compute(tmp_path, "RWStructuredBuffer<float4> Out : register(u0);\n"
                "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
                "    const float3x2 m = { { 1, 2 }, { 3, 4 }, { 5, 6 } };\n"
                "    Out[id.x] = m[id.x % 3].xyxy + m[2][id.x % 2];\n}\n").text
    assert "mat3x2(1, 2, 3, 4, 5, 6)" in text


def test_a_buffer_without_an_element_holds_float4(tmp_path):
    """`Buffer b;` is `Buffer<float4>`; glslang makes a texel buffer of it, which the
    cross-check does not bind, so the reference is numpy."""
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text("Buffer Values : register(t0);\nRWStructuredBuffer<float4> Out : register(u0);"
                    "\n[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Values.Load(id.x) * 2 + Values[id.x + 1]; }\n")
    translation = translate(path, "cs", "main", [], {})
    assert "vec4 Values[]" in translation.text
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    values = resources.buffers["Values"].view(np.float32).reshape(-1, 4)
    np.testing.assert_allclose(written["Out"].view(np.float32).reshape(-1, 4)[:64],
                               values[:64] * 2 + values[1:65], rtol=1e-6)


GATHER_COMPARE = """
Texture2D<float> Depth : register(t0);
SamplerComparisonState shadowCmp : register(s0);
float4 main(float4 position : SV_Position) : SV_Target0
{
    float2 uv = position.xy / 32.0f;
    return Depth.GatherCmpRed(shadowCmp, uv, 0.25f, int2(1, -1))
        + Depth.GatherCmp(shadowCmp, uv, 0.75f, int2(0, 1)) * 4;
}
"""


def test_gather_compare_red_is_the_shadow_gather(tmp_path):
    """GatherCmpRed is GLSL's shadow gather (with an offset: textureGatherOffset), drawn
    both ways (only with offsets: without one glslang 13.1 makes invalid SPIR-V of either,
    a Bias operand on OpImageDrefGather)."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "gather.hlsl"
    path.write_text(GATHER_COMPARE)
    rows, _ = crosscheck_pixel(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows
    text = translate(path, "ps", "main", [], {}).text
    assert "textureGatherOffset(Depth_shadowCmp, uv, 0.25f, ivec2(1, -1))" in text
    path.write_text(GATHER_COMPARE.replace(", int2(1, -1))", ")"))  # GatherCmp's GLSL
    assert "textureGather(Depth_shadowCmp, uv, 0.25f)" in translate(path, "ps", "main").text


def test_gather_compare_of_other_components_is_a_located_error(tmp_path):
    line, message = refusal(tmp_path, GATHER_COMPARE.replace(
        "GatherCmp(shadowCmp", "GatherCmpGreen(shadowCmp"), "ps")
    assert line == 8 and "'GatherCmpGreen' (GLSL's shadow gathers compare" in message


LEVEL_OF_DETAIL = """
Texture2D Tex : register(t0);
SamplerState linearWrap : register(s0);
float4 main(float4 position : SV_Position) : SV_Target0
{
    float2 uv = position.xy * float2(0.37f, 0.11f);
    return float4(Tex.CalculateLevelOfDetail(linearWrap, uv),
                  Tex.CalculateLevelOfDetailUnclamped(linearWrap, uv * 4), uv);
}
"""


def test_level_of_detail_queries_in_a_pixel_shader(tmp_path):
    """CalculateLevelOfDetail[Unclamped] -> textureQueryLod's .x / .y, drawn both ways."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "lod.hlsl"
    path.write_text(LEVEL_OF_DETAIL)
    rows, _ = crosscheck_pixel(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows
    text = translate(path, "ps", "main", [], {}).text
    assert "textureQueryLod(Tex_linearWrap, uv).x" in text and ").y, uv)" in text
    line, message = refusal(tmp_path, "Texture2D T;\nSamplerState S;\n"
                             "RWStructuredBuffer<float> O;\n[numthreads(1, 1, 1)]\n"
                             "void main() { O[0] = T.CalculateLevelOfDetail(S, 0.5f); }\n")
    assert line == 5 and "'CalculateLevelOfDetail' outside a pixel shader" in message


CONSTANT_BOUNDS = """
static const int SIZE = 5;
static const int BEGIN = SIZE / -2;
static const int END = SIZE / 2 + 1;
static const float WEIGHT = 1.0f / (float)SIZE;
Texture2D Tex : register(t0);
SamplerState pointClamp : register(s0);
RWStructuredBuffer<float4> Out : register(u0);
[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float2 uv = (float2(id.xy) + 0.5f) / 16.0f;
    float4 sum = 0;
LOOP
    Out[id.y * 16 + id.x] = sum * WEIGHT;
}
"""


def test_loops_bounded_by_static_constants_are_unrolled(tmp_path):
    """VarianceShadows11's blur: the counter runs between `static const` integers (their
    arithmetic truncating as HLSL's), and a global constant's initializer casts; the
    reference is SPIRV-Cross's GLSL of the loop unrolled by hand (it keeps glslang's
    variable offsets, which Mesa refuses)."""
    from shadergen.build.translate import compile_pruned
    from shadergen.render.core.compute import dispatch, seeded_resources
    from shadergen.render.crosscheck import compare_written, oracle_glsl_from_spirv

    looped, by_hand = tmp_path / "looped.hlsl", tmp_path / "by_hand.hlsl"
    looped.write_text(CONSTANT_BOUNDS.replace("LOOP", "    [unroll] for (int x = BEGIN; x < END;"
                                              " ++x)\n        sum += Tex.SampleLevel("
                                              "pointClamp, uv, 0, int2(x, 0)) * (x + 3);"))
    by_hand.write_text(CONSTANT_BOUNDS.replace("LOOP", "\n".join(
        f"    sum += Tex.SampleLevel(pointClamp, uv, 0, int2({x}, 0)) * ({x} + 3);"
        for x in (-2, -1, 0, 1, 2))))
    ours = translate(looped, "cs", "main")
    assert [f"const int x = {x};" in ours.text for x in (-3, -2, 2, 3)] == [
        False, True, True, False]
    assert "const float WEIGHT = 1.0f / float(SIZE);" in ours.text
    reference = translate(by_hand, "cs", "main")
    oracle = oracle_glsl_from_spirv(compile_pruned(reference.hlsl, "comp", "main"))
    resources = seeded_resources(ours.bindings)
    rows = compare_written(dispatch(ours.text, ours.bindings, resources, (2, 2, 1)),
                           dispatch(oracle, reference.bindings, resources, (2, 2, 1),
                                    oracle=True), {"Out"})
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows


def test_cbuffer_arrays_used_whole_are_built_from_their_registers(tmp_path):
    """Xbox-ATG's PBREffect passes `float3 PBR_LightColor[3]` (a cbuffer array) to a
    function: the GLSL array is built element by element from the packed registers."""
    text = run_compute(tmp_path, """
struct Light { float3 direction; float range; float2 cone; };
cbuffer Lights : register(b0)
{
    float pad;
    float3 colors[3];
    Light lights[2];
    float2 weights[2];
};
RWStructuredBuffer<float4> Out : register(u0);
float3 sum(float3 c[3], float2 w[2]) { return c[0] * w[0].x + c[1] * w[1].y + c[2]; }
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    Light copy[2] = lights;
    Out[id.x] = float4(sum(colors, weights) + copy[id.x % 2].direction, copy[1].cone.y);
}
""").text
    assert "sum(vec3[3](cb_Lights[1].xyz, cb_Lights[1 + 1].xyz, cb_Lights[1 + 2].xyz), " \
        "vec2[2](cb_Lights[8].xy, cb_Lights[8 + 1].xy))" in text
    assert "Light[2](Light(cb_Lights[4].xyz, cb_Lights[4].w, cb_Lights[4 + 1].xy), " in text


def test_a_render_target_output_of_a_vertex_shader_is_an_ordinary_output(tmp_path):
    """TheRealMJP's VSMConvert.hlsl compiles its pixel shaders as vertex shaders: glslang
    places `SV_Target0` there like any output, and so does the translation."""
    from shadergen.render.crosscheck import crosscheck_vertex

    path = tmp_path / "vs.hlsl"
    path.write_text("struct VSOut { float4 pos : SV_Position; float2 uv : TEXCOORD0; };\n"
                    "float4 main(in VSOut input) : SV_Target0\n"
                    "{ return input.pos * input.uv.x + input.uv.y; }\n")
    rows, _ = crosscheck_vertex(path, "main")
    assert [r.resource for r in rows] == ["location0"] and rows[0].max_difference <= TOLERANCE
    assert "layout(location = 0) out vec4 out_SV_Target0;" in translate(path, "vs", "main").text


def test_initializer_lists_without_inner_braces_fill_components_in_order(tmp_path):
    """fxc fills `float2 v[2] = { 1, 2, 3, 4 }` and a struct's fields from one flat list;
    GLSL needs each element's constructor (glslang refuses such HLSL: no oracle, the
    reference is the values themselves)."""
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text("struct S { float2 a; float b; int c; };\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(4, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n{\n"
                    "    S s = { 1.5f, 2.0f, 3.0f, 4 };\n    float2 v[2] = { 1, 2, 3, 4 };\n"
                    "    Out[id.x] = float4(s.a, s.b + s.c, v[id.x % 2].y);\n}\n")
    translation = translate(path, "cs", "main")
    assert "S s = S(vec2(1.5f, 2.0f), 3.0f, 4);" in translation.text
    written = dispatch(translation.text, translation.bindings,
                       seeded_resources(translation.bindings), (1, 1, 1))
    got = written["Out"].view(np.float32).reshape(-1, 4)[:4]
    np.testing.assert_array_equal(got, [[1.5, 2, 7, 2], [1.5, 2, 7, 4]] * 2)
    line, message = refusal(tmp_path, "RWStructuredBuffer<float4> Out : register(u0);\n"
                             "[numthreads(1, 1, 1)]\nvoid main()\n"
                             "{ float2 v[2] = { 1, 2, 3 }; Out[0] = v[0].xyxy; }\n")
    assert line == 4 and "an initializer list of 3 values for 'float2[2]'" in message


def test_a_texture_passed_on_to_a_function_that_compares_is_a_shadow_sampler(tmp_path):
    """MiniEngine's ModelViewerPS passes a texture through one function to another that
    samples it with a comparison sampler: each parameter is the shadow pair (its GLSL was
    a plain `sampler2D`, which glslang refused)."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "shadow.hlsl"
    path.write_text(
        "Texture2D<float> texShadow : register(t0);\nTexture2D<float4> albedo : register(t1);\n"
        "SamplerComparisonState shadowSampler : register(s0);\n"
        "SamplerState linearClamp : register(s1);\n"
        "float Shadow(float3 c, Texture2D<float> texShadow)\n"
        "{ return texShadow.SampleCmpLevelZero(shadowSampler, c.xy, c.z); }\n"
        "float4 Apply(float3 c, Texture2D<float> map, Texture2D<float4> tint)\n"
        "{ return Shadow(c, map) * tint.SampleLevel(linearClamp, c.xy, 0); }\n"
        "float4 main(float4 p : SV_Position) : SV_Target0\n{\n"
        "    float3 c = float3(p.xy / 32.0f, 0.5f);\n"
        "    return Apply(c, texShadow, albedo) + Shadow(c.yxz, texShadow);\n}\n")
    rows, _ = crosscheck_pixel(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows
    text = translate(path, "ps", "main").text
    assert "vec4 Apply(vec3 c, sampler2DShadow map_shadowSampler, " \
        "sampler2D tint_linearClamp)" in text
    assert "float Shadow(vec3 c, sampler2DShadow texShadow_shadowSampler)" in text


def test_a_point_size_output_is_gl_point_size(tmp_path):
    """An output marked `vk::builtin("PointSize")` (SaschaWillems' particle vertex shaders'
    PSIZE) is glslang's PointSize built-in: `gl_PointSize`, not a location of its own
    (which overlapped the next output's); a bare PSIZE is an ordinary output, as glslang
    makes it (the next stage reads it), both run as SPIRV-Cross's do."""
    from shadergen.render.crosscheck import crosscheck_vertex

    path = tmp_path / "vs.hlsl"
    path.write_text("struct VSOut { float4 pos : SV_Position;\n"
                    "    [[vk::builtin(\"PointSize\")]] float size : PSIZE;\n"
                    "    [[vk::location(0)]] float4 color : COLOR0; };\n"
                    "VSOut main(float4 p : POSITION0)\n"
                    "{ VSOut o; o.pos = p; o.size = 4.0f + p.x; o.color = p.yxwz; return o; }\n")
    rows, _ = crosscheck_vertex(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows
    text = translate(path, "vs", "main").text
    assert "gl_PointSize = " in text and "out_PSIZE" not in text
    path.write_text(path.read_text().replace('[[vk::builtin(\"PointSize\")]] ', "")
                    .replace("[[vk::location(0)]] ", ""))
    rows, _ = crosscheck_vertex(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows
    assert "gl_PointSize" not in translate(path, "vs", "main").text


def test_image_dimensions_into_int_components(tmp_path):
    """SaschaWillems' computeraytracing reads an image's size into an `int2` (fxc converts):
    each out argument is written as its own type."""
    text = run_compute(tmp_path, "RWTexture2D<float4> Img : register(u1);\n"
                "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(8, 1, 1)]\n"
                "void main(uint3 id : SV_DispatchThreadID)\n"
                "{ int2 dim; float w, h; Img.GetDimensions(dim.x, dim.y);\n"
                "  Img.GetDimensions(w, h); Out[id.x] = float4(dim - (int)id.x, w, h); }\n").text
    assert "dim.x = int(imageSize(Img).x)" in text and "w = float(imageSize(Img).x)" in text


def test_comparisons_on_one_dimensional_textures(tmp_path):
    """SampleCmp and SampleCmpLevelZero on Texture1D (a vec3 coordinate, y unused) and
    Texture1DArray; glslang compiles the GLSL (the harness binds 2D textures only, so
    this is checked by text); an integer texture has no GLSL shadow sampler."""
    path = tmp_path / "cmp.hlsl"
    path.write_text(
        "Texture1D<float> Line : register(t0);\nTexture1DArray<float> Lines : register(t1);\n"
        "SamplerComparisonState cmp : register(s0);\n"
        "float4 main(float4 p : SV_Position) : SV_Target0\n{\n"
        "    float u = p.x / 32.0f;\n"
        "    return float4(Line.SampleCmp(cmp, u, 0.5f), Line.SampleCmpLevelZero(cmp, u, 0.25f),\n"
        "                  Lines.SampleCmp(cmp, float2(u, 1), 0.5f, 2),\n"
        "                  Lines.SampleCmpLevelZero(cmp, float2(u, 0), 0.75f));\n}\n")
    text = translate(path, "ps", "main").text
    assert "uniform sampler1DShadow Line_cmp;" in text
    assert "texture(Line_cmp, vec3(u, 0.0, 0.5f))" in text
    assert "textureLod(Line_cmp, vec3(u, 0.0, 0.25f), 0.0)" in text
    assert "textureOffset(Lines_cmp, vec3(vec2(u, float(1)), 0.5f), 2)" in text
    line, message = refusal(tmp_path, path.read_text().replace(
        "Texture1D<float> Line", "Texture1D<int> Line"), "ps")
    assert line == 7 and "a comparison with the integer texture 'Line'" in message


def test_isfinite_and_d3dcolor_to_ubyte4(tmp_path):
    """Intrinsics GLSL has no single call for: helpers (each argument evaluated once)."""
    text = run_compute(tmp_path, "StructuredBuffer<float4> In : register(t0);\n"
                "RWStructuredBuffer<float4> Out : register(u0);\n"
                "RWStructuredBuffer<int4> IOut : register(u1);\n[numthreads(64, 1, 1)]\n"
                "void main(uint3 id : SV_DispatchThreadID)\n{\n"
                "    float4 v = In[id.x]; float zero = v.x - v.x;\n"
                "    float4 odd = float4(v.x, 1.0f / zero, zero / zero, -1.0f / zero);\n"
                "    Out[id.x] = (float4)isfinite(odd) + isfinite(v.w * 2.0f);\n"
                "    IOut[id.x] = D3DCOLORtoUBYTE4(abs(v));\n}\n").text
    assert "shadergen_isfinite(odd)" in text and "shadergen_D3DCOLORtoUBYTE4(abs(v))" in text


def test_lit_raises_the_specular_term_to_the_power(tmp_path):
    """lit(n.l, n.h, m) = (1, max(n.l, 0), n.l < 0 || n.h < 0 ? 0 : pow(n.h, m), 1), as
    D3D documents it; glslang 13.1 makes the specular `n.h * m`, so the reference is numpy."""
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text("StructuredBuffer<float4> In : register(t0);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(64, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n"
                    "{ float4 v = In[id.x]; Out[id.x] = lit(v.x, v.y, 4.0f); }\n")
    translation = translate(path, "cs", "main")
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    v = resources.buffers["In"].view(np.float32).reshape(-1, 4)[:64].astype(np.float64)
    lit, n_dot_h = v[:, 0], v[:, 1]
    specular = np.where((lit < 0) | (n_dot_h < 0), 0, np.abs(n_dot_h) ** 4)
    expected = np.stack([np.ones(64), np.maximum(lit, 0), specular, np.ones(64)], 1)
    np.testing.assert_allclose(written["Out"].view(np.float32).reshape(-1, 4)[:64], expected,
                               rtol=1e-5, atol=TOLERANCE)


def test_conservative_depth_outputs(tmp_path):
    """SV_DepthGreaterEqual / SV_DepthLessEqual write gl_FragDepth redeclared with
    depth_greater / depth_less (GLSL 4.20's conservative depth), drawn both ways."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "depth.hlsl"
    path.write_text("float4 main(float4 p : SV_Position, out float d : SV_DepthGreaterEqual)"
                    " : SV_Target0\n{ d = p.z * 0.5f + 0.25f; return p.xyxy / 32.0f; }\n")
    rows, _ = crosscheck_pixel(path, "main")
    assert "depth" in {r.resource for r in rows}, rows
    assert all(r.max_difference <= TOLERANCE for r in rows), rows
    assert "layout(depth_greater) out float gl_FragDepth;" in translate(path, "ps", "main").text
    path.write_text(path.read_text().replace("GreaterEqual", "LessEqual"))
    assert "layout(depth_less) out float gl_FragDepth;" in translate(path, "ps", "main").text


def test_pixel_outputs_without_semantics_take_the_next_location(tmp_path):
    """glslang places a pixel shader's output without a semantic (D3D's compilers refuse
    it) after the locations taken so far, like any stage's; drawn both ways."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "ps.hlsl"
    path.write_text("struct O { float4 a : SV_Target1; float4 b; };\n"
                    "O main(float4 p : SV_Position) { O o; o.a = p; o.b = p * 2; return o; }\n")
    rows, _ = crosscheck_pixel(path, "main")
    assert len(rows) == 3 and all(r.max_difference <= TOLERANCE for r in rows), rows
    assert "layout(location = 2) out vec4 out_b;" in translate(path, "ps", "main").text


def test_a_render_target_past_location_zero_is_read_from_its_draw_buffer(tmp_path):
    """The pixel harness attaches location i's texture as draw buffer i: a shader writing
    only SV_Target1 draws the image the same shader draws to SV_Target0 (attachment 0 is
    then a filler, which GL leaves undefined: read as the target, it made the cross-check
    above fail after other draws)."""
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import draw_pixel
    from shadergen.render.crosscheck import _driver_vertex

    images = []
    for target in ("SV_Target0", "SV_Target1"):
        path = tmp_path / f"{target}.hlsl"
        path.write_text(f"float4 main(float4 p : SV_Position) : {target} "
                        "{ return p.xyxy / 8; }\n")
        translation = translate(path, "ps", "main")
        images.append(draw_pixel(translation.text, _driver_vertex(translation.bindings),
                                 translation.bindings,
                                 seeded_resources(translation.bindings, 1, 16), 8)[target])
    assert len(np.unique(images[0])) >= 8  # the pixel centres, not a cleared target
    np.testing.assert_array_equal(images[1], images[0])


def test_a_texture_array_takes_a_register_per_element(tmp_path):
    """`Texture2D ts[4];` without a register takes t0..t3, so the next texture is t4, as
    D3D assigns them (it took one slot: `other` shared t1 with `ts[1]`); an explicit
    `register(t0)` array keeps t0..t3 from the textures assigned after it."""
    def registers(arrays: str) -> dict[str, str]:
        path = tmp_path / "ps.hlsl"
        path.write_text(arrays + "Texture2D other;\nTexture2D more;\nSamplerState s;\n"
                        "float4 main(float2 uv : TEXCOORD0) : SV_Target\n{ return "
                        "ts[1].Sample(s, uv) + other.Sample(s, uv) + more.Sample(s, uv); }\n")
        return {t["name"]: t["register"]
                for t in translate(path, "ps", "main").bindings["textures"]}

    assert registers("Texture2D ts[4];\n") == {
        "ts[0]": "t0", "ts[1]": "t1", "ts[2]": "t2", "ts[3]": "t3", "other": "t4", "more": "t5"}
    placed = registers("Texture2D ts[4] : register(t0);\n")
    assert (placed["ts[3]"], placed["other"], placed["more"]) == ("t3", "t4", "t5")


def test_a_float_index_into_a_texture_array_is_truncated(tmp_path):
    """HLSL truncates a float index; GLSL wants an integer (glslang refused the GLSL)."""
    path = tmp_path / "ps.hlsl"
    path.write_text("cbuffer C { float f; };\nTexture2D ts[4] : register(t0);\n"
                    "SamplerState s;\nfloat4 main(float2 uv : TEXCOORD0) : SV_Target\n"
                    "{ return ts[f].Sample(s, uv); }\n")
    assert "texture(ts_s[int(cb_C[0].x)], uv)" in translate(path, "ps", "main").text


def test_two_outputs_at_one_location_are_a_located_error(tmp_path):
    """An output without a semantic takes the next location, which an `SV_Target0` after
    it names too: GLSL refuses the pair (glslang rejected shadergen's GLSL, exit 3)."""
    line, message = refusal(tmp_path, "struct O { float4 d;\n  float4 c : SV_Target0; };\n"
                             "O main(float4 p : SV_Position) { O o; o.d = p; o.c = p * 2; "
                             "return o; }\n", "ps")
    assert line == 2 and "'SV_Target0' at location 0, which 'd' takes too" in message


@pytest.mark.parametrize(("body", "message"), [
    ("uint n = 0, h;\n    Texture2D t = ts[n];\n    float4 a = t.Sample(s, uv);\n"
     "    ts[1].GetDimensions(n, h);\n", "'n' is written in its function"),
    ("int i = 0;\n    Texture2D t = ts[i];\n    float4 a = 0;\n"
     "    { int i = 1; a += t.Sample(s, uv) * i; }\n", "another 'i' is declared"),
])
def test_a_local_texture_whose_index_may_change_is_refused(tmp_path, body, message):
    """The index is printed where the local texture is used: written through a method's
    out argument, or shadowed by an inner declaration, it would read another texture
    (both printed wrong GLSL; review)."""
    line, text = refusal(tmp_path, "Texture2D ts[2];\nSamplerState s;\n"
                          "float4 main(float2 uv : TEXCOORD0) : SV_Target\n{\n    " + body +
                          "    return a + t.Sample(s, uv);\n}\n", "ps")
    assert line == 6 and message in text


def test_a_flat_initializer_converts_each_scalar_to_its_field(tmp_path):
    """Without inner braces, scalars fill a struct's fields in order, each converted to
    the field's type as HLSL converts it (`int` from 1.5, `bool` from 1; glslang refused
    `S(1.5, vec2(2, 3), 1)`; review)."""
    path = tmp_path / "ps.hlsl"
    path.write_text("struct S { int a; float2 b; bool c; };\n"
                    "static const S SS[2] = { 1.5, 2, 3, 1, 4.7, 5, 6, 0 };\n"
                    "float4 main(float4 p : COLOR0) : SV_Target\n"
                    "{ return float4(SS[1].b, SS[1].a, SS[0].c ? 1 : 0) + p; }\n")
    text = translate(path, "ps", "main").text
    assert "S(int(1.5), vec2(2, 3), bool(1)), S(int(4.7), vec2(5, 6), bool(0))" in text


def test_a_texture_array_used_in_part_is_bound_and_drawn(tmp_path):
    """Only `ts[1]` read: the driver keeps two of `ts_s`'s four elements, and the harness
    binds what it keeps (it raised "invalid uniform size"; review)."""
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "ps.hlsl"
    path.write_text("Texture2D ts[4];\nTexture2D other;\nSamplerState s;\n"
                    "float4 main(float2 uv : TEXCOORD0) : SV_Target\n"
                    "{ return ts[1].Sample(s, uv) - other.Sample(s, uv); }\n")
    rows, _ = crosscheck_pixel(path, "main")
    assert rows and all(r.max_difference <= TOLERANCE for r in rows), rows


def test_a_statement_that_only_names_a_resource_is_dropped(tmp_path):
    """`t1;` or `buf[0];` does nothing, and a texture used by no sampling call has no GLSL
    variable to name (glslang's register tests: GLSL that did not compile)."""
    path = tmp_path / "ps.hlsl"
    path.write_text("Texture2D t1 : register(t1);\nSamplerState s;\nBuffer<float4> b;\n"
                    "RWStructuredBuffer<uint4> u;\nfloat4 main() : SV_Target0\n"
                    "{ t1; s; b; u[7]; return 1; }\n")
    text = translate(path, "ps", "main").text
    assert "t1;" not in text and "u[7];" not in text
