"""The numerical guards, run with both semantics on their domain edges.

Each guard -- the engine include's `normalizeOrZero` and `normalToGBuffer`, the SSAO
kernels' `acosApprox` in every ACOS_MODE -- is called from one HLSL compute shader over
inputs at and past its domain's edges (zero, denormal and huge vectors; cosines just
outside [-1, 1]), which runs twice on the render core's GL: as glslang compiles the HLSL
(HLSL semantics: glslang's SPIR-V, as SPIRV-Cross prints it) and as shadergen translates
it (`shadergen translate`'s GLSL).  Both must be finite, agree, and equal a numpy
reference of what the guard promises.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from shadergen.build.translate import translate
from shadergen.tools.glslang import compile_hlsl, find_tool
from shadergen.util.resources import data_dir

N = 64

KERNEL = """{prelude}
RWStructuredBuffer<float4> data : register(u0);

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{{
    float4 a = data[id.x];
    data[id.x + {n}] = {call};
}}
"""


def _vectors() -> np.ndarray:
    """Direction inputs: zero, denormal, tiny, at the threshold, unit, large, huge."""
    rng = np.random.default_rng(3)
    directions = rng.normal(size=(N, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    # squared in float32: 0 or denormal (zero), 1e-32 (below 1e-30: zero), 1e-28 (kept),
    # ..., 1e36 (kept), 1e40 (overflows to inf: zero)
    lengths = np.resize([0.0, 1e-39, 1e-20, 1e-16, 1e-14, 1e-3, 1.0, 7.0, 1e6, 1e18, 1e20], N)
    out = np.zeros((N, 4), np.float32)
    out[:, :3] = directions * lengths[:, None]
    out[:, 3] = np.linspace(-10, 300, N)   # glossiness, past both ends of 0..255
    return out


def _cosines() -> np.ndarray:
    edges = [-2.0, -1.0000001, -1.0, -0.9999999, -0.5, 0.0, 1e-8, 0.5, 0.9999999, 1.0,
             1.0000001, 2.0]
    x = np.concatenate([edges, np.linspace(-1, 1, N - len(edges))]).astype(np.float32)
    return np.repeat(x[:, None], 4, axis=1)


def _run(glsl: str, inputs: np.ndarray) -> np.ndarray:
    from shadergen.render.core.context import gl_context

    ctx = gl_context()
    buffer = ctx.buffer(np.concatenate([inputs, np.zeros_like(inputs)]).astype(
        np.float32).tobytes())
    shader = ctx.compute_shader(glsl)
    try:
        buffer.bind_to_storage_buffer(0)
        shader.run(group_x=N // 64)
        return np.frombuffer(buffer.read(), np.float32).reshape(2 * N, 4)[N:].copy()
    finally:
        buffer.release()
        shader.release()


def _both(tmp_path, prelude: str, call: str, include: str, inputs: np.ndarray,
          defines: dict[str, str] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(HLSL semantics via glslang + SPIRV-Cross, shadergen's GLSL) of one kernel."""
    source = tmp_path / "guard.hlsl"
    source.write_text(KERNEL.format(prelude=prelude, call=call, n=N), encoding="utf-8")
    spirv = compile_hlsl(source, "comp", "main", [include], defines)
    spv = tmp_path / "guard.spv"
    spv.write_bytes(spirv)
    cross = find_tool("spirv-cross")
    oracle = subprocess.run([cross.path, "--version", "450", "--no-es", str(spv)], check=True,
                            capture_output=True, text=True, env=cross.env).stdout
    ours = translate(source, "cs", "main", include_dirs=[include], defines=defines or {},
                     target="glsl").text
    return _run(oracle, inputs), _run(ours, inputs)


def _unit_or_zero(v: np.ndarray) -> np.ndarray:
    """v / |v| where float32's squared length is above 1e-30 and finite, else zero."""
    with np.errstate(over="ignore"):
        squared = np.sum(v.astype(np.float32) ** 2, axis=1, dtype=np.float32)
    keep = (squared > 1e-30) & np.isfinite(squared)
    length = np.linalg.norm(v.astype(np.float64), axis=1)
    return np.where(keep[:, None], v / np.where(keep, length, 1.0)[:, None], 0.0)


ENGINE = '#include "engine.hlsli"'


def test_normalize_or_zero_has_a_direction_or_is_zero(tmp_path):
    inputs = _vectors()
    hlsl, glsl = _both(tmp_path, ENGINE, "float4(normalizeOrZero(a.xyz), 0.0f)",
                       str(data_dir("templates")), inputs)
    for got in (hlsl, glsl):
        assert np.isfinite(got).all()
        np.testing.assert_allclose(got[:, :3], _unit_or_zero(inputs[:, :3]), atol=1e-6)
    np.testing.assert_allclose(hlsl, glsl, atol=1e-6)
    lengths = np.linalg.norm(inputs[:, :3].astype(np.float64), axis=1)
    assert (np.linalg.norm(hlsl[:, :3], axis=1)[lengths < 1e-20] == 0).all()  # zero, not NaN
    # past 1.8e19 the squared length overflows float32: rsqrt(inf) = 0 gives zero too
    assert (np.linalg.norm(hlsl[:, :3], axis=1)[lengths > 1e19] == 0).all()


def test_normal_to_gbuffer_stores_no_direction_as_one_half(tmp_path):
    inputs = _vectors()
    hlsl, glsl = _both(tmp_path, ENGINE, "normalToGBuffer(a.xyz, a.w)",
                       str(data_dir("templates")), inputs)
    expected = np.concatenate([_unit_or_zero(inputs[:, :3]) * 0.5 + 0.5,
                               np.clip(inputs[:, 3:] / 255.0, 0, 1)], axis=1)
    for got in (hlsl, glsl):
        assert np.isfinite(got).all()
        np.testing.assert_allclose(got, expected, atol=1e-6)
    assert (hlsl[inputs[:, 0] == 0, :3] == 0.5).all()


# ACOS_MODE -> the largest error the mode promises (common.hlsli), in radians; the exact
# mode's is the GL's own acos (llvmpipe's is within 1.6e-4: GLSL does not bound it)
ACOS_ERRORS = {0: 3e-4, 1: np.radians(18.95), 2: np.radians(9.48), 3: np.radians(0.004)}


@pytest.mark.parametrize("mode", sorted(ACOS_ERRORS))
def test_the_ssao_arc_cosines_stay_in_their_domain_and_their_error(tmp_path, mode):
    from shadergen.render.ssao.programs import shader_dir

    folder = str(shader_dir())
    inputs = _cosines()
    hlsl, glsl = _both(tmp_path, '#include "common.hlsli"',
                       "float4(acosApprox(a.x), acosApprox(a.y), 0.0f, 0.0f)", folder,
                       inputs, {"ACOS_MODE": str(mode)})
    expected = np.arccos(np.clip(inputs[:, 0].astype(np.float64), -1, 1))
    for got in (hlsl, glsl):
        assert np.isfinite(got).all()
        assert np.abs(got[:, 0] - expected).max() <= ACOS_ERRORS[mode]
    np.testing.assert_allclose(hlsl, glsl, atol=2e-6)
