"""Each HLSL -> GLSL translation rule, checked by running it: a compute shader against numpy.

Every case is an HLSL function `float4 f(float4 a, float4 b, float4 c)`; shadergen
parses and type-checks it, `GlslPrinter` translates it, and a GLSL compute shader
applies it to 256 random inputs on the GL the render harness uses (llvmpipe here).
The numpy reference is written from HLSL's documented semantics, not from GLSL's.
"""

from __future__ import annotations

import numpy as np
import pytest

from shadergen.codegen.glsl.printer import GlslPrinter, helper_source
from shadergen.semantics.check import check

N = 256


def _rng() -> np.random.Generator:
    return np.random.default_rng(7)


def _inputs() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = _rng()
    a = rng.uniform(-2, 2, (N, 4)).astype(np.float32)
    b = (rng.uniform(0.5, 2, (N, 4)) * rng.choice([-1, 1], (N, 4))).astype(np.float32)
    c = rng.uniform(-1, 1, (N, 4)).astype(np.float32)
    return a, b, c


def _matrix(a, b, c):
    """The HLSL float4x4 with rows a, b, c, (0, 0, 0, 1), per element."""
    last = np.tile(np.array([0, 0, 0, 1], np.float32), (len(a), 1))
    return np.stack([a, b, c, last], axis=1)


def _fmod(x, y):
    return np.fmod(x, y)  # sign of the dividend, as HLSL's fmod and float %


CASES = {
    "lerp": ("return lerp(a, b, 0.25f);", lambda a, b, c: a + (b - a) * 0.25),
    "frac": ("return frac(a);", lambda a, b, c: a - np.floor(a)),
    "saturate": ("return saturate(a);", lambda a, b, c: np.clip(a, 0, 1)),
    "atan2": ("return atan2(a, b);", lambda a, b, c: np.arctan2(a, b)),
    "fmod": ("return fmod(a, b);", lambda a, b, c: _fmod(a, b)),
    "float %": ("return a % b;", lambda a, b, c: _fmod(a, b)),
    "rsqrt": ("return rsqrt(abs(a) + 1.0f);", lambda a, b, c: 1 / np.sqrt(np.abs(a) + 1)),
    "sincos": ("float4 s, co; sincos(a, s, co); return s * 2.0f + co;",
               lambda a, b, c: np.sin(a) * 2 + np.cos(a)),
    "mad": ("return mad(a, b, c);", lambda a, b, c: a * b + c),
    "asfloat/asuint": ("return asfloat(asuint(a)) + asfloat(asint(b));",
                       lambda a, b, c: a + b),
    "rcp, log10": ("return rcp(b) + log10(abs(a) + 1.0f);",
                   lambda a, b, c: 1 / b + np.log10(np.abs(a) + 1)),
    "mul(v, M)": ("float4x4 M = float4x4(a, b, c, float4(0, 0, 0, 1)); return mul(c, M);",
                  lambda a, b, c: np.einsum("ni,nij->nj", c, _matrix(a, b, c))),
    "mul(M, v)": ("float4x4 M = float4x4(a, b, c, float4(0, 0, 0, 1)); return mul(M, c);",
                  lambda a, b, c: np.einsum("nij,nj->ni", _matrix(a, b, c), c)),
    "mul(A, B)": ("float4x4 A = float4x4(a, b, c, float4(0, 0, 0, 1));\n"
                  "    float4x4 B = float4x4(c, a, b, float4(1, 0, 0, 1));\n"
                  "    return mul(A, B)[1];",
                  lambda a, b, c: np.einsum("nij,njk->nik", _matrix(a, b, c),
                                            np.stack([c, a, b, np.tile(np.array(
                                                [1, 0, 0, 1], np.float32), (N, 1))],
                                                axis=1))[:, 1]),
    "matrix indexing": ("float4x4 M = float4x4(a, b, c, float4(0, 0, 0, 1));\n"
                        "    return float4(M[2][1], M[0].yzw);",
                        lambda a, b, c: np.concatenate([c[:, 1:2], a[:, 1:]], axis=1)),
    "matrix truncation": ("float4x4 M = float4x4(a, b, c, float4(0, 0, 0, 1));\n"
                          "    float3x3 m = (float3x3)M;\n"
                          "    return float4(mul(c.xyz, m), 0.0f);",
                          lambda a, b, c: np.concatenate([np.einsum(
                              "ni,nij->nj", c[:, :3], _matrix(a, b, c)[:, :3, :3]),
                              np.zeros((N, 1), np.float32)], axis=1)),
    "non-square matrix": ("float3x4 M = float3x4(a, b, c); return float4(mul(M, c), 1.0f);",
                          lambda a, b, c: np.concatenate([np.einsum(
                              "nij,nj->ni", np.stack([a, b, c], axis=1), c),
                              np.ones((N, 1), np.float32)], axis=1)),
    "transpose": ("float4x4 M = float4x4(a, b, c, float4(0, 0, 0, 1));\n"
                  "    return mul(c, transpose(M));",
                  lambda a, b, c: np.einsum("ni,nji->nj", c, _matrix(a, b, c))),
    "componentwise matrix *": ("float2x2 P = float2x2(a.xy, b.xy);\n"
                               "    float2x2 Q = float2x2(c.xy, a.zw);\n"
                               "    float2x2 R = P * Q; return float4(R[0], R[1]);",
                               lambda a, b, c: np.concatenate(
                                   [a[:, :2] * c[:, :2], b[:, :2] * a[:, 2:]], axis=1)),
    "vector ?:": ("return a < b ? a : b;", lambda a, b, c: np.where(a < b, a, b)),
    "vector ?: with scalar arms": ("return (a < b ? 1.0f : 0.0f) + (a > c ? a : 0.25f);",
                                   lambda a, b, c: (a < b).astype(np.float32)
                                   + np.where(a > c, a, np.float32(0.25))),
    "vector compare to bool": ("bool4 m = a > c; return (float4)m;",
                               lambda a, b, c: (a > c).astype(np.float32)),
    "any/all": ("return float4(any(a > 1.5f) ? 1 : 0, all(a > -1.9f) ? 1 : 0, "
                "any(a) ? 1 : 0, 0);",
                lambda a, b, c: np.stack([np.any(a > 1.5, axis=1), np.all(a > -1.9, axis=1),
                                          np.any(a != 0, axis=1), np.zeros(N, bool)],
                                         axis=1).astype(np.float32)),
    "splat and truncation": ("float4 two = 2; float3 t = a; return float4(t * two.xyz, 1);",
                             lambda a, b, c: np.concatenate([a[:, :3] * 2,
                                                             np.ones((N, 1), np.float32)], 1)),
    "int conversions": ("int4 i = (int4)(abs(a) * 10.0f);\n"
                        "    return (float4)(i % 3) + (float4)(i >> 1);",
                        lambda a, b, c: (np.trunc(np.abs(a) * 10).astype(np.int32) % 3 +
                                         (np.trunc(np.abs(a) * 10).astype(np.int32) >> 1)
                                         ).astype(np.float32)),
    "geometry": ("return float4(dot(a.xyz, b.xyz), length(c), distance(a, b), 0) + "
                 "float4(cross(a.xyz, c.xyz), 0) + float4(reflect(a.xyz, normalize(c.xyz)), 0);",
                 lambda a, b, c: np.stack([np.sum(a[:, :3] * b[:, :3], 1),
                                           np.linalg.norm(c, axis=1),
                                           np.linalg.norm(a - b, axis=1), np.zeros(N)], 1) +
                 np.concatenate([np.cross(a[:, :3], c[:, :3]), np.zeros((N, 1))], 1) +
                 np.concatenate([_reflect(a[:, :3], c[:, :3]), np.zeros((N, 1))], 1)),
    "smoothstep/step/sign": ("return smoothstep(-1.0f, 1.0f, a) + step(b, a) + sign(c);",
                             lambda a, b, c: _smoothstep(a) + (a >= b) + np.sign(c)),
    "user function with out parameter": (
        None, lambda a, b, c: a * 2 + b),
}


def _reflect(v, n):
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    return v - 2 * np.sum(v * n, 1, keepdims=True) * n


def _smoothstep(x):
    t = np.clip((x + 1) / 2, 0, 1)
    return t * t * (3 - 2 * t)


USER_FUNCTION = """
void twice(float4 x, out float4 y) { y = x * 2.0f; }
float4 f(float4 a, float4 b, float4 c)
{
    float4 doubled;
    twice(a, doubled);
    return doubled + b;
}
"""

COMPUTE = """#version 450
layout(local_size_x = 64) in;
layout(std430, binding = 0) buffer InA { vec4 in_a[]; };
layout(std430, binding = 1) buffer InB { vec4 in_b[]; };
layout(std430, binding = 2) buffer InC { vec4 in_c[]; };
layout(std430, binding = 3) buffer Out { vec4 result[]; };
{helpers}
{functions}
void main()
{
    uint i = gl_GlobalInvocationID.x;
    result[i] = f(in_a[i], in_b[i], in_c[i]);
}
"""


def _translate(source: str, tmp_path) -> str:
    path = tmp_path / "case.hlsl"
    path.write_text(source)
    checked = check(path)
    assert not checked.errors, [d.message for d in checked.errors]

    def no_textures(texture: str, sampler: str | None) -> str:
        raise AssertionError("no textures here")

    printer = GlslPrinter(lambda node: checked.model, {}, {}, no_textures)
    functions = "\n\n".join("\n".join(printer.decl(d, 0)) for d in checked.unit.decls)
    return COMPUTE.replace("{helpers}", helper_source(printer.helpers)).replace(
        "{functions}", functions)


@pytest.mark.parametrize("name", list(CASES))
def test_translation_rule_matches_numpy(name, tmp_path):
    from shadergen.render.core.context import gl_context

    body, reference = CASES[name]
    source = USER_FUNCTION if body is None else \
        f"float4 f(float4 a, float4 b, float4 c)\n{{\n    {body}\n}}\n"
    glsl = _translate(source, tmp_path)
    ctx = gl_context()
    a, b, c = _inputs()
    buffers = [ctx.buffer(x.tobytes()) for x in (a, b, c)]
    out = ctx.buffer(reserve=N * 16)
    try:
        shader = ctx.compute_shader(glsl)
    except Exception as error:  # the GL rejected the translation: show it
        raise AssertionError(f"{error}\n{glsl}") from None
    for binding, buffer in enumerate([*buffers, out]):
        buffer.bind_to_storage_buffer(binding)
    shader.run(group_x=N // 64)
    got = np.frombuffer(out.read(), np.float32).reshape(N, 4)
    expected = np.asarray(reference(a, b, c), np.float32)
    # float32 on the GPU against numpy's float64 references of float32 inputs: GLSL
    # allows a few ulp for sin/cos/atan/log/inversesqrt; 2e-5 is ~170 ulp at 1.0
    np.testing.assert_allclose(got, expected, rtol=2e-5, atol=2e-5, err_msg=glsl)
    for buffer in [*buffers, out]:
        buffer.release()
    shader.release()
