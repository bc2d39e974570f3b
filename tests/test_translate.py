"""`shadergen translate` for plain HLSL: each translation rule run both ways, and refusals.

Every rule is a small compute shader: shadergen's GLSL and SPIRV-Cross's GLSL of the
same HLSL (glslang → SPIR-V → SPIRV-Cross) are dispatched on the same seeded
resources, and every written image and buffer must agree -- floats within 1e-5,
integers exactly.  Constructs GLSL cannot express must be located errors.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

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
    # each thread reads and writes its own texel (a transposed read raced other groups'
    # writes); the id.x term still tells a swapped coordinate
    "image load and store": "Image[id.xy] = Image[id.xy].yx * 2.0f + float2(id.x, -1);",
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
        "if (id.y != 0) return;  // the harness dispatches rows too: one writer each\n"
        "    Particle p = Particles[id.x]; p.position += p.mass * offset;\n"
        "    Particles[id.x] = p; Particles[id.x].mass *= scale;",
    "matrices from a cbuffer": "Out[id.x] = mul(M, In[id.x]) + mul(In[id.x], M).wzyx;",
    "integer cbuffer members and switch":
        "int4 v = ik;\n"
        "    switch (id.x % 3) { case 0: v += 1; break; case 1: v *= 2; break;"
        " default: v = -v; break; }\n    IOut[id.x] = v;",
    "matrix and vector<T, N> type names":
        "matrix m = M; vector<float, 3> v = In[id.x].xyz; vector w = In[id.x + 1];\n"
        "    matrix<float, 2, 4> n = { w, w.wzyx };\n"
        "    Out[id.x] = mul(m, float4(v, 1)) + n[1] + mul(n, float4(1, 2, 3, 4)).xyxy;",
    ".mips[level][coord]":
        "Out[id.x] = Tex.mips[0][uint2(id.x % 16, id.x / 16)] +"
        " Volume.mips[0][uint3(id.x % 16, 3, id.x % 4)];",
    "bit casts between float, int and uint (asint of a uint, asuint of an int: the same bits)":
        "int i = asint(In[id.x].x); uint u = asuint(i); int3 k = asint(uint3(id.x, u, 7u));\n"
        "    IOut[id.x] = int4(k.xy, asint(asuint(-i)), asint(asint(5)));\n"
        "    Out[id.x] = float4(asfloat(u), asfloat(asuint(In[id.x].y)), asfloat(In[id.x].z), 1);",
    "texture reads with texel offsets":
        "float2 uv = (float2(id.x % 8, id.x / 8) + 0.5f) / 8.0f;\n"
        "    Out[id.x] = Tex.SampleLevel(pointClamp, uv, 0, int2(1, -1)) +"
        " Tex.SampleGrad(pointClamp, uv, float2(0.01f, 0), float2(0, 0.01f), int2(-1, 0)) +"
        " Tex.Load(int3(id.x % 8, 3, 0), int2(2, 1));",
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


def _dispatched(tmp_path, body: str):
    """`body` as `_program`'s compute shader, translated and dispatched once on seeded
    resources, for rules whose reference is numpy: (translation, resources, written)."""
    from shadergen.build.translate import translate
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(_program(body))
    translation = translate(path, "cs", "main")
    resources = seeded_resources(translation.bindings)
    return translation, resources, dispatch(translation.text, translation.bindings,
                                            resources, (1, 1, 1))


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


def test_structured_buffers_std430_cannot_hold_are_repacked_as_words(tmp_path):
    """D3D packs structured-buffer elements tightly (`float3` then `float2`: 20 bytes);
    std430 cannot, so they are words read and written at D3D's offsets.  glslang lays
    them out as std430 (so SPIRV-Cross's GLSL reads other bytes): the reference is numpy
    on the D3D layout."""
    import numpy as np

    from shadergen.build.translate import translate
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(
        "struct P { float3 pos; float2 uv; };\nstruct Q { float3 v; uint n; int2 k; };\n"
        "struct R { float3x3 m; row_major float2x3 n; };\n"
        "StructuredBuffer<R> Frames : register(t1);\n"
        "RWStructuredBuffer<float2> Moved : register(u2);\n"
        "StructuredBuffer<P> In : register(t0);\nRWStructuredBuffer<float3> Out : register(u0);\n"
        "RWStructuredBuffer<Q> State : register(u1);\n"
        "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    Out[id.x] = In[id.x].pos + In.Load(id.x).uv.xyx;\n"
        "    Q q = State[id.x]; q.v *= 2.0f; q.n += 3u; q.k.y = -q.k.x;\n"
        "    uint count, stride; State.GetDimensions(count, stride);\n"
        "    q.k.x = count + stride; State[id.x] = q;\n"
        "    R r = Frames[id.x]; Moved[id.x] = mul(r.n, mul(r.m, In[id.x].pos));\n}\n")
    translation = translate(path, "cs", "main")
    resources = seeded_resources(translation.bindings)
    rng = np.random.default_rng(3)
    p = rng.uniform(-1, 1, (1024, 5)).astype(np.float32)
    resources.buffers["In"] = p.view(np.uint32).ravel()
    q = np.zeros((1024, 6), np.uint32)
    q[:, :3] = rng.uniform(-1, 1, (1024, 3)).astype(np.float32).view(np.uint32)
    q[:, 3:] = rng.integers(0, 100, (1024, 3))
    resources.buffers["State"] = q.ravel().copy()
    frames = rng.uniform(-1, 1, (1024, 15)).astype(np.float32)
    resources.buffers["Frames"] = frames.view(np.uint32).ravel()
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    out = written["Out"].view(np.float32).reshape(-1, 3)[:64]
    np.testing.assert_array_equal(out, p[:64, :3] + p[:64, [3, 4, 3]])
    state = written["State"].reshape(-1, 6)
    np.testing.assert_array_equal(state[:64, :3].view(np.float32),
                                  q[:64, :3].view(np.float32) * 2)
    np.testing.assert_array_equal(state[:64, 3], q[:64, 3] + 3)
    np.testing.assert_array_equal(state[:64, 4], len(q) + 24)
    np.testing.assert_array_equal(state[:64, 5].view(np.int32), -q[:64, 4].view(np.int32))
    np.testing.assert_array_equal(state[64:], q[64:])
    m = frames[:64, :9].reshape(64, 3, 3).transpose(0, 2, 1)  # column_major: columns stored
    n = frames[:64, 9:].reshape(64, 2, 3)  # row_major: rows stored
    moved = np.einsum("kij,kj->ki", n, np.einsum("kij,kj->ki", m, p[:64, :3]))
    np.testing.assert_allclose(written["Moved"].view(np.float32).reshape(-1, 2)[:64], moved,
                               rtol=1e-5, atol=TOLERANCE)


def test_repacked_buffers_run_both_ways_in_each_layout(tmp_path):
    """The oracle reads glslang's std430 layout of a repacked element: the harness gives it
    the same elements in that layout (`bindings`' `std430` word map) and reads them back
    into D3D's, so reads, whole-element stores and field stores are cross-checked."""
    path = tmp_path / "rule.hlsl"
    path.write_text(
        "struct P { float3 pos; float2 uv; };\nstruct Q { float3 v; uint n; int2 k[2]; };\n"
        "StructuredBuffer<P> In : register(t0);\nRWStructuredBuffer<Q> State : register(u1);\n"
        "RWStructuredBuffer<float3> Out : register(u0);\n"
        "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    if (id.y != 0) return;  // one writer per element\n"
        "    P p = In[id.x];\n    Out[id.x] = p.pos + In.Load(id.x + 1).uv.xyx;\n"
        "    Q q = State[id.x]; q.v *= 2.0f; q.k[1].y = -q.k[0].x; State[id.x] = q;\n"
        "    State[id.x + 64].n = id.x * 3; State[id.x + 64].v.zx = p.uv;\n}\n")
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)
    assert {r.resource for r in rows} == {"Out", "State"}


def test_a_repacked_matrix_is_not_cross_checked(tmp_path, capsys):
    from shadergen.cli.main import main

    path = tmp_path / "rule.hlsl"
    path.write_text("struct R { float3x3 m; float w; };\nRWStructuredBuffer<R> Frames : "
                    "register(u0);\n[numthreads(8, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID) { Frames[id.x].w = 2; }\n")
    assert main(["crosscheck", "--stage", "cs", "--entry", "main", str(path)]) == 1
    assert "the harness does not work out for matrices" in capsys.readouterr().err


def test_fields_of_repacked_elements_are_stored_on_their_own(tmp_path):
    """`B[i].f = v` of a repacked buffer writes only the field's words (the other fields
    may be another thread's to write: SaschaWillems' order-independent transparency
    shader writes a node's fields one by one); numpy on the D3D layout is the reference,
    as above; a swizzle of a vector field writes its components.  Words: c 0-2, d 3,
    e.a 4-5, e.b 6, m 7-10 (row_major), n 11."""
    import numpy as np

    from shadergen.build.translate import translate
    from shadergen.render.core.compute import dispatch, seeded_resources

    path = tmp_path / "rule.hlsl"
    path.write_text(
        "struct Inner { float2 a; float b; };\n"
        "struct P { float3 c; float d; Inner e; row_major float2x2 m; uint n; };\n"
        "RWStructuredBuffer<P> State : register(u0);\nStructuredBuffer<float4> In : register(t0);\n"
        "RWStructuredBuffer<float3> Out : register(u1);\n"
        "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    float4 v = In[id.x];\n    State[id.x].d = v.x;\n    State[id.x].e.b = v.y;\n"
        "    Inner inner = { v.zw, v.x * 2 };\n    State[id.x + 64].e = inner;\n"
        "    State[id.x].m = float2x2(v);\n    State[id.x].n = id.x * 3;\n"
        "    State[id.x].c.zx = v.yw;\n    State[id.x].e.a.g = v.z;\n    Out[id.x].zx = v.xy;\n}\n")
    translation = translate(path, "cs", "main")
    assert "State_store_e_b(uint(id.x), v.y);" in translation.text
    assert "State_store_c_zx(uint(id.x), v.yw);" in translation.text
    resources = seeded_resources(translation.bindings)
    rng = np.random.default_rng(5)
    v = rng.uniform(-1, 1, (1024, 4)).astype(np.float32)
    resources.buffers["In"] = v.view(np.uint32).ravel()
    state = rng.integers(0, 2**32, (1024, 12), dtype=np.uint32)
    resources.buffers["State"] = state.ravel().copy()
    out = rng.uniform(-1, 1, (1024, 3)).astype(np.float32)
    resources.buffers["Out"] = out.view(np.uint32).ravel().copy()
    written = dispatch(translation.text, translation.bindings, resources, (1, 1, 1))
    out[:64, 2], out[:64, 0] = v[:64, 0], v[:64, 1]  # float3 elements: 12 bytes, repacked
    np.testing.assert_array_equal(written["Out"].view(np.float32).reshape(-1, 3), out)
    expected = state.copy()
    floats = expected.view(np.float32)
    floats[:64, 3], floats[:64, 6] = v[:64, 0], v[:64, 1]
    floats[64:128, 4:6], floats[64:128, 6] = v[:64, 2:], v[:64, 0] * 2
    floats[:64, 7:11] = v[:64]  # rows (x, y), (z, w), stored row by row
    expected[:64, 11] = np.arange(64) * 3
    floats[:64, 2], floats[:64, 0], floats[:64, 5] = v[:64, 1], v[:64, 3], v[:64, 2]
    np.testing.assert_array_equal(written["State"].reshape(-1, 12), expected)


def test_doubles_split_into_and_joined_from_words(tmp_path):
    """`asuint(d, lo, hi)` and `asdouble(lo, hi)` (scalar and vector): GLSL's
    unpackDouble2x32 / packDouble2x32.  glslang 13.1's HLSL front end has no
    `asuint(double, out uint, out uint)`, so the reference is numpy."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path,
        "double d = In[id.x].x * 3.0; uint lo, hi; asuint(d, lo, hi);\n"
        "    uint2 l2 = uint2(lo, hi ^ 0x80000000u), h2 = uint2(hi, hi);\n"
        "    IOut[id.x] = int4(lo, hi, asdouble(lo, hi) == d ? 1 : 0, 0);\n"
        "    Out[id.x] = float4(asdouble(l2, h2), asdouble(lo, hi ^ 0x80000000u), 0);")
    assert "shadergen_asuint(d, lo, hi);" in translation.text
    x = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)[:, 0]
    d = (x * np.float32(3)).astype(np.float64)  # a float product, then widened
    words = d.view(np.uint32).reshape(64, 2)  # little-endian: the low word first
    ints = written["IOut"].view(np.uint32)[:256].reshape(64, 4)
    np.testing.assert_array_equal(ints[:, :2], words)
    np.testing.assert_array_equal(ints[:, 2], 1)
    floats = written["Out"].view(np.float32)[:256].reshape(64, 4)
    second = np.column_stack([words[:, 1] ^ 0x80000000, words[:, 1]]).copy().view(np.float64)
    np.testing.assert_array_equal(floats[:, 0], d.astype(np.float32))
    np.testing.assert_array_equal(floats[:, 1], second[:, 0].astype(np.float32))
    np.testing.assert_array_equal(floats[:, 2], (-d).astype(np.float32))  # the sign bit


def test_a_loop_index_updated_after_its_use_is_read_before_the_update(tmp_path):
    """`sum += w[n] * In[index].x; index = ...` in a loop (D3D12LinkedGpus' PostPS.hlsl):
    Debian's SPIRV-Cross prints the loop's phi update of `index` before the read (glslang's
    SPIR-V reads the old value), so the oracle is wrong here and numpy is the reference."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path,
        "float weights[4] = { 0.8f, 0.25f, 0.15f, 0.075f }; float sum = 0;\n"
        "    uint index = id.x + 1;\n"
        "    for (uint n = 0; n < 4; n++)\n    {\n"
        "        sum += weights[n] * In[index].x;\n"
        "        index = (index == 0) ? 63 : index - 1;\n    }\n"
        "    Out[id.x] = sum;")
    x = resources.buffers["In"].view(np.float32).reshape(-1, 4)[:, 0]
    expected = np.zeros(64, np.float32)
    for i in range(64):
        index = i + 1
        for weight in (0.8, 0.25, 0.15, 0.075):
            expected[i] += np.float32(weight) * x[index]
            index = 63 if index == 0 else index - 1
    got = written["Out"].view(np.float32)[:256].reshape(64, 4)[:, 0]
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-6)


def test_bitwise_operators_on_bools_evaluate_both_sides(tmp_path):
    """HLSL's `&`, `|`, `^` (and `&=`, `|=`) on bools; glslang 13.1 makes invalid SPIR-V of
    them (OpBitwiseAnd on bool), so the reference is numpy."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path,
        "bool a = In[id.x].x > 0.5f; bool b = In[id.x].y > 0.25f; bool2 c = In[id.x].zw > 0.5f;\n"
        "    bool d = a | b; d &= a | !b; bool2 e = c & bool2(a, b); e |= c ^ bool2(b, d);\n"
        "    IOut[id.x] = int4(d, a ^ b, e);")
    values = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)
    a, b, c = values[:, 0] > 0.5, values[:, 1] > 0.25, values[:, 2:] > 0.5
    d = (a | b) & (a | ~b)
    e = (c & np.stack([a, b], 1)) | (c ^ np.stack([b, d], 1))
    expected = np.column_stack([d, a ^ b, e]).astype(np.int32)
    np.testing.assert_array_equal(written["IOut"].view(np.int32)[:256].reshape(64, 4), expected)


def test_scalar_to_matrix_splats_and_component_wise_matrix_products(tmp_path):
    """HLSL splats a scalar over every matrix element (GLSL's mat4(s) is diagonal) and
    `m *= n` is component-wise; glslang 13.1 multiplies the matrices and casts
    `(float4x4)1` to infinities, so the reference is numpy."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path, "float4x4 m = 0.5f; float4x4 n = (float4x4)In[id.x].x; m *= n; m *= 2.0f;\n"
        "    m += (float4x4)1; m -= 0.25f; Out[id.x] = mul(m, In[id.x]) + m[1];")
    values = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)
    element = 0.5 * values[:, 0] * 2.0 + 1.0 - 0.25  # every element of m, per thread
    expected = np.repeat(element[:, None] * values.sum(1, keepdims=True) + element[:, None],
                         4, axis=1)
    np.testing.assert_allclose(written["Out"].view(np.float32)[:256].reshape(64, 4),
                               expected, rtol=1e-6, atol=TOLERANCE)


def test_integer_remainder_truncates_like_hlsl(tmp_path):
    """HLSL's int % truncates; GLSL leaves negative operands undefined, and SPIRV-Cross's
    plain `%` gives other values on llvmpipe, so the reference here is numpy's fmod."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path, "int4 a = (int4)(In[id.x] * 8.0f);\n"
        "    IOut[id.x] = a % 3 + (-a) % int4(5, -5, 7, -7);")
    a = np.trunc(resources.buffers["In"].view(np.float32)[:256] * 8).astype(np.int64)
    divisors = np.tile([5, -5, 7, -7], 64)
    expected = np.fmod(a, 3) + np.fmod(-a, divisors)
    np.testing.assert_array_equal(written["IOut"].view(np.int32)[:256], expected)


def test_arithmetic_on_bools_computes_in_int(tmp_path):
    """HLSL's usual conversions make `true + true` 2 and `true << true` 2 (GLSL has no
    arithmetic on bool: it did not compile); numpy is the reference."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path, "bool4 p = In[id.x] > 0.0f; bool q = In[id.x].x > 0.5f;\n"
        "    IOut[id.x] = (p + p) * 3 - q + (q << (int4)p) + (bool4)(p * q);")
    values = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)
    p = (values > 0).astype(np.int64)
    q = (values[:, :1] > 0.5).astype(np.int64)
    expected = (p + p) * 3 - q + (q << p) + ((p * q) != 0)
    np.testing.assert_array_equal(written["IOut"].view(np.int32)[:256].reshape(64, 4), expected)


def test_integer_dot_products_stay_integer(tmp_path):
    """`dot` (and `mul` of two vectors) of ints is an int in HLSL; GLSL's dot takes floats
    only (it did not compile: glslang's hlsl.int.dot.frag). Products past 2^24 tell an
    integer sum from a float one; numpy is the reference."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path, "int4 a = (int4)(In[id.x] * 5000.0f) + 4097; uint2 u = (uint2)abs(a.xy);\n"
        "    IOut[id.x] = int4(dot(a, a.wzyx), mul(a.xyz, a.yzx), dot(u, u), dot(a.x, a.y));")
    assert "shadergen_idot(" in translation.text
    values = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)
    a = np.trunc(values * 5000).astype(np.int64) + 4097
    u = np.abs(a[:, :2])
    expected = np.stack([(a * a[:, ::-1]).sum(1), (a[:, :3] * a[:, [1, 2, 0]]).sum(1),
                         (u * u).sum(1), a[:, 0] * a[:, 1]], 1)
    wrapped = ((expected + 2**31) % 2**32 - 2**31).astype(np.int32)  # 32-bit arithmetic
    np.testing.assert_array_equal(written["IOut"].view(np.int32)[:256].reshape(64, 4), wrapped)


def test_a_static_const_global_set_from_a_cbuffer_is_a_plain_global(tmp_path):
    """GLSL's global consts need constant expressions (glslang refused
    hlsl.global-const-init.frag's `static const float4 bar = foo;`); a global that reads a
    cbuffer, or such a global, is printed without const, and runs as SPIRV-Cross's does."""
    from shadergen.build.translate import translate

    path = tmp_path / "rule.hlsl"
    path.write_text(PREAMBLE + "static const float4 scaled = k * 2.0f + offset.xyzx;\n"
                    "static const float4 twice = scaled * 2.0f;\n"
                    "static const float4 halves = float4(1, 2, 3, 4) * 0.5f;\n"
                    "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = scaled + twice + halves * In[id.x]; }\n")
    text = translate(path, "cs", "main").text
    assert "\nvec4 scaled = " in text and "\nvec4 twice = " in text
    assert "const vec4 halves = " in text
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)


def test_ldexp_takes_a_float_exponent(tmp_path):
    """HLSL's ldexp(x, e) is x * 2^e with a float e (GLSL's ldexp takes an int: glslang
    refused the call in hlsl.intrinsics.vert); numpy is the reference."""
    import numpy as np

    translation, resources, written = _dispatched(
        tmp_path, "Out[id.x] = ldexp(In[id.x], float4(1, -2, 3, 0.5f));")
    values = resources.buffers["In"].view(np.float32)[:256].reshape(64, 4)
    np.testing.assert_allclose(written["Out"].view(np.float32)[:256].reshape(64, 4),
                               values * 2.0 ** np.array([1, -2, 3, 0.5]), rtol=1e-6)


@dataclass
class _Run:
    returncode: int
    stdout: str
    stderr: str


def _shadergen(capsys, *args: str) -> _Run:
    """The command line in-process (a subprocess costs a second of imports each)."""
    from shadergen.cli.main import main

    capsys.readouterr()
    try:
        code = main(list(args))
    except SystemExit as error:  # argparse's usage errors
        code = int(error.code or 0)
    captured = capsys.readouterr()
    return _Run(code, captured.out, captured.err)


def _cli(capsys, *args: str) -> _Run:
    return _shadergen(capsys, "translate", *args)


def test_hlsl_target_is_pruned_and_self_contained(tmp_path, capsys):
    out = tmp_path / "blur.hlsl"
    run = _cli(capsys, "--stage", "cs", "--entry", "main", "--target", "hlsl", "-o", str(out),
               str(FIXTURES / "blur.cs.hlsl"))
    assert run.returncode == 0, run.stderr
    text = out.read_text()
    assert "unused" not in text and "fetch" in text
    assert "packoffset(c0.z)" in text and "register(u1)" in text


def test_spirv_target_writes_validated_spirv(tmp_path, capsys):
    out = tmp_path / "blur.spv"
    run = _cli(capsys, "--stage", "cs", "--entry", "main", "--target", "spirv", "-o", str(out),
               str(FIXTURES / "blur.cs.hlsl"))
    assert run.returncode == 0, run.stderr
    assert out.read_bytes()[:4] == bytes.fromhex("03022307")


def test_glsl_target_keeps_names_and_writes_bindings(tmp_path, capsys):
    out, bindings = tmp_path / "blur.comp", tmp_path / "blur.json"
    run = _cli(capsys, "--stage", "cs", "--entry", "main", "-o", str(out), "--bindings",
               str(bindings), str(FIXTURES / "blur.cs.hlsl"))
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
    "RWTexture2D<int3> Bad : register(u0);\n[numthreads(1, 1, 1)]\n"
    "void main(uint3 id : SV_DispatchThreadID) { Bad[id.xy] = 1; }":
        (1, "no GLSL image format holds 'int3'"),
    "StructuredBuffer<double3> Bad : register(t0);\nRWStructuredBuffer<float3> O : register(u0);"
    "\n[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { O[0] = Bad[id.x]; }":
        (1, "cannot be repacked as words: 'double3' (64-bit components)"),
    "struct S { float3 a; float2 b; };\nRWStructuredBuffer<S> Bad : register(u0);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { Bad[id.x].b.x++; }":
        (4, "a write to 'Bad' other than storing a whole element or a field of one"),
    "struct S { float3 a; float2 b[2]; };\nRWStructuredBuffer<S> Bad : register(u0);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { Bad[id.x].b[1] = 0; }":
        (4, "a write to 'Bad' other than storing a whole element or a field of one"),
    "struct S { float3 a; float2 b; };\nRWStructuredBuffer<S> Bad : register(u0);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) { Bad[id.x].b += 1; }":
        (4, "a write to 'Bad' other than storing a whole element or a field of one"),
    "Texture2D T : register(t0);\nSamplerState S : register(s0);\n"
    "RWStructuredBuffer<float4> O : register(u0);\n[numthreads(1, 1, 1)]\n"
    "void main(uint3 id : SV_DispatchThreadID)\n"
    "{ for (int x = 0; x < 2; ++x) { O[x] = T.SampleLevel(S, 0.5f, 0, int2(x, 0)); break; } }":
        (6, "a 'SampleLevel' offset that is not a constant expression"),
    "RWTexture2D<float> I : register(u0);\nRWStructuredBuffer<float> O : register(u1);\n"
    "[numthreads(1, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID) "
    "{ O[0] = (I[id.xy] = 1.0f); }":
        (4, "an image store used as a value"),
}


@pytest.mark.parametrize("source", list(REFUSALS))
def test_untranslatable_constructs_are_located_errors(source, tmp_path, capsys):
    line, message = REFUSALS[source]
    path = tmp_path / "bad.hlsl"
    path.write_text(source)
    run = _cli(capsys, "--stage", "cs", "--entry", "main", "-o", str(tmp_path / "out.comp"),
               str(path))
    assert run.returncode == 1, run.stderr
    assert f"bad.hlsl:{line}:" in run.stderr and message in run.stderr, run.stderr
    assert "^" in run.stderr and not (tmp_path / "out.comp").exists()


def test_missing_entry_and_untranslated_stage_are_input_errors(tmp_path, capsys):
    path = FIXTURES / "blur.cs.hlsl"
    run = _cli(capsys, "--stage", "cs", "--entry", "nothere", "-o", str(tmp_path / "o"), str(path))
    assert run.returncode == 1 and "no function 'nothere'" in run.stderr
    run = _cli(capsys, "--stage", "hs", "--entry", "main", "-o", str(tmp_path / "o"), str(path))
    assert run.returncode == 1 and "a hull shader without [patchconstantfunc]" in run.stderr
    run = _cli(capsys, "--stage", "xs", "--entry", "main", "-o", str(tmp_path / "o"), str(path))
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


def test_crosscheck_cli_takes_plain_hlsl(capsys):
    run = _shadergen(capsys, "crosscheck", "--stage", "cs", "--entry", "histogram",
                     str(FIXTURES / "histogram.cs.hlsl"))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Histogram" in run.stdout and "0 differ" in run.stdout
    run = _shadergen(capsys, "crosscheck", "--stage", "cs", str(FIXTURES / "histogram.cs.hlsl"))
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

    translation, resources, written = _dispatched(
        tmp_path, "Out[id.x] = M._m01_m10_m32_m23 + M._14_41_22_33.wzyx;")
    m = resources.constants["M"]
    expected = np.array([m[0, 1], m[1, 0], m[3, 2], m[2, 3]]) + \
        np.array([m[0, 3], m[3, 0], m[1, 1], m[2, 2]])[::-1]
    got = written["Out"].view(np.float32).reshape(-1, 4)[:64]
    np.testing.assert_allclose(got, np.tile(expected, (64, 1)), rtol=1e-6)


def test_cbuffer_structs_and_arrays_of_structs(tmp_path):
    path = tmp_path / "rule.hlsl"
    path.write_text(
        "struct Light { float3 position; float range; float2 cone; float4 color[2]; };\n"
        "struct Scene { float4x4 view; Light key; float exposure; };\n"
        "cbuffer Lights : register(b0) { float pad; Light lights[3]; Scene scene; int count; };\n"
        "StructuredBuffer<float4> In : register(t0);\n"
        "RWStructuredBuffer<float4> Out : register(u0);\n"
        "float4 shade(Light l, float4 p) { return l.color[1] * l.range + p * l.cone.y; }\n"
        "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    float4 p = In[id.x];\n"
        "    Light l = lights[id.x % 3];\n"
        "    Out[id.x] = shade(l, p) + lights[1].color[id.x % 2] * scene.key.cone.x +\n"
        "        mul(scene.view, p) * scene.exposure + float4(scene.key.position, count) +\n"
        "        pad;\n}\n")
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)


@pytest.mark.parametrize("fixture, entry", [("sprites.gs.hlsl", "main"),
                                            ("edges.gs.hlsl", "edges")])
def test_geometry_shaders_emit_like_spirv_cross(fixture, entry):
    from shadergen.build.translate import translate
    from shadergen.render.crosscheck import crosscheck_geometry

    rows, _ = crosscheck_geometry(FIXTURES / fixture, entry)
    _assert_equal(rows)
    assert [r.kind for r in rows].count("integer") == 1
    text = translate(FIXTURES / fixture, "gs", entry).text
    assert "EmitVertex();" in text and "EndPrimitive();" in text
    assert "max_vertices = " in text


@pytest.mark.parametrize("stage, entry", [("hs", "hull"), ("ds", "domain")])
def test_hull_and_domain_shaders_tessellate_like_spirv_cross(stage, entry):
    from shadergen.build.translate import translate
    from shadergen.render.crosscheck import crosscheck_tessellation

    rows, _ = crosscheck_tessellation(FIXTURES / "displace.tess.hlsl", stage, entry)
    _assert_equal(rows)
    assert {r.resource for r in rows} == {"depth", "target0", "target1"}
    text = translate(FIXTURES / "displace.tess.hlsl", stage, entry).text
    expected = "layout(vertices = 3) out;" if stage == "hs" else \
        "layout(triangles, equal_spacing, ccw) in;"
    assert expected in text


def test_tessellation_draws_something():
    from shadergen.build.translate import translate
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import capture_ps_hlsl, driver_hlsl, run_tessellation
    from shadergen.render.crosscheck import _translated

    path = FIXTURES / "displace.tess.hlsl"
    hs, _ = _translated(path, "hs", "hull", (), None)
    ds, _ = _translated(path, "ds", "domain", (), None)
    vs = translate(driver_hlsl(hs.bindings), "vs", "main")
    ps = translate(capture_ps_hlsl(ds.bindings), "ps", "main")
    images = run_tessellation(vs.text, hs.text, ds.text, ps.text, hs.bindings, ds.bindings,
                              seeded_resources(hs.bindings), 3)
    assert (images["depth"] < 1.0).mean() > 0.2
    assert (images["target0"] != 0).any(axis=-1).mean() > 0.2


def test_global_constants_are_the_globals_cbuffer(tmp_path):
    path = tmp_path / "rule.hlsl"
    path.write_text("float4 tint;\nfloat3x3 basis;\nint steps;\nstatic float half_ = 0.5f;\n"
                    "StructuredBuffer<float4> In : register(t0);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n"
                    "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
                    "    Out[id.x] = In[id.x] * tint * half_ + "
                    "float4(mul(basis, In[id.x].xyz), steps);\n}\n")
    from shadergen.build.translate import translate

    translation = translate(path, "cs", "main")
    assert translation.bindings["constant_buffers"][0]["name"] == "$Globals"
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)


def test_clip_distances_and_constant_attribute_arguments(tmp_path):
    from shadergen.build.translate import translate

    path = tmp_path / "clip.hlsl"
    path.write_text(
        "static const uint GROUP = 8;\n#define TILE (GROUP * 2)\nfloat4 clipPlane;\n"
        "struct V { float4 pos : SV_Position; float clip : SV_ClipDistance0; };\n"
        "V vs(float3 p : POSITION) { V o; o.pos = float4(p, 1); "
        "o.clip = dot(o.pos, clipPlane); return o; }\n"
        "RWStructuredBuffer<float> Out : register(u0);\n"
        "[numthreads(TILE, GROUP / 2, 1)]\n"
        "void cs(uint3 id : SV_DispatchThreadID) { Out[id.x] = degrees(1.0f); }\n")
    assert "gl_ClipDistance[0] = result.clip;" in translate(path, "vs", "vs").text
    compute = translate(path, "cs", "cs")
    assert compute.bindings["numthreads"] == [16, 4, 1]
    rows, _ = crosscheck_compute(path, "cs")
    _assert_equal(rows)


def test_constructor_statements_stay_expressions_in_pruned_hlsl():
    """glslang's HLSL parser reads `int(3);` as a declaration; `(int(3));` compiles."""
    from shadergen.frontend.parse import parse
    from shadergen.frontend.printer import print_hlsl

    unit = parse("float4 main() : SV_Target { (int(3)); (int(3) + 1); return 1; }")
    text = print_hlsl(unit)
    assert "    (int(3));" in text and "    (int(3) + 1);" in text


def test_vulkan_locations_place_inputs(tmp_path):
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "swap.ps.hlsl"
    path.write_text("struct In { [[vk::location(1)]] float2 a : TEXCOORD0;\n"
                    "            [[vk::location(0)]] float3 b : TEXCOORD1; };\n"
                    "float4 main(In i) : SV_Target { return float4(i.a * 2.0f, i.b.x, 1); }\n")
    rows, _ = crosscheck_pixel(path, "main")
    _assert_equal(rows)


def test_nested_output_structs_and_legacy_color_targets(tmp_path):
    from shadergen.render.crosscheck import crosscheck_pixel

    path = tmp_path / "nested.ps.hlsl"
    path.write_text("struct Inner { float4 shade : COLOR1; };\n"
                    "struct Out { float4 color : COLOR0; Inner inner; };\n"
                    "Out main(float2 uv : TEXCOORD0) { Out o; o.color = uv.xyxy;\n"
                    "    o.inner.shade = float4(uv * uv, 0, 1); return o; }\n")
    rows, _ = crosscheck_pixel(path, "main")
    _assert_equal(rows)
    assert {r.resource for r in rows} == {"COLOR0", "COLOR1", "depth"}


def test_typedefs_half_packing_and_three_component_images(tmp_path):
    path = tmp_path / "rule.hlsl"
    path.write_text("typedef float3 color3;\ntypedef uint word;\n"
                    "StructuredBuffer<float4> In : register(t0);\n"
                    "RWStructuredBuffer<uint4> Packed : register(u0);\n"
                    "RWTexture2D<float3> Bloom : register(u1);\n"
                    "[numthreads(8, 8, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
                    "    color3 c = (color3)In[id.x + id.y * 8];\n"
                    "    word w = f32tof16(c.x) | (f32tof16(c.y) << 16);\n"
                    "    Packed[id.x + id.y * 8] = uint4(w, f32tof16(c.zz), "
                    "(uint)(f16tof32(w) * 1000.0f));\n"
                    "    Bloom[id.xy] = Bloom[id.xy] * 0.5f + c;\n}\n")
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)
    assert {r.resource for r in rows} == {"Packed", "Bloom"}


def test_array_fields_repeated_semantics_and_array_parameters(tmp_path):
    """An array-typed struct field is one variable per element (semantic index counting
    on, as glslang splits it), an array parameter one GLSL array; a repeated semantic gets
    its own variable; each takes the locations glslang gives it."""
    from shadergen.build.translate import translate
    from shadergen.render.crosscheck import crosscheck_pixel, crosscheck_vertex

    pixel = tmp_path / "taps.ps.hlsl"
    pixel.write_text(
        "struct In { float4 pos : SV_Position; float2 taps[3] : TAPS; float4 tint : COLOR; };\n"
        "float4 main(In i, float4 extra : COLOR, float2 pair[2] : PAIR) : SV_Target\n"
        "{\n    float2 s = i.taps[0] + i.taps[1] * 0.5f + i.taps[2] * 0.25f + pair[1] - pair[0];\n"
        "    return float4(s, i.tint.x + extra.y, i.tint.w * extra.z);\n}\n")
    rows, _ = crosscheck_pixel(pixel, "main")
    _assert_equal(rows)
    text = translate(pixel, "ps", "main").text
    assert "layout(location = 2) in vec2 in_TAPS2;" in text
    assert "layout(location = 4) in vec4 in_COLOR_2;" in text
    assert "layout(location = 5) in vec2 in_PAIR[2];" in text
    vertex = tmp_path / "rows.vs.hlsl"
    vertex.write_text(
        "struct V { float4 m[2] : ROW1; float4 pos : SV_Position; float3 b : B; };\n"
        "V main(float4 d : D, V v, float4 e : D)\n{\n    V o;\n"
        "    o.m[0] = v.m[1] * d + e; o.m[1] = v.m[0] - v.b.xyzx;\n"
        "    o.pos = v.pos * 0.5f + e; o.b = v.b * d.x;\n    return o;\n}\n")
    rows, _ = crosscheck_vertex(vertex, "main")
    _assert_equal(rows)
    assert len(rows) == 4  # the position and three outputs (m as ROW1 and ROW2)
    # a matrix takes a location per HLSL row (SPIRV-Cross's GLSL of glslang's SPIR-V places
    # these at 0, 4, 6 too; the harness feeds no matrix attributes, so this checks the text)
    matrices = tmp_path / "matrices.vs.hlsl"
    matrices.write_text("float4 main(float4x3 m : M, float2x4 n : N, float4 a : A) : SV_Position\n"
                        "{ return float4(mul(a, m), 1) + mul(n, a).xyxy; }\n")
    text = translate(matrices, "vs", "main").text
    for line in ("layout(location = 0) in mat4x3 in_M;", "layout(location = 4) in mat2x4 in_N;",
                 "layout(location = 6) in vec4 in_A;"):
        assert line in text


def test_empty_structs_and_streams_passed_to_functions(tmp_path):
    """GLSL has no empty struct (one placeholder member nothing reads); a stream passed on
    to a helper function is the stage's output there too."""
    from shadergen.render.crosscheck import crosscheck_geometry

    path = tmp_path / "sprite.gs.hlsl"
    path.write_text(
        "struct Empty {};\nstruct V { float4 pos : SV_Position; float2 uv : TEXCOORD0; };\n"
        "void corner(float2 at, inout TriangleStream<V> stream)\n"
        "{\n    V v; v.pos = float4(at, 0.5f, 1.0f); v.uv = at * 0.5f + 0.5f;\n"
        "    stream.Append(v);\n}\n"
        "[maxvertexcount(4)]\n"
        "void main(point Empty p[1], uint id : SV_PrimitiveID, inout TriangleStream<V> s)\n"
        "{\n    float2 c = float2(id % 4, id / 4) * 0.25f - 0.5f;\n"
        "    corner(c, s); corner(c + float2(0.1f, 0), s); corner(c + float2(0, 0.1f), s);\n"
        "    corner(c + 0.1f, s); s.RestartStrip();\n}\n")
    rows, _ = crosscheck_geometry(path, "main")
    _assert_equal(rows)


def test_patch_constant_out_parameters_are_patch_outputs(tmp_path):
    """A patch-constant `out` parameter writes its tessellation level (glslang 13.1's
    SPIR-V stores a float into gl_TessLevelInner here, which Mesa rejects: no oracle)."""
    from shadergen.build.translate import translate
    from shadergen.util.diagnostics import CompileError

    path = tmp_path / "pcf.hs.hlsl"
    path.write_text(
        "struct P { float4 pos : SV_Position; };\nstruct E { float edges[3] : SV_TessFactor; };\n"
        "E pcf(InputPatch<P, 3> ip, out float inside : SV_InsideTessFactor)\n"
        "{ E e; e.edges[0] = e.edges[1] = e.edges[2] = 2; inside = 3; return e; }\n"
        "[domain(\"tri\")] [partitioning(\"integer\")] [outputtopology(\"triangle_ccw\")]\n"
        "[outputcontrolpoints(3)] [patchconstantfunc(\"pcf\")]\n"
        "P main(InputPatch<P, 3> ip, uint i : SV_OutputControlPointID) { return ip[i]; }\n")
    text = translate(path, "hs", "main").text
    assert "gl_TessLevelInner[0] = pc_inside;" in text
    # a parameter GLSL has no input for is no error while nothing reads it
    unread = tmp_path / "unread.hs.hlsl"
    unread.write_text(path.read_text().replace(
        "out float inside : SV_InsideTessFactor)", "out float inside : SV_InsideTessFactor,\n"
        "         float4 pos : SV_Position)"))
    assert "gl_TessLevelInner[0] = pc_inside;" in translate(unread, "hs", "main").text
    unread.write_text(unread.read_text().replace("inside = 3;", "inside = pos.x;"))
    with pytest.raises(CompileError, match="'SV_Position' as a hull shader input"):
        translate(unread, "hs", "main")


def test_patch_parameters_are_arrays_beside_texture_parameters(tmp_path):
    """A function's InputPatch is an array of control points, never a texture parameter
    (the printer does not look for samplers of one), while a texture parameter beside it
    still takes its combined sampler, in the function and at its call."""
    from shadergen.build.translate import translate

    path = tmp_path / "patches.hs.hlsl"
    path.write_text(
        'struct P { float4 pos : SV_Position; };\n'
        'struct E { float edges[3] : SV_TessFactor; float inside : SV_InsideTessFactor; };\n'
        'Texture2D tex : register(t0);\n'
        'SamplerState smp : register(s0);\n'
        'float4 shade(InputPatch<P, 3> ip, Texture2D t, uint i)\n'
        '{\n'
        '    return ip[i].pos * t.SampleLevel(smp, float2(0.5, 0.5), 0);\n'
        '}\n'
        'float first(InputPatch<P, 3> ip) { return ip[0].pos.x; }\n'
        'E pcf(InputPatch<P, 3> ip)\n'
        '{ E e; e.edges[0] = e.edges[1] = e.edges[2] = first(ip); e.inside = 3; return e; }\n'
        '[domain("tri")] [partitioning("integer")] [outputtopology("triangle_ccw")]\n'
        '[outputcontrolpoints(3)] [patchconstantfunc("pcf")]\n'
        'P main(InputPatch<P, 3> ip, uint i : SV_OutputControlPointID)\n'
        '{ P p; p.pos = shade(ip, tex, i); return p; }\n')
    glsl = translate(path, "hs", "main").glsl
    assert "vec4 shade(P ip[3], sampler2D t_smp, uint i)" in glsl
    assert "float first(P ip[3])" in glsl and "E pcf(P ip[3])" in glsl
    assert "p.pos = shade(ip, tex_smp, i);" in glsl


def test_unnamed_entry_parameters_and_passed_on_system_values(tmp_path):
    """Entry inputs without a semantic take the next location (as glslang gives them); a
    vertex shader passes SV_InstanceID on as a flat output and writes its layer and
    viewport through GL_ARB_shader_viewport_layer_array; a pixel shader reads them."""
    from shadergen.build.translate import translate
    from shadergen.render.crosscheck import crosscheck_pixel, crosscheck_vertex

    pixel = tmp_path / "unnamed.ps.hlsl"
    pixel.write_text("float4 main(int a, float4 col, uint vp : SV_ViewportArrayIndex,\n"
                     "            uint layer : SV_RenderTargetArrayIndex) : SV_Target\n"
                     "{ return col * a + vp + layer; }\n")
    rows, _ = crosscheck_pixel(pixel, "main")
    _assert_equal(rows)
    text = translate(pixel, "ps", "main").text
    assert "layout(location = 0) flat in int in_a;" in text and "gl_ViewportIndex" in text
    vertex = tmp_path / "layered.vs.hlsl"
    source = ("struct V { float4 pos : SV_Position; uint id : SV_InstanceID;\n"
              "           float4 color : COLOR; LAYER };\n"
              "V main(float3 p : POSITION, uint i : SV_InstanceID, float2 uv)\n"
              "{ V o; o.pos = float4(p, 1); o.id = i + 2; SET_LAYER\n"
              "  o.color = uv.xyxy; return o; }\n")
    vertex.write_text(source.replace("LAYER", "").replace("SET_", ""))
    rows, _ = crosscheck_vertex(vertex, "main")
    _assert_equal(rows)
    assert {r.kind for r in rows} == {"float", "integer"}
    # (SPIRV-Cross's GLSL writes gl_Layer without the extension, which Mesa refuses)
    vertex.write_text(source.replace("SET_LAYER", "o.layer = i % 2;")
                      .replace("LAYER", "uint layer : SV_RenderTargetArrayIndex;"))
    text = translate(vertex, "vs", "main").text  # validated by glslang
    assert "#extension GL_ARB_shader_viewport_layer_array : require" in text
    assert "gl_Layer = int(result.layer);" in text


def test_clip_distance_semantics_pack_into_one_array(tmp_path):
    """SV_ClipDistance<i> of any size: semantic i starts after the sizes of the lower
    indices (glslang's packing; SPIRV-Cross's GLSL of the same HLSL reads the same
    elements).  Distances are not captured by transform feedback or render targets, so
    this checks the text; glslang validates each translation."""
    from shadergen.build.translate import translate

    pixel = tmp_path / "clip.ps.hlsl"
    pixel.write_text("float4 main(float4 p : SV_Position, float3 a : SV_ClipDistance0,\n"
                     "            float b : SV_ClipDistance1) : SV_Target\n"
                     "{ return p + a.z + b; }\n")
    text = translate(pixel, "ps", "main").text
    assert "vec3(gl_ClipDistance[0], gl_ClipDistance[1], gl_ClipDistance[2])" in text
    assert "= gl_ClipDistance[3];" in text
    geometry = tmp_path / "clip.gs.hlsl"
    geometry.write_text(
        "struct S { float4 pos : SV_Position; float2 c0 : SV_ClipDistance0;\n"
        "           float2 c1[2] : SV_CullDistance1; float2 c2 : SV_ClipDistance2; };\n"
        "[maxvertexcount(3)]\n"
        "void main(triangle float4 pos[3] : SV_Position, triangle float4 clip[3] :\n"
        "          SV_ClipDistance, inout LineStream<S> stream)\n"
        "{ S s; s.pos = pos[0]; s.c0 = clip[1].xy; s.c1[0] = s.c1[1] = clip[2].zw;\n"
        "  s.c2 = clip[0].wx; stream.Append(s); }\n")
    text = translate(geometry, "gs", "main").text
    assert "vec4(gl_in[1].gl_ClipDistance[0], gl_in[1].gl_ClipDistance[1], " in text
    for line in ("gl_ClipDistance[1] = vertex.c0.y;", "gl_ClipDistance[3] = vertex.c2.y;",
                 "gl_CullDistance[3] = vertex.c1[1].y;"):
        assert line in text, text


def test_append_consume_buffers_and_counters(tmp_path):
    """Append/Consume buffers and IncrementCounter/DecrementCounter: each counted buffer's
    counter is a uint in a buffer of its own (named `<buffer>_count`, as glslang does);
    only order-independent results are written, since threads race for slots."""
    path = tmp_path / "queues.cs.hlsl"
    path.write_text(
        "RWStructuredBuffer<float4> Out : register(u0);\n"
        "AppendStructuredBuffer<float4> Queue : register(u1);\n"
        "ConsumeStructuredBuffer<uint> Work : register(u2);\n"
        "RWStructuredBuffer<uint> Total : register(u3);\n"
        "[numthreads(64, 1, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    Out.IncrementCounter(); Out[id.x] = id.x;\n"
        "    if (id.x % 3 == 0) Queue.Append(float4(1, 2, 3, 4));\n"
        "    if (id.x == 5) InterlockedAdd(Total[0], Work.Consume());\n"
        "    if (id.x % 2 == 0) Out.DecrementCounter();\n}\n")
    rows, _ = crosscheck_compute(path, "main")
    _assert_equal(rows)
    assert {"Out_count", "Queue_count", "Work_count"} <= {r.resource for r in rows}


def test_mips_and_sample_operators_fetch_texels(tmp_path):
    """`t.mips[l][c]` is texelFetch of mip l, `ms.sample[s][c]` of sample s (the harness
    seeds one mip and no multisampled textures, so mip 0 runs both ways above)."""
    from shadergen.build.translate import translate

    path = tmp_path / "fetch.cs.hlsl"
    path.write_text("Texture2D<float4> Tex : register(t0);\n"
                    "Texture2DMS<float4> Ms : register(t1);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(8, 8, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Tex.mips[2][id.xy / 4] + Ms.sample[3][id.xy]; }\n")
    text = translate(path, "cs", "main").text  # validated by glslang
    assert "texelFetch(Tex_texel, ivec2(id.xy / uvec2(4)), int(2))" in text
    assert "texelFetch(Ms_texel, ivec2(id.xy), int(3))" in text


def test_a_multisampled_load_with_an_offset_fetches_the_moved_texel(tmp_path):
    """GLSL has no texelFetchOffset of a multisampled sampler: the offset is added to the
    coordinate (to x and y of an array's)."""
    from shadergen.build.translate import translate

    path = tmp_path / "ms.cs.hlsl"
    path.write_text("Texture2DMS<float4> Ms : register(t0);\n"
                    "Texture2DMSArray<float4> Layers : register(t1);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(8, 8, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Ms.Load(id.xy, 2, int2(1, -2))"
                    " + Layers.Load(int3(id.xy, 1), 0, int2(-1, 3)); }\n")
    text = translate(path, "cs", "main").text  # validated by glslang
    assert "texelFetch(Ms_texel, ivec2(ivec2(id.xy) + ivec2(1, -2)), 2)" in text
    assert "texelFetch(Layers_texel, ivec3(ivec3(ivec2(id.xy), 1) + ivec3(ivec2(-1, 3), 0)), 0)" \
        in text
