"""Lightmap texels on the GPU: every chart drawn in UV space through the generated
`lightmap` pass, so each texel's world position, normal and albedo come from the
surface's own (pruned) vtxFunc and sufFunc.

The pass (templates/passes/lightmap/) moves each triangle to its uv1 in a geometry
stage that adds a half-texel-diagonal skirt whose depth grows away from the triangle
(llvmpipe has no conservative rasterization): a texel goes to the triangle covering
its centre, else to the one whose edge is nearest, at about the closest point of that
edge, as the CPU rasterizer (raster.py) decides.  The camera is the identity, so
vtxFunc's clip position is its world position (vertex displacement included).  Each
chart is drawn with exactly the bake scene's triangles (those without area in world
space, which the bake scene drops, are left out of the index buffer), so the triangle
number the pass writes (SV_PrimitiveID + 1) is the chart's own triangle number.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.core.transforms import Camera
from shadergen.render.lightmap.scene import BakeScene
from shadergen.render.lightmap.texels import Texels
from shadergen.render.lightmap.uvs import lightmap_mesh

PASS = "lightmap"
IDENTITY = Camera(np.eye(4), np.eye(4), np.zeros(3))


@dataclass
class TexelMaps:
    """What the pass wrote, per chart (C, R, R, ...); `triangle` -1 where nothing did."""

    triangle: np.ndarray   # bake-scene triangle
    position: np.ndarray   # world space
    normal: np.ndarray     # sufFunc's normal, unit
    albedo: np.ndarray     # sufFunc's diffuse

    @property
    def covered(self) -> np.ndarray:
        return self.triangle >= 0


def chart_object(scene: RenderScene, bake: BakeScene, number: int) -> SceneObject:
    """The scene object of chart `number` with its lightmap mesh, only the triangles the bake
    scene kept, alone (one instance) in a draw."""
    chart = bake.charts[number]
    obj = next(o for o in scene.objects if o.key == chart.object_key)
    mesh = dict(lightmap_mesh(obj.geometry))
    if len(bake.source):
        kept = bake.source[chart.first:chart.first + chart.count]
        mesh["indices"] = np.ascontiguousarray(mesh["indices"].reshape(-1, 3)[kept].ravel())
    obj = replace(obj, geometry=mesh)
    if chart.instance is not None:
        obj = replace(obj, instances=[obj.instances[chart.instance]])
    return obj


def draw_charts(scene: RenderScene, bake: BakeScene, resolution: int) -> TexelMaps:
    """Every chart of `bake` drawn with the `lightmap` pass into R x R float targets."""
    from shadergen.build.driver import generate
    from shadergen.codegen.passes import discover_passes
    from shadergen.render.core.context import gl_context
    from shadergen.render.core.draw import draw
    from shadergen.render.core.object_inputs import object_inputs
    from shadergen.render.core.program import variant_sources
    from shadergen.render.core.targets import Targets
    from shadergen.render.core.variants import object_keywords
    from shadergen.util.diagnostics import CompileError

    spec = discover_passes(on_request=True)[PASS]
    size = (resolution, resolution)
    charts = len(bake.charts)
    out = TexelMaps(np.full((charts, *size), -1, np.int64), np.zeros((charts, *size, 3)),
                    np.zeros((charts, *size, 3)), np.zeros((charts, *size, 3)))
    variants: dict[tuple[Any, str], Any] = {}
    for number, chart in enumerate(bake.charts):
        obj = chart_object(scene, bake, number)
        combination = object_keywords(scene, obj)
        key = (obj.surface, obj.mesh, combination)
        if key not in variants:
            made, diagnostics = generate(obj.surface, [spec], [obj.mesh], scene.include_dirs,
                                         targets=("hlsl", "glsl"), keywords=combination)
            errors = [d for d in diagnostics if d.severity.value == "error"]
            if errors:
                raise CompileError(errors)
            variants[key] = made[0] if made else None
        variant = variants[key]
        if variant is None:
            continue
        keep: list[Any] = []
        try:
            targets = Targets(gl_context(), size, [4, 4, 4], keep)
            targets.framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
            inputs = object_inputs(scene, obj, IDENTITY, variant.reflection, size)
            draw(targets.framebuffer, variant_sources(variant.files, variant.stem),
                 variant.reflection, inputs)
            position, normal, albedo = (targets.color(i) for i in range(3))
        finally:
            for resource in reversed(keep):
                resource.release()
        drawn = np.rint(position[..., 3]).astype(np.int64) - 1
        out.triangle[number] = np.where(drawn >= 0, chart.first + drawn, -1)
        out.position[number] = position[..., :3]
        length = np.linalg.norm(normal[..., :3], axis=-1, keepdims=True)
        out.normal[number] = normal[..., :3] / np.maximum(length, 1e-30)
        out.albedo[number] = albedo[..., :3]
    return out


def gpu_texels(scene: RenderScene, bake: BakeScene, resolution: int) -> Texels:
    """The bake's texels from the `lightmap` pass (`gpu_inputs` without the albedo)."""
    return _texels(bake, draw_charts(scene, bake, resolution))


def gpu_inputs(scene: RenderScene, bake: BakeScene, resolution: int
               ) -> tuple[BakeScene, Texels]:
    """The bake scene with each triangle's albedo the mean of sufFunc's diffuse over its
    texels (clamped to [0, 1]; a triangle without a texel keeps the scene's estimate), and
    the texels the `lightmap` pass drew."""
    maps = draw_charts(scene, bake, resolution)
    return replace(bake, albedo=triangle_albedo(bake, maps)), _texels(bake, maps)


def triangle_albedo(bake: BakeScene, maps: TexelMaps) -> np.ndarray:
    """(T, 3): the mean GPU albedo of each triangle's texels, else the scene's own."""
    covered = maps.covered
    triangle = maps.triangle[covered]
    count = np.bincount(triangle, minlength=len(bake.triangles))
    total = np.stack([np.bincount(triangle, maps.albedo[covered][:, c],
                                  minlength=len(bake.triangles)) for c in range(3)], axis=1)
    mean = np.clip(total / np.maximum(count, 1)[:, None], 0.0, 1.0)
    return np.where((count > 0)[:, None], mean, bake.albedo)


def _texels(bake: BakeScene, maps: TexelMaps) -> Texels:
    """Position and normal as the GPU wrote them, the face normal of the texel's triangle on
    the normal's side (a normal pointing into the surface, or a surface that writes none,
    falls back to the face normal).  The position is put back onto the plane of the bake
    scene's triangle: the bake traces undisplaced geometry (scene.py), and a texel of a
    surface whose vtxFunc displaces it (the curtains' wave) must start its rays on what
    is traced; elsewhere this moves nothing (the pass's position lies on the triangle)."""
    chart, row, col = np.nonzero(maps.covered)
    tri = maps.triangle[chart, row, col]
    face = bake.face_normals[tri]
    normal = maps.normal[chart, row, col]
    facing = np.sum(face * normal, axis=1)
    normal = np.where((facing > 0.05)[:, None], normal, face)
    position = maps.position[chart, row, col]
    off = np.sum((position - bake.triangles[tri, 0]) * face, axis=1)
    position = position - off[:, None] * face
    return Texels(maps.triangle.shape[1], chart, row, col, tri, position, normal, face)
