"""HLSL names that GLSL reserves: its keywords and the built-in functions the translation
calls are renamed (`name_`), so a local, parameter or function of that name neither
fails to compile nor hides or overloads the function the translation emits."""

from __future__ import annotations

import pytest
from translate_checks import refusal, run_compute

from shadergen.build.translate import translate
from shadergen.codegen.glsl.printer import GlslPrinter

# Locals named after the GLSL functions that SampleLevel, Load, GetDimensions, asuint,
# countbits, firstbithigh, f16tof32, InterlockedAdd and the RW texture reads and writes
# become, next to calls of those intrinsics in their scope; GLSL keywords as names; user
# functions with a GLSL built-in's name and signature.
SOURCE = """
Texture2D<float4> tex : register(t0);
SamplerState smp : register(s0);
RWTexture2D<float4> img : register(u0);
RWStructuredBuffer<uint> counts : register(u1);
RWStructuredBuffer<float4> result : register(u2);

float3x3 inverse(float3x3 m) { return transpose(m); }
float roundEven(float x) { return x + 0.25; }
uint bitCount(uint v) { return v + 1; }

[numthreads(16, 16, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float textureLod = 0.0, texelFetch = 1.0, textureSize = 2.0, floatBitsToUint = 3.0;
    float findMSB = 4.0, unpackHalf2x16 = 5.0, imageLoad = 6.0, imageStore = 7.0;
    float atomicAdd = 8.0, image2D = 9.0, fvec2 = 10.0, centroid_ = 11.0;
    uint w, h;
    tex.GetDimensions(w, h);
    float2 uv = (float2(id.xy) + 0.5) / float2(w, h);
    float4 sampled = tex.SampleLevel(smp, uv, textureLod) + tex.Load(int3(id.xy % 4, 0));
    uint bits = asuint(sampled.x) ^ countbits(asuint(sampled.y)) ^ firstbithigh(id.x + 1u);
    float half_ = f16tof32(f32tof16(sampled.z));
    uint before;
    InterlockedAdd(counts[id.x % 4], 1u, before);
    float4 old = img[id.xy];
    img[id.xy] = old * 0.5 + sampled;
    float3x3 m = float3x3(sampled.xyz, sampled.yzx, sampled.zxy);
    float names = textureLod + texelFetch + textureSize + floatBitsToUint + findMSB
        + unpackHalf2x16 + imageLoad + imageStore + atomicAdd + image2D + fvec2 + centroid_;
    result[id.y * 16 + id.x] = float4(mul(inverse(m), sampled.xyz), roundEven(names))
        + float(bitCount(bits & 255u)) + half_;
}
"""


def test_reserved_names_compile_and_run_equal(tmp_path) -> None:
    translation = run_compute(tmp_path, SOURCE)
    glsl = translation.text
    for name in ("textureLod", "texelFetch", "textureSize", "floatBitsToUint", "findMSB",
                 "imageLoad", "imageStore", "atomicAdd", "image2D", "fvec2"):
        assert f"float {name}_ = " in glsl or f", {name}_ = " in glsl, name
    assert "mat3 inverse_(mat3 m)" in glsl
    assert "uint bitCount_(uint v)" in glsl


@pytest.mark.parametrize("name", ["textureLod", "bitCount", "sampler2DShadow", "uimage3D",
                                  "texture2DArray", "hvec3", "atomicCompSwap",
                                  "interpolateAtSample", "noise2", "packUnorm4x8"])
def test_glsl_reserved_names_are_renamed(name) -> None:
    assert GlslPrinter.name(name) == f"{name}_"


@pytest.mark.parametrize("name", ["lerp", "frac", "length", "uv", "texture_coord", "Sample"])
def test_other_names_are_kept(name) -> None:
    assert GlslPrinter.name(name) == name


def test_a_parameter_named_after_a_texture_function(tmp_path) -> None:
    path = tmp_path / "ps.hlsl"
    path.write_text("Texture2D t : register(t0);\nSamplerState s : register(s0);\n"
                    "float4 main(float4 textureGrad : TEXCOORD0) : SV_Target\n"
                    "{ return t.SampleGrad(s, textureGrad.xy, textureGrad.zw, textureGrad.zw)"
                    " * textureGrad; }\n")
    glsl = translate(path, "ps", "main").text  # glslang compiles it
    assert "textureGrad(" in glsl and "textureGrad_" in glsl


@pytest.mark.parametrize(("declaration", "word"), [
    ("float return = c.x;", "return"), ("float4 if = c;", "if"), ("int in = 1;", "in"),
    ("struct S { float struct; };", "struct"), ("float true = 0;", "true")])
def test_a_keyword_as_a_name_is_a_located_error(tmp_path, declaration, word) -> None:
    main = "float4 main(float4 c : COLOR0) : SV_Target\n{\n"
    if declaration.startswith("struct"):
        source = f"{declaration}\n{main}    S s = (S)0;\n    return c;\n}}\n"
    else:
        source = f"{main}    {declaration}\n    return c;\n}}\n"
    line, message = refusal(tmp_path, source, "ps")
    assert message == f"'{word}' is a keyword and cannot be used as a name"
    assert line == (1 if declaration.startswith("struct") else 3)


def test_contextual_words_stay_names(tmp_path) -> None:
    path = tmp_path / "ps.hlsl"
    path.write_text("float4 main(float4 c : COLOR0) : SV_Target\n{\n"
                    "    float point = c.x, line = c.y, sample = c.z, precise = c.w;\n"
                    "    return float4(point, line, sample, precise);\n}\n")
    glsl = translate(path, "ps", "main").text  # glslang compiles it
    assert "float point = " in glsl and "precise_" in glsl and "sample_" in glsl
