"""The generated `voxelize` pass drawn over a scene: albedo, normal and emission in a volume.

The volume is the cube around the scene's triangles (1 % margin and one voxel each side).
Each opaque or alpha-tested object's `voxelize` variant (generated like every other pass,
sufFunc pruned to what the pass reads) is drawn with a camera whose view-projection maps
the cube to [-1, 1]^3, into a 3 (N + gap) x N framebuffer without depth (the geometry
stage picks one of three slots per triangle); the pixel stage writes the N x N x 3N r32ui
image `voxelData` (templates/passes/voxelize/resources.hlsli).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from shadergen.render.core.context import gl_context
from shadergen.render.core.scene_file import RenderScene
from shadergen.render.core.transforms import Camera
from shadergen.render.vct.clear import clear_level

SLOT_GAP = 8  # pixels between the three projections: the expansion moves at most 3


@dataclass(frozen=True)
class VoxelGrid:
    """The volume: its lowest corner, voxel size and resolution."""

    origin: np.ndarray
    voxel: float
    resolution: int

    @property
    def extent(self) -> float:
        return self.voxel * self.resolution

    def camera(self) -> Camera:
        """World -> [-1, 1]^3 over the cube (row vectors), as every vtxFunc's worldViewProj."""
        half = self.extent / 2
        center = self.origin + half
        view = np.diag([1 / half, 1 / half, 1 / half, 1.0])
        view[3, :3] = -center / half
        return Camera(view, np.eye(4), center)


def grid_for(triangles: np.ndarray, resolution: int) -> VoxelGrid:
    """The cube around `triangles` (T, 3, 3) at `resolution` voxels a side (a unit cube at
    the origin for a scene without triangles: an empty volume, no indirect light)."""
    points = triangles.reshape(-1, 3)
    if not len(points):
        points = np.array([[-0.5, -0.5, -0.5], [0.5, 0.5, 0.5]])
    low, high = points.min(axis=0), points.max(axis=0)
    side = float(np.max(high - low)) * 1.01 + 1e-6
    voxel = side / (resolution - 2)
    center = (low + high) / 2
    return VoxelGrid(center - voxel * resolution / 2, voxel, resolution)


def voxelize_variants(scene: RenderScene) -> dict[str, Any]:
    """object key -> its `voxelize` variant (objects the pass does not apply to are absent)."""
    from shadergen.build.driver import generate
    from shadergen.codegen.passes import discover_passes
    from shadergen.util.diagnostics import CompileError

    spec = discover_passes(on_request=True)["voxelize"]
    out: dict[str, Any] = {}
    cache: dict[tuple[Any, str], list] = {}
    for obj in scene.objects:
        key = (obj.surface, obj.mesh)
        if key not in cache:
            variants, diagnostics = generate(obj.surface, [spec], [obj.mesh], scene.include_dirs,
                                             targets=("hlsl", "glsl"))
            errors = [d for d in diagnostics if d.severity.value == "error"]
            if errors:
                raise CompileError(errors)
            cache[key] = variants
        if cache[key]:
            out[obj.key] = cache[key][0]
    return out


def voxelize(scene: RenderScene, variants: dict[str, Any], grid: VoxelGrid,
             emission_scale: float, volume: Any) -> None:
    """Draw every object's voxelize variant into `volume` (an N x N x 3N r32ui texture,
    cleared here)."""
    from shadergen.render.core.draw import draw
    from shadergen.render.core.object_inputs import object_inputs
    from shadergen.render.core.program import variant_sources

    ctx = gl_context()
    n = grid.resolution
    slot = n + SLOT_GAP
    size = (3 * slot, n)
    clear_level(volume)  # a fill of its memory: cheaper than uploading zeros
    color = ctx.renderbuffer(size, 4, dtype="f1")
    framebuffer = ctx.framebuffer(color_attachments=[color])
    try:
        framebuffer.use()
        framebuffer.clear(0.0, 0.0, 0.0, 0.0)
        volume.bind_to_image(4, read=True, write=True, level=0, format=0x8236)  # r32ui at u4
        camera = grid.camera()
        for obj in scene.objects:
            variant = variants.get(obj.key)
            if variant is None:
                continue
            inputs = object_inputs(scene, obj, camera, variant.reflection, size)
            inputs.constants.update({
                "voxelResolution": np.array(float(n)), "voxelSlot": np.array(float(slot)),
                "voxelEmissionScale": np.array(float(emission_scale)),
                "voxelPad": np.array(0.0)})
            # the stage texts alone: `variant.files` would also print the reflection's JSON
            stages = {stage.filename: stage.text for stage in variant.stages}
            draw(framebuffer, variant_sources(stages, variant.stem), variant.reflection, inputs)
        ctx.memory_barrier()
    finally:
        framebuffer.release()
        color.release()


def read_voxels(volume: Any, resolution: int) -> dict[str, np.ndarray]:
    """The voxelize pass's output as arrays indexed [x, y, z]: `albedo`, `normal` (decoded
    to [-1, 1]), `emission` (as a fraction of the emission scale), each (n, n, n, 3), and
    `count` (n, n, n): fragments averaged into each voxel's albedo (0: empty)."""
    n = resolution
    words = np.frombuffer(volume.read(), np.uint32).reshape(3 * n, n, n).transpose(2, 1, 0)
    parts = [(words >> shift) & 255 for shift in (0, 8, 16, 24)]
    data = np.stack(parts, axis=-1).astype(np.float64) / 255.0
    albedo, normal, emission = data[:, :, :n], data[:, :, n:2 * n], data[:, :, 2 * n:]
    return {"albedo": albedo[..., :3], "normal": normal[..., :3] * 2 - 1,
            "emission": emission[..., :3], "count": np.rint(albedo[..., 3] * 255).astype(int)}
