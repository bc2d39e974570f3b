"""One VCT frame on the GPU: voxelize -> inject -> mip-maps -> cone tracing -> upsampling.

`VctPipeline(scene, settings)` generates the scene's `voxelize` variants once and makes
the volumes; `run(buffers)` draws a frame's GI from the light pre-pass's G-buffer and
depth and its shadow map, and returns the full-resolution indirect light (the light
buffer's units: what a white surface shows) and ambient visibility, with the wall and
CPU time of each stage (glFinish after each, so the breakdown is real on llvmpipe, where
timer queries undercount).  Volumes (every mip level, rgb premultiplied radiance, a
opacity):

- base: N^3 with its isotropic mip chain (the `iso` mode's only volume);
- aniso (mode `aniso`): six (N/2)^3 volumes with mips, one per direction +x, -x, +y,
  -y, +z, -z: the first level made from the base, the others from their own direction;
- packed (mode `aniso`): the six copied in pairs into three (N, N/2, N/2) volumes, +x
  beside -x along x (likewise y, z), so the tracer picks a direction's volume by a
  coordinate offset instead of a branch.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shadergen.render.core.context import gl_context
from shadergen.render.core.scene_file import RenderScene
from shadergen.render.core.transforms import Camera
from shadergen.render.vct.programs import SHADERGEN, run
from shadergen.render.vct.settings import VctSettings, cone_axes
from shadergen.render.vct.voxelize import VoxelGrid, grid_for, voxelize, voxelize_variants

DIRECTIONS = ("PX", "NX", "PY", "NY", "PZ", "NZ")
PACKED = ("X", "Y", "Z")
MAX_LIGHTS = 8
STAGES = ("voxelize_ms", "inject_ms", "mip_ms", "trace_ms")


@dataclass
class FrameBuffers:
    """What the GI reads of a light pre-pass frame (arrays with row 0 at the top)."""

    depth: np.ndarray           # (H, W) window depth, 1 where nothing is drawn
    gbuffer: np.ndarray         # (H, W, 4) encoded normal + glossiness
    camera: Camera
    near: float
    far: float
    shadow: tuple[np.ndarray, np.ndarray] | None  # (depth map, light view-projection)


@dataclass
class GiResult:
    indirect: np.ndarray        # (H, W, 3)
    ao: np.ndarray              # (H, W), 1 = unoccluded
    times: dict[str, float] = field(default_factory=dict)


def _rows(matrix: np.ndarray) -> list[tuple[float, ...]]:
    return [tuple(float(v) for v in row) for row in matrix]


class VctPipeline:
    """The GL resources of one scene at one setting; reusable across frames."""

    def __init__(self, scene: RenderScene, settings: VctSettings,
                 translator: str = SHADERGEN, variants: dict[str, Any] | None = None) -> None:
        """`variants`: the scene's voxelize variants, when another pipeline made them."""
        from shadergen.render.truth.raytrace import scene_triangles

        self.ctx = ctx = gl_context()
        self.scene = scene
        self.settings = settings
        self.translator = translator
        self.grid: VoxelGrid = grid_for(scene_triangles(scene), settings.voxels)
        self.variants = variants if variants is not None else voxelize_variants(scene)
        n = settings.voxels
        self._keep: list[Any] = []
        self.voxels = self._keep_made(ctx.texture3d((n, n, 3 * n), 1, dtype="u4"))
        self.base = self._volume(n)
        self.aniso = ([self._volume(n // 2) for _ in DIRECTIONS]
                      if settings.mips == "aniso" else [])
        # the pairs +x/-x, +y/-y, +z/-z side by side along x, for the cone tracer
        self.packed = ([self._volume(n // 2, 2) for _ in PACKED]
                       if settings.mips == "aniso" else [])

    def _keep_made(self, made: Any) -> Any:
        self._keep.append(made)
        return made

    def _volume(self, size: int, across: int = 1) -> Any:
        """size^3 (times `across` along x) rgba32f with mips, trilinear, clamped to edge."""
        ctx = self.ctx
        volume = self._keep_made(ctx.texture3d((size * across, size, size), 4, dtype="f4"))
        volume.build_mipmaps()  # allocates every level; the compute passes fill them
        volume.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        volume.repeat_x = volume.repeat_y = volume.repeat_z = False
        return volume

    def release(self) -> None:
        for made in reversed(self._keep):
            made.release()
        self._keep.clear()

    def _buffer(self, rows: list[tuple[float, ...]], keep: list[Any]) -> Any:
        data = np.zeros((len(rows), 4), np.float32)
        for i, row in enumerate(rows):
            data[i, :len(row)] = row
        made = self.ctx.buffer(data.tobytes())
        keep.append(made)
        return made

    def _texture2d(self, array: np.ndarray, keep: list[Any]) -> Any:
        height, width = array.shape[:2]
        components = 1 if array.ndim == 2 else array.shape[2]
        made = self.ctx.texture((width, height), components,
                                np.ascontiguousarray(array, np.float32).tobytes(), dtype="f4")
        made.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        keep.append(made)
        return made

    # ------------------------------------------------------------ stages

    def inject(self, shadow: tuple[np.ndarray, np.ndarray] | None, keep: list[Any]) -> None:
        grid, n = self.grid, self.settings.voxels
        lights = self.scene.lights[:MAX_LIGHTS]
        vectors, colors = [], []
        for light in lights:
            color = np.asarray(light.color, float)
            if light.kind == "directional":
                to_light = -np.asarray(light.direction, float)
                vectors.append((*(to_light / np.linalg.norm(to_light)), 0.0))
                colors.append((*color, 1.0 if light.shadow else 0.0))
            else:
                vectors.append((*np.asarray(light.position, float), 1.0))
                colors.append((*color, float(light.range)))
        vectors += [(0.0, 0.0, 0.0, 0.0)] * (MAX_LIGHTS - len(vectors))
        colors += [(0.0, 0.0, 0.0, 0.0)] * (MAX_LIGHTS - len(colors))
        shadow_map = np.ones((1, 1), np.float32)
        view_proj = np.eye(4)
        size = 0.0
        bias = 0.0
        if shadow is not None:
            shadow_map, view_proj = shadow
            size = float(shadow_map.shape[0])
            # depth per world unit along the light: the shadow camera's z range
            scale = np.linalg.norm(view_proj[:3, 2]) * 0.5
            bias = float(1.0 * grid.voxel * scale)
        rows = [(*grid.origin, grid.voxel), (n, self.settings.emission_scale, len(lights), size),
                (bias, 1.0, 0.0, 0.0), *_rows(view_proj), *vectors, *colors]
        run(self.ctx, "inject.cs.hlsl", (n, n, n), self._buffer(rows, keep),
            {"shadowMap": self._texture2d(shadow_map, keep)},
            {"voxelData": (self.voxels, 0, "r32ui"), "radiance": (self.base, 0, "rgba32f")},
            translator=self.translator)

    def mips(self, keep: list[Any]) -> None:
        n = self.settings.voxels
        if self.settings.mips == "iso":
            level, size = 0, n // 2
            while size >= 1:
                run(self.ctx, "mip_iso.cs.hlsl", (size, size, size),
                    self._buffer([(size, level)], keep), {"source": self.base},
                    {"target": (self.base, level + 1, "rgba32f")}, translator=self.translator)
                level, size = level + 1, size // 2
        if self.settings.mips == "aniso":
            self.aniso_mips(keep)

    def aniso_mips(self, keep: list[Any]) -> None:
        """The six directional chains, by the optimised or the straightforward kernel."""
        n = self.settings.voxels
        if self.settings.aniso_kernel == "optimized":
            self._aniso_optimized(keep)
            return
        size, level = n // 2, 0
        while size >= 1:
            constants = self._buffer([(size, max(level - 1, 0))], keep)
            for k, volume in enumerate(self.aniso):
                run(self.ctx, "mip_aniso_simple.cs.hlsl", (size, size, size), constants,
                    {"source": self.base if level == 0 else volume},
                    {"target": (volume, level, "rgba32f")}, {"DIRECTION": k}, self.translator)
            size, level = size // 2, level + 1

    def _aniso_optimized(self, keep: list[Any]) -> None:
        """One dispatch per level for all six directions; the first level loads the base's
        eight children once for all six."""
        size, level = self.settings.voxels // 2, 0
        while size >= 1:
            first = level == 0
            sources = ({"sourcePX": self.base} if first else
                       {f"source{d}": v for d, v in zip(DIRECTIONS, self.aniso, strict=True)})
            targets = {f"target{d}": (v, level, "rgba32f")
                       for d, v in zip(DIRECTIONS, self.aniso, strict=True)}
            run(self.ctx, "mip_aniso.cs.hlsl", (size, size, size),
                self._buffer([(size, max(level - 1, 0))], keep), sources, targets,
                {"FROM_BASE": int(first)}, self.translator)
            size, level = size // 2, level + 1

    def pack(self, keep: list[Any]) -> None:
        """Every level of the six directional volumes into the three packed ones."""
        if not self.packed:
            return
        size, level = self.settings.voxels // 2, 0
        sources = {f"volume{d}": v for d, v in zip(DIRECTIONS, self.aniso, strict=True)}
        while size >= 1:
            targets = {f"packed{a}": (v, level, "rgba32f")
                       for a, v in zip(PACKED, self.packed, strict=True)}
            run(self.ctx, "pack.cs.hlsl", (size, size, size),
                self._buffer([(size, level)], keep), sources, targets,
                translator=self.translator)
            size, level = size // 2, level + 1

    def trace(self, frame: FrameBuffers, keep: list[Any]) -> tuple[np.ndarray, np.ndarray]:
        s, grid = self.settings, self.grid
        height, width = frame.depth.shape
        scale = s.resolution
        trace_size = (-(-width // scale), -(-height // scale))
        depth = self._texture2d(frame.depth, keep)
        gbuffer = self._texture2d(frame.gbuffer, keep)
        traced = self.ctx.texture(trace_size, 4, dtype="f4")
        keep.append(traced)
        traced.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        axes = cone_axes(s.cones, s.tan_half_aperture)
        levels = s.levels + 1
        aniso_levels = levels - 1 if s.mips == "aniso" else 0
        rows = [(*grid.origin, grid.voxel),
                (s.voxels, aniso_levels, levels, 1.0 if s.mips == "aniso" else 0.0),
                (*trace_size, width, height),
                (s.cones, s.tan_half_aperture, grid.extent * np.sqrt(3.0), s.ao_distance),
                (s.step, s.start, scale, s.footprint),
                *_rows(np.linalg.inv(frame.camera.view_proj)), *axes]
        textures: dict[str, Any] = {"depthTex": depth, "gbufferTex": gbuffer,
                                    "baseVolume": self.base}
        if self.packed:
            self.pack(keep)
            textures.update({f"packed{a}": v for a, v in zip(PACKED, self.packed, strict=True)})
        run(self.ctx, "trace.cs.hlsl", (*trace_size, 1), self._buffer(rows, keep), textures,
            {"traced": (traced, 0, "rgba32f")}, {"ANISO": int(bool(self.packed))},
            self.translator)
        full = self.ctx.texture((width, height), 4, dtype="f4")
        keep.append(full)
        rows = [(width, height, *trace_size),
                (frame.near, frame.far, scale, s.upsample_tolerance), (s.upsample_crease,)]
        run(self.ctx, "upsample.cs.hlsl", (width, height, 1), self._buffer(rows, keep),
            {"depthTex": depth, "gbufferTex": gbuffer, "traced": traced},
            {"upsampled": (full, 0, "rgba32f")},
            translator=self.translator)
        out = np.frombuffer(full.read(), np.float32).reshape(height, width, 4)
        return out[..., :3].copy(), out[..., 3].copy()

    # ------------------------------------------------------------ a frame

    def run(self, frame: FrameBuffers) -> GiResult:
        keep: list[Any] = []
        times: dict[str, float] = {}

        cpu = [time.process_time()]

        def timed(name: str, start: float) -> float:
            self.ctx.finish()
            now = time.perf_counter()
            times[name] = (now - start) * 1e3
            # the process's CPU time too: llvmpipe's threads run in it, and on a shared
            # machine it varies less than the wall clock
            cpu.append(time.process_time())
            times[name.replace("_ms", "_cpu_ms")] = (cpu[-1] - cpu[-2]) * 1e3
            return now

        try:
            start = time.perf_counter()
            voxelize(self.scene, self.variants, self.grid, self.settings.emission_scale,
                     self.voxels)
            start = timed("voxelize_ms", start)
            self.inject(frame.shadow, keep)
            start = timed("inject_ms", start)
            self.mips(keep)
            start = timed("mip_ms", start)
            indirect, ao = self.trace(frame, keep)
            timed("trace_ms", start)
        finally:
            for made in reversed(keep):
                made.release()
        times["ms"] = sum(times[k] for k in STAGES)
        times["cpu_ms"] = sum(times[k.replace("_ms", "_cpu_ms")] for k in STAGES)
        return GiResult(indirect, ao, times)

    def level_array(self, level: int, direction: int | None = None) -> np.ndarray:
        """(n, n, n, 4) one whole mip level, indexed [x, y, z] (read slice by slice)."""
        volume = self.base if direction is None else self.aniso[direction]
        size = max(volume.size[0] >> level, 1)
        slices = [self.slice(level, direction, (y + 0.5) / size) for y in range(size)]
        return np.stack(slices, axis=0).transpose(2, 0, 1, 3)  # [y][z][x] -> [x][y][z]

    def slice(self, level: int, direction: int | None = None, height: float = 0.5
              ) -> np.ndarray:
        """(n, n, 4) horizontal slice of one mip level at `height` (0..1 of the volume),
        rows from -z to +z, columns -x to +x: the base chain or a direction's."""
        volume = self.base if direction is None else self.aniso[direction]
        size = max(volume.size[0] >> level, 1)
        keep: list[Any] = []
        try:
            out = self.ctx.texture((size, size), 4, dtype="f4")
            keep.append(out)
            run(self.ctx, "slice.cs.hlsl", (size, size, 1),
                self._buffer([(size, level, min(int(height * size), size - 1), 0)], keep),
                {"volume": volume}, {"slice": (out, 0, "rgba32f")}, translator=self.translator)
            return np.frombuffer(out.read(), np.float32).reshape(size, size, 4).copy()
        finally:
            for made in reversed(keep):
                made.release()
