"""`shadergen translate` for plain HLSL: each translation rule run both ways, and refusals.

Every rule is a small compute shader: shadergen's GLSL and SPIRV-Cross's GLSL of the
same HLSL (glslang → SPIR-V → SPIRV-Cross) are dispatched on the same seeded
resources, and every written image and buffer must agree -- floats within 1e-5,
integers exactly.  Constructs GLSL cannot express must be located errors.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import ROOT

from shadergen.render.crosscheck import crosscheck_compute

FIXTURES = ROOT / "tests" / "hlsl" / "translate"
TOLERANCE = 1e-5

PREAMBLE = """
cbuffer Constants : register(b0)
{
    float4 k;
    int4 ik;
    float4x4 M;
    float3 offset;
    float scale;
};
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
RWStructuredBuffer<int4> IOut : register(u1);
Texture2D<float4> Tex : register(t1);
Texture3D<float4> Volume : register(t2);
SamplerState pointClamp : register(s0);
SamplerState linearClamp : register(s1);
RWTexture2D<float2> Image : register(u2);
RWTexture2D<uint> Counts : register(u3);
RWByteAddressBuffer Bytes : register(u4);
struct Particle { float3 position; float mass; };
RWStructuredBuffer<Particle> Particles : register(u5);
groupshared uint shared_sum;
groupshared float4 tile[64];
"""

RULES = {
    "vector && and ||":
        "bool4 p = In[id.x] > 0; bool4 q = In[id.x + 64] < 0.5f;\n"
        "    Out[id.x] = (float4)(p && q) + 2.0f * (float4)(p || q);",
    "image load and store": "Image[id.xy] = Image[id.yx] * 2.0f + float2(1, -1);",
    "compound image store": "Image[id.xy] += float2(id.x, 3.0f);",
    "byte-address Load4 and Store2":
        "uint4 v = Bytes.Load4(id.x * 16); Bytes.Store2(2048 + id.x * 8, v.yx + 1u);"
        " Bytes.Store(3072 + id.x * 4, Bytes.Load(id.x * 4) * 3u);",
    "Interlocked on groupshared, buffers and images":
        "if (id.x == 0) shared_sum = 0;\n"
        "    GroupMemoryBarrierWithGroupSync();\n"
        "    InterlockedAdd(shared_sum, id.x);\n"
        "    InterlockedMax(Counts[uint2(id.x % 4, 0)], id.x);\n"
        "    InterlockedAdd(Counts[uint2(id.x % 4, 1)], 2);\n"
        "    uint before;\n"
        "    Bytes.InterlockedOr(4 * (id.x % 8), 1u << (id.x % 32), before);\n"
        "    uint original;\n"
        "    InterlockedCompareExchange(Counts[uint2(id.x, 2)], Counts[uint2(id.x, 2)], 7u,"
        " original);\n"
        "    GroupMemoryBarrierWithGroupSync();\n"
        "    if (id.x == 0) Counts[uint2(0, 3)] = shared_sum;",
    "barriers and a groupshared tile":
        "tile[gi] = In[id.x]; GroupMemoryBarrierWithGroupSync();\n"
        "    Out[id.x] = tile[63 - gi] - tile[(gi + 1) % 64]; AllMemoryBarrier();",
    "Gather and GatherGreen, SampleLevel, Load":
        "float2 uv = (float2(id.x % 8, id.x / 8) + 0.25f) / 8.0f;\n"
        "    Out[id.x] = Tex.Gather(pointClamp, uv) + Tex.GatherGreen(pointClamp, uv, int2(1, 0))"
        " + Tex.SampleLevel(linearClamp, uv, 0) + Tex.Load(int3(id.x % 16, 2, 0));",
    "Texture3D sampling": "Out[id.x] = Volume.SampleLevel(linearClamp, float3(k.xy * 0.5f + "
                          "0.5f, id.x / 64.0f), 0);",
    "GetDimensions of textures, images and buffers":
        "uint w, h, levels, iw, ih, n, stride;\n"
        "    Tex.GetDimensions(0, w, h, levels); Image.GetDimensions(iw, ih);\n"
        "    In.GetDimensions(n, stride);\n"
        "    IOut[id.x] = int4(w + levels, h, iw * ih, n + stride);",
    "system values of a compute shader": "IOut[id.x] = int4(gid.x, gtid.x, gi, id.x);",
    "structured buffer of structs":
        "Particle p = Particles[id.x]; p.position += p.mass * offset;\n"
        "    Particles[id.x] = p; Particles[id.x].mass *= scale;",  # one thread each
    "matrices from a cbuffer": "Out[id.x] = mul(M, In[id.x]) + mul(In[id.x], M).wzyx;",
    "integer cbuffer members and switch":
        "int4 v = ik;\n"
        "    switch (id.x % 3) { case 0: v += 1; break; case 1: v *= 2; break;"
        " default: v = -v; break; }\n    IOut[id.x] = v;",
}


def _program(body: str) -> str:
    return (PREAMBLE + "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID, "
            "uint3 gid : SV_GroupID, uint3 gtid : SV_GroupThreadID, uint gi : SV_GroupIndex)\n"
            "{\n    " + body + "\n}\n")


def _assert_equal(rows) -> None:
    assert rows, "the program wrote nothing"
    for row in rows:
        limit = TOLERANCE if row.kind == "float" else 0
        assert row.kind in ("float", "integer"), row
        assert row.max_difference <= limit, row


@pytest.mark.parametrize("name", list(RULES))
def test_rule_runs_like_spirv_cross(name, tmp_path):
    path = tmp_path / "rule.hlsl"
    path.write_text(_program(RULES[name]))
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)


@pytest.mark.parametrize("fixture, entry", [("blur.cs.hlsl", "main"),
                                            ("histogram.cs.hlsl", "histogram")])
def test_realistic_compute_shaders_run_like_spirv_cross(fixture, entry):
    rows, _ = crosscheck_compute(FIXTURES / fixture, entry)
    _assert_equal(rows)
    assert any(r.kind == "integer" for r in rows) and len(rows) >= 2


def test_integer_remainder_truncates_like_hlsl(tmp_path):
    """HLSL's int % truncates; GLSL leaves negative operands undefined, and SPIRV-Cross's
    plain `%` gives other values on llvmpipe, so the reference here is numpy's fmod."""
    import numpy as np

    from shadergen.build.translate import translate
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(_program("int4 a = (int4)(In[id.x] * 8.0f);\n"
                             "    IOut[id.x] = a % 3 + (-a) % int4(5, -5, 7, -7);"))
    translation = translate(path, "cs", "main")
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    a = np.trunc(resources.buffers["In"].view(np.float32)[:256] * 8).astype(np.int64)
    divisors = np.tile([5, -5, 7, -7], 64)
    expected = np.fmod(a, 3) + np.fmod(-a, divisors)
    np.testing.assert_array_equal(written["IOut"].view(np.int32)[:256], expected)


def _cli(*args: str):
    return subprocess.run([sys.executable, "-m", "shadergen", "translate", *args],
                          capture_output=True, text=True, check=False)


def test_hlsl_target_is_pruned_and_self_contained(tmp_path):
    out = tmp_path / "blur.hlsl"
    run = _cli("--stage", "cs", "--entry", "main", "--target", "hlsl", "-o", str(out),
               str(FIXTURES / "blur.cs.hlsl"))
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    assert "unused" not in text and "fetch" in text
    assert "packoffset(c0.z)" in text and "register(u1)" in text


def test_spirv_target_writes_validated_spirv(tmp_path):
    out = tmp_path / "blur.spv"
    run = _cli("--stage", "cs", "--entry", "main", "--target", "spirv", "-o", str(out),
               str(FIXTURES / "blur.cs.hlsl"))
    assert run.returncode == 0, run.stderr
    assert out.read_bytes()[:4] == bytes.fromhex("03022307")


def test_glsl_target_keeps_names_and_writes_bindings(tmp_path):
    out, bindings = tmp_path / "blur.comp", tmp_path / "blur.json"
    run = _cli("--stage", "cs", "--entry", "main", "-o", str(out), "--bindings", str(bindings),
               str(FIXTURES / "blur.cs.hlsl"))
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    for name in ("vec4 fetch(ivec2 p)", "shared vec4 cache[64];", "void main_hlsl(",
                 "local_size_x = 8"):
        assert name in text
    reflected = json.loads(bindings.read_text())
    assert reflected["numthreads"] == [8, 8, 1]
    assert [b["name"] for b in reflected["storage_buffers"]] == ["Weights", "Counter"]
    assert reflected["images"][0]["format"] == "rgba32f"


REFUSALS = {
    "RWTexture2D<float3> Bad : register(u0);\n[numthreads(1, 1, 1)]\n"
    "void main(uint3 id : SV_DispatchThreadID) { Bad[id.xy] = 1.0f; }":
        (1, "no GLSL image format holds 'float3'"),
    "StructuredBuffer<float3> Bad : register(t0);\nRWStructuredBuffer<float3> O : register(u0);"
    "\n[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { O[0] = Bad[id.x]; }":
        (1, "16-byte stride in std430 but 12 bytes in D3D"),
    "struct S { float3 a; float2 b; };\nRWStructuredBuffer<S> Bad : register(u0);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { Bad[id.x].b = 0; }":
        (2, "element.b ('float2') is at byte 16 in std430 but at byte 12 in D3D"),
    "RWTexture2D<float> I : register(u0);\nRWStructuredBuffer<float> O : register(u1);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) "
    "{ O[0] = (I[id.xy] = 1.0f); }":
        (4, "an image store used as a value"),
}


@pytest.mark.parametrize("source", list(REFUSALS))
def test_untranslatable_constructs_are_located_errors(source, tmp_path):
    line, message = REFUSALS[source]
    path = tmp_path / "bad.hlsl"
    path.write_text(source)
    run = _cli("--stage", "cs", "--entry", "main", "-o", str(tmp_path / "out.comp"), str(path))
    assert run.returncode == 1, run.stderr
    assert f"bad.hlsl:{line}:" in run.stderr and message in run.stderr, run.stderr
    assert "^" in run.stderr and not (tmp_path / "out.comp").exists()


def test_missing_entry_and_untranslated_stage_are_input_errors(tmp_path):
    path = FIXTURES / "blur.cs.hlsl"
    run = _cli("--stage", "cs", "--entry", "nothere", "-o", str(tmp_path / "o"), str(path))
    assert run.returncode == 1 and "no function 'nothere'" in run.stderr
    run = _cli("--stage", "hs", "--entry", "main", "-o", str(tmp_path / "o"), str(path))
    assert run.returncode == 1 and "hull shaders are not translated yet" in run.stderr
    run = _cli("--stage", "xs", "--entry", "main", "-o", str(tmp_path / "o"), str(path))
    assert run.returncode == 2


def test_realistic_pixel_shader_draws_like_spirv_cross():
    from shadergen.render.crosscheck import crosscheck_pixel

    rows, _ = crosscheck_pixel(FIXTURES / "ssao_like.ps.hlsl", "main")
    _assert_equal(rows)
    assert {r.resource for r in rows} >= {"SV_Target0", "SV_Target1"}


def test_realistic_vertex_shader_runs_like_spirv_cross():
    from shadergen.render.crosscheck import crosscheck_vertex

    rows, _ = crosscheck_vertex(FIXTURES / "skin.vs.hlsl", "main")
    _assert_equal(rows)
    assert [r.kind for r in rows].count("integer") == 1 and len(rows) == 5


def test_crosscheck_cli_takes_plain_hlsl():
    run = subprocess.run([sys.executable, "-m", "shadergen", "crosscheck", "--stage", "cs",
                          "--entry", "histogram", str(FIXTURES / "histogram.cs.hlsl")],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Histogram" in run.stdout and "0 differ" in run.stdout
    run = subprocess.run([sys.executable, "-m", "shadergen", "crosscheck", "--stage", "cs",
                          str(FIXTURES / "histogram.cs.hlsl")],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 2


def test_matrix_elements_float_indices_and_default_arguments(tmp_path):
    path = tmp_path / "rule.hlsl"
    path.write_text(_program("float4x4 m = M; m._11 = In[id.x].x; float f = id.x % 4;\n"
                             "    float4 v = In[id.x]; v[f] = m._44;\n"
                             "    Out[id.x] = v + In[id.x].x * m._m32 + twice(m._12);")
                    .replace("[numthreads", "float twice(float x, float s = 2.0f) "
                             "{ return x * s; }\n[numthreads"))
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)


def test_multi_element_matrix_swizzle_reads_hlsl_elements(tmp_path):
    """glslang crashes on these (so no oracle): the reference is the cbuffer's values."""
    import numpy as np

    from shadergen.build.translate import translate
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(_program("Out[id.x] = M._m01_m10_m32_m23 + M._14_41_22_33.wzyx;"))
    translation = translate(path, "cs", "main")
    resources = seeded_resources(translation.bindings)
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    m = resources.constants["M"]
    expected = np.array([m[0, 1], m[1, 0], m[3, 2], m[2, 3]]) + \
        np.array([m[0, 3], m[3, 0], m[1, 1], m[2, 2]])[::-1]
    got = written["Out"].view(np.float32).reshape(-1, 4)[:64]
    np.testing.assert_allclose(got, np.tile(expected, (64, 1)), rtol=1e-6)
