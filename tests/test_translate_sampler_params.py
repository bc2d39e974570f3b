"""Functions with sampler parameters (`float4 fetch(Texture2D t, SamplerState s, ...)`):
GLSL samples through combined samplers, a texture and a sampler that are both globals, so
such a function is printed once per sampler its calls pass (`specialize.py`, as buffer
parameters are), each copy sampling with its global; every program runs both ways."""

from __future__ import annotations

from translate_checks import refusal, run_compute

HEAD = ("Texture2D Tex : register(t0);\nTexture2D<float> Depth : register(t1);\n"
        "SamplerState Lin : register(s0);\nSamplerState Pt : register(s1);\n"
        "SamplerComparisonState Cmp : register(s2);\n"
        "RWStructuredBuffer<float4> Out : register(u0);\n")
MAIN = ("[numthreads(8, 8, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    float2 uv = (id.xy + 0.5) / 8.0;\n    Out[id.x + id.y * 8] = BODY;\n}\n")


def _program(functions: str, body: str) -> str:
    return HEAD + functions + MAIN.replace("BODY", body)


def test_a_texture_and_a_sampler_parameter_are_one_combined_sampler_per_call(tmp_path):
    text = run_compute(tmp_path, _program(
        "float4 fetch(Texture2D t, SamplerState s, float2 uv)"
        " { return t.SampleLevel(s, uv, 0); }\n",
        "fetch(Tex, Lin, uv) + fetch(Tex, Pt, uv) * 2")).text
    assert "vec4 fetch_Lin(sampler2D t_s, vec2 uv)" in text
    assert "fetch_Lin(Tex_Lin, uv) + fetch_Pt(Tex_Pt, uv)" in text
    assert "SamplerState" not in text


def test_a_global_texture_sampled_with_a_sampler_parameter_passed_on(tmp_path):
    run_compute(tmp_path, _program(
        "float4 only(SamplerState s, float2 uv)"
        " { return Tex.SampleLevel(s, uv, 0) + Tex.GatherRed(s, uv); }\n"
        "float4 outer(SamplerState s, float2 uv) { return only(s, uv * 0.5); }\n",
        "only(Pt, uv) + outer(Lin, uv) + outer(Pt, uv)"))


def test_a_comparison_sampler_parameter(tmp_path):
    run_compute(tmp_path, _program(
        "float shadow(SamplerComparisonState c, float2 uv, float z)"
        " { return Depth.SampleCmpLevelZero(c, uv, z); }\n"
        "float pcf(Texture2D<float> d, SamplerComparisonState c, float2 uv)"
        " { return d.SampleCmpLevelZero(c, uv, 0.25) + d.SampleCmpLevelZero(c, uv, 0.75); }\n",
        "shadow(Cmp, uv, 0.5) + pcf(Depth, Cmp, uv)"))


def test_a_texture_parameter_passed_on_beside_a_sampler_is_refused(tmp_path):
    line, message = refusal(tmp_path, _program(
        "float4 fetch(Texture2D t, SamplerState s, float2 uv)"
        " { return t.SampleLevel(s, uv, 0); }\n"
        "float4 twice(Texture2D t, float2 uv) { return fetch(t, Lin, uv) * 2; }\n",
        "twice(Tex, uv)"))
    assert (line, message) == (8, "cannot translate to GLSL: a texture parameter passed on to "
                                  "'fetch', which takes a sampler parameter")
