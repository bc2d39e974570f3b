"""VCT against the ray-traced truths: one scene's frame buffers, the truths, the errors.

The frame is the light pre-pass's own (G-buffer, depth, shadow map); the one-bounce
indirect truth (render/truth/indirect.py) is traced at the positions rebuilt from its
depth and its normals, against the triangles each object's `gbuffer` pass drew
(captured from its vertex shader), with each object's Lambertian albedo and emission as
the lightmap bake reads them from the surface and the scene (lightmap/scene.py
`material_of`: the mean of `diffuseTex` times `tint`); the AO truth (truth/ao.py) uses
the VCT AO distance as its radius.  Errors are over covered pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import RenderScene
from shadergen.render.truth.indirect import IndirectSettings, LitTriangles, cached_indirect
from shadergen.render.vct.pipeline import FrameBuffers


@dataclass
class MeasuredFrame:
    """A scene drawn once: what VCT reads and what the truths read."""

    buffers: FrameBuffers
    positions: np.ndarray   # (H, W, 3) world
    normals: np.ndarray     # (H, W, 3) unit world
    covered: np.ndarray     # (H, W) bool
    lit: LitTriangles


def lit_triangles(renderer, objects=None) -> LitTriangles:
    """Each opaque object's drawn triangles with its front normals, albedo and emission.

    Front: the face normal turned to agree with the mesh's own vertex normals (the
    side the G-buffer normal, and so the engine's lighting, is on)."""
    from shadergen.render.core.drawn import drawn_triangles_by_object
    from shadergen.render.core.transforms import world_matrix
    from shadergen.render.lightmap.scene import material_of
    from shadergen.render.truth.indirect import face_normals

    parts = []
    for obj, triangles in drawn_triangles_by_object(renderer, objects):
        normals = face_normals(triangles)
        mesh_normals = obj.geometry["normal"].astype(np.float64)[
            obj.geometry["indices"].reshape(-1, 3)].sum(axis=1)
        turn = np.linalg.inv(world_matrix(obj.position, obj.rotation, obj.scale)[:3, :3]).T
        mesh_normals = np.tile(mesh_normals @ turn, (len(triangles) // len(mesh_normals), 1))
        normals = np.where((np.sum(normals * mesh_normals, axis=1) < 0)[:, None], -normals,
                           normals)
        material = material_of(obj, renderer.scene.include_dirs)
        count = len(triangles)
        parts.append((triangles, normals, np.tile(material.albedo, (count, 1)),
                      np.tile(material.emission, (count, 1))))
    joined = [np.concatenate([p[k] for p in parts]) for k in range(4)]
    return LitTriangles(*joined)


def measured_frame(scene: RenderScene, size: tuple[int, int]) -> MeasuredFrame:
    from shadergen.render.lpp.renderer import LightPrePass
    from shadergen.render.ssao.measure import world_positions

    renderer = LightPrePass(scene, size)
    opaque = renderer.split_transparent()[0]
    shadow = renderer.shadow_map(opaque, renderer.options["shadow_size"])
    gbuffer, depth = renderer.geometry_buffers(opaque)
    normals = gbuffer[..., :3].astype(np.float64) * 2 - 1
    normals /= np.maximum(np.linalg.norm(normals, axis=-1, keepdims=True), 1e-12)
    buffers = FrameBuffers(depth, gbuffer, renderer.camera, scene.camera.near,
                           scene.camera.far, shadow)
    return MeasuredFrame(buffers, world_positions(depth, np.linalg.inv(renderer.camera.view_proj)),
                         normals, depth < 1.0, lit_triangles(renderer, opaque))


def indirect_truth(frame: MeasuredFrame, scene: RenderScene, rays: int = 256,
                   cache_dir: Path | None = None, force: bool = False
                   ) -> tuple[np.ndarray, Path, bool]:
    """((H, W, 3) one-bounce indirect light, NaN where uncovered; cache file; traced now?)."""
    settings = IndirectSettings(rays=rays)
    values, path, traced = cached_indirect(frame.lit, scene.lights, frame.positions[frame.covered],
                                           frame.normals[frame.covered], settings, cache_dir,
                                           force)
    image = np.full(frame.covered.shape + (3,), np.nan)
    image[frame.covered] = values
    return image, path, traced


def ao_truth(frame: MeasuredFrame, radius: float, rays: int = 256,
             cache_dir: Path | None = None) -> np.ndarray:
    from shadergen.render.truth.ao import AoTruthSettings, cached_ao_image

    image, _, _ = cached_ao_image(frame.lit.triangles, frame.positions, frame.normals,
                                  frame.covered, AoTruthSettings(radius=radius, rays=rays),
                                  cache_dir)
    return image


def errors(indirect: np.ndarray, ao: np.ndarray, truth: np.ndarray, ao_reference: np.ndarray,
           covered: np.ndarray) -> dict[str, float]:
    """rel_rmse (RMSE of indirect light over covered pixels and channels / its mean),
    ao_rmse, and the count of non-finite values VCT produced."""
    values = indirect[covered].astype(np.float64)
    expected = truth[covered]
    finite = np.isfinite(values).all(axis=1) & np.isfinite(ao[covered])
    nonfinite = int(np.count_nonzero(~finite))
    difference = values[finite] - expected[finite]
    mean = float(expected[finite].mean()) if finite.any() else float("nan")
    ao_difference = ao[covered][finite] - ao_reference[covered][finite]
    return {"rel_rmse": float(np.sqrt(np.mean(difference ** 2)) / mean),
            "bias": float(difference.mean() / mean),
            "ao_rmse": float(np.sqrt(np.mean(ao_difference ** 2))),
            "truth_mean": mean, "nonfinite": nonfinite}
