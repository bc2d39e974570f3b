"""SSAO against the ray-traced truth: one scene's G-buffer, its truth, and the error numbers.

The G-buffer comes from the light pre-pass's own `gbuffer` pass; the truth is traced
at the positions rebuilt from its depth (float64) and at its normals, so both sides
see the same pixels, against the triangles that pass drew (captured from its vertex
shaders, so skinned, instanced and vertex-displaced meshes are traced as drawn).
Known limit: alpha-tested surfaces are traced as whole triangles (the truth has no
alpha test), while their holes show in the depth buffer.  Errors are over pixels
covered by geometry.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import RenderScene
from shadergen.render.ssao.chain import ChainInputs
from shadergen.render.ssao.methods import AoParameters
from shadergen.render.truth.ao import AoTruthSettings, cached_ao_image


@dataclass
class SceneBuffers:
    """A scene drawn once: the chain's inputs and the truth's inputs."""

    chain: ChainInputs
    positions: np.ndarray   # (H, W, 3) world
    normals: np.ndarray     # (H, W, 3) world, unit
    covered: np.ndarray     # (H, W) bool
    triangles: np.ndarray   # (T, 3, 3) world


def world_positions(depth: np.ndarray, view_proj_inv: np.ndarray) -> np.ndarray:
    """World positions of every pixel from GL window depth (row 0 at the top)."""
    height, width = depth.shape
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2
    xs, ys = np.meshgrid(x, y)
    clip = np.stack([xs, ys, 2.0 * depth.astype(np.float64) - 1.0, np.ones_like(xs)], axis=-1)
    world = clip @ view_proj_inv
    return world[..., :3] / world[..., 3:4]


def drawn_triangles(renderer, objects=None) -> np.ndarray:
    """(T, 3, 3) world-space triangles as a renderer's `gbuffer` pass draws them
    (core/drawn.py), all objects together."""
    from shadergen.render.core.drawn import drawn_triangles_by_object

    found = [np.zeros((0, 3, 3))]
    found += [triangles for _, triangles in drawn_triangles_by_object(renderer, objects)]
    return np.concatenate(found)


def scene_buffers(scene: RenderScene, size: tuple[int, int]) -> SceneBuffers:
    from shadergen.render.lpp.renderer import LightPrePass

    renderer = LightPrePass(scene, size)
    gbuffer, depth = renderer.geometry_buffers()
    camera = renderer.camera
    covered = depth < 1.0
    normals = gbuffer[..., :3].astype(np.float64) * 2 - 1
    normals /= np.maximum(np.linalg.norm(normals, axis=-1, keepdims=True), 1e-12)
    return SceneBuffers(
        ChainInputs(depth, gbuffer, camera, scene.camera.near, scene.camera.far),
        world_positions(depth, np.linalg.inv(camera.view_proj)), normals, covered,
        drawn_triangles(renderer))


def truth(buffers: SceneBuffers, parameters: AoParameters, rays: int = 256, seed: int = 0,
          cache_dir: Path | None = None, force: bool = False) -> tuple[np.ndarray, Path, bool]:
    """(visibility (H, W), cache file, traced now?) at the buffers' pixels."""
    settings = AoTruthSettings(radius=parameters.radius, rays=rays, seed=seed)
    return cached_ao_image(buffers.triangles, buffers.positions, buffers.normals,
                           buffers.covered, settings, cache_dir, force)


def errors(ao: np.ndarray, reference: np.ndarray, covered: np.ndarray) -> dict[str, float]:
    """rmse, bias (mean of ao - truth), rmse after the best global exponent, NaN/Inf count."""
    values = ao[covered].astype(np.float64)
    expected = reference[covered]
    finite = np.isfinite(values)
    nonfinite = int(np.count_nonzero(~finite))
    values, expected = values[finite], expected[finite]
    if not len(values):
        return {"rmse": float("nan"), "bias": float("nan"), "rmse_power_fit": float("nan"),
                "exponent": float("nan"), "nonfinite": nonfinite}
    difference = values - expected
    exponent = best_exponent(values, expected)
    fitted = np.clip(values, 0, 1) ** exponent - expected
    return {"rmse": float(np.sqrt(np.mean(difference ** 2))), "bias": float(difference.mean()),
            "rmse_power_fit": float(np.sqrt(np.mean(fitted ** 2))), "exponent": exponent,
            "nonfinite": nonfinite}


def best_exponent(values: np.ndarray, expected: np.ndarray) -> float:
    """The single global exponent k minimising the RMSE of values^k (XeGTAO's final power)."""
    from scipy.optimize import minimize_scalar

    base = np.clip(values, 0.0, 1.0)
    found = minimize_scalar(lambda k: float(np.mean((base ** k - expected) ** 2)),
                            bounds=(0.1, 10.0), method="bounded", options={"xatol": 1e-4})
    return float(found.x)
