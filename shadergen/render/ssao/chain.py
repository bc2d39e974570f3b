"""The AO chain on the GPU: [prepare ->] AO kernel -> [blur] -> upsample.

The blur is the separable bilateral one (x, y passes) or, with `blur_box`, a 4x4 box in
one pass (the gtao-fast kernel's own 2x2 quad means plus four reads with `blur_quads`).

Inputs are the light pre-pass's G-buffer as arrays (window depth and encoded world
normals, row 0 at the top as the renderer reads them back); they are uploaded to
textures once, then `run()` draws the passes and `timed()` measures them with GL
timer queries (GPU time of the whole chain per frame).  Targets are float32; the
chain's output is full-resolution visibility (1 = unoccluded).

A method's layout knobs change what the chain costs, not what it computes (tested
to the 16-bit rounding): `positions` "prepared" has a prepare pass write view
positions and normals (RGBA32F each), "direct" has the kernels and the blur rebuild
them from the full-resolution depth and G-buffer texels that pass would copy (no
prepare pass), "view-z" has a prepare pass write view z (R32F, x and y rebuilt
from the texel) and the normals; `half_float` makes the AO
targets RG16F and the output R16F (llvmpipe writes 32-bit float targets several
times slower); `gather` has the bilateral upsampling read its four AO texels with
two gathers.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from typing import Any

import numpy as np

from shadergen.render.core.context import gl_context
from shadergen.render.core.transforms import Camera
from shadergen.render.ssao.methods import KERNELS, AoMethod, AoParameters
from shadergen.render.ssao.programs import SHADERGEN, bind, program


@dataclass
class ChainInputs:
    """What the chain reads: window depth (H, W), G-buffer (H, W, 4), the camera."""

    depth: np.ndarray
    gbuffer: np.ndarray
    camera: Camera
    near: float
    far: float


def constants(size: tuple[int, int], ao_size: tuple[int, int], method: AoMethod,
              parameters: AoParameters, inputs: ChainInputs) -> bytes:
    """The `SsaoConstants` cbuffer: eleven float4s, in the order common.hlsli declares them."""
    (width, height), (ao_width, ao_height) = size, ao_size
    far_start, far_end = parameters.far_range()
    view = inputs.camera.view
    px, py = inputs.camera.proj[0, 0], inputs.camera.proj[1, 1]
    q = inputs.far / (inputs.far - inputs.near)
    rows = [
        (width, height, 1 / width, 1 / height),
        (ao_width, ao_height, 1 / ao_width, 1 / ao_height),
        (inputs.camera.proj[0, 0], inputs.camera.proj[1, 1], inputs.near, inputs.far),
        (parameters.radius, parameters.max_radius_screen * ao_height,
         parameters.min_radius_pixels, method.scale),
        (far_start, far_end, 0, 0),
        (parameters.blur_tolerance, 2, 0, 0),
        (*view[:3, 0], 0), (*view[:3, 1], 0), (*view[:3, 2], 0),
        (inputs.near * q / 2, (q + 1) / 2, 0, 0),
        (2 / (width * px), 2 / (height * py), (1 / width - 1) / px, (1 / height - 1) / py),
    ]
    return np.asarray(rows, np.float32).tobytes()


class AoChain:
    """The GL resources of one method at one size; reusable across frames."""

    def __init__(self, method: AoMethod, parameters: AoParameters, inputs: ChainInputs,
                 translator: str = SHADERGEN) -> None:
        self.ctx = ctx = gl_context()
        self.method = method
        self.translator = translator
        height, width = inputs.depth.shape
        self.size = (width, height)
        scale = method.scale
        self.ao_size = ao_size = (-(-width // scale), -(-height // scale))
        self._resources: list[Any] = []

        def texture(size, components, data=None, dtype="f4"):
            made = ctx.texture(size, components, data, dtype=dtype)
            made.filter = (ctx.NEAREST, ctx.NEAREST)
            made.repeat_x = made.repeat_y = False   # gathers clamp at the edges
            self._resources.append(made)
            return made

        def target(*attachments):
            made = ctx.framebuffer(color_attachments=list(attachments))
            self._resources.append(made)
            return made

        # GL's texel order has row 0 at the bottom: flip the top-first arrays
        gl_depth = np.ascontiguousarray(inputs.depth[::-1], np.float32)
        gl_gbuffer = np.ascontiguousarray(inputs.gbuffer[::-1], np.float32)
        self.textures = {
            "depthTexture": texture(self.size, 1, gl_depth.tobytes()),
            "gbufferTexture": texture(self.size, 4, gl_gbuffer.tobytes()),
            "positionTexture": texture(ao_size, 4),
            "normalTexture": texture(ao_size, 4, dtype="f2" if method.half_float else "f4"),
            "viewDepthTexture": texture(ao_size, 1),
        }
        self._dtype = "f2" if method.half_float else "f4"
        # (visibility, view depth); the depth only where a blur or bilateral upsampling reads it
        channels = 2 if method.blur or method.bilateral_upsample else 1
        self._ao = texture(ao_size, channels, dtype=self._dtype)
        # the box blur's output: its depth only where the bilateral upsampling reads it
        box_only = method.blur and method.blur_box and not method.bilateral_upsample
        self._ao_other = texture(ao_size, 1 if box_only else channels, dtype=self._dtype)
        self._output = texture(self.size, 1, dtype=self._dtype)
        self._constants = ctx.buffer(constants(self.size, ao_size, method, parameters, inputs))
        self._resources.append(self._constants)
        self._passes = self._build_passes(target)

    def _build_passes(self, target) -> list[tuple[Any, Any, dict[str, Any], Any]]:
        """(program, framebuffer, textures, vertex array) in draw order."""
        m = self.method
        t = self.textures
        source = {"depthTexture": t["depthTexture"], "gbufferTexture": t["gbufferTexture"]}
        prepared = {"positionTexture": t["positionTexture"], "normalTexture": t["normalTexture"]}
        view_z = {"viewDepthTexture": t["viewDepthTexture"], "normalTexture": t["normalTexture"]}
        geometry = {"prepared": prepared, "direct": source, "view-z": view_z}[m.positions]
        steps = {"prepared": [("prepare.ps.hlsl", m.pass_defines(),
                               target(t["positionTexture"], t["normalTexture"]), source)],
                 "direct": [],
                 "view-z": [("prepare_depth.ps.hlsl",
                             {"PREPARE_NORMALS": int(m.needs_normals()), **m.pass_defines()},
                             target(t["viewDepthTexture"],
                                    *[t["normalTexture"]] * m.needs_normals()), source)],
                 }[m.positions]
        steps.append((KERNELS[m.kernel], m.kernel_defines(), target(self._ao), geometry))
        blurred = self._ao
        if m.blur and m.blur_box:
            blurred = self._ao_other
            steps.append(("blur_quads.ps.hlsl" if m.quad_average() else "blur_box.ps.hlsl",
                          {"KEEP_DEPTH": int(m.bilateral_upsample), **m.pass_defines()},
                          target(blurred),
                          {"aoTexture": self._ao}))
        elif m.blur:
            steps += [
                ("blur.ps.hlsl", {"BLUR_AXIS": axis, "BLUR_PLANE": int(m.blur_plane),
                                  **m.pass_defines()}, target(written),
                 {"aoTexture": read, **geometry})
                for axis, read, written in ((0, self._ao, self._ao_other),
                                            (1, self._ao_other, self._ao))]
        upsample = {"UPSAMPLE_NEAREST": int(not m.bilateral_upsample),
                    "UPSAMPLE_GATHER": int(m.gather), **m.pass_defines()}
        self._blurred = blurred
        steps.append(("upsample.ps.hlsl", upsample, target(self._output),
                      {"aoTexture": blurred, "depthTexture": t["depthTexture"]}))
        passes = []
        self.pass_names = []
        for pixel, defines, framebuffer, textures in steps:
            linked = program(self.ctx, pixel, defines, self.translator)
            vao = self.ctx.vertex_array(linked, [])
            self._resources.append(vao)
            passes.append((linked, framebuffer, textures, vao))
            axis = {0: " x", 1: " y"}.get(defines.get("BLUR_AXIS"), "")
            self.pass_names.append(pixel.removesuffix(".ps.hlsl") + axis)
        return passes

    def run(self) -> None:
        """Draw every pass once."""
        for index in range(len(self._passes)):
            self._draw(index)

    def _draw(self, index: int) -> None:
        ctx = self.ctx
        ctx.disable(ctx.DEPTH_TEST | ctx.BLEND | ctx.CULL_FACE)
        linked, framebuffer, textures, vao = self._passes[index]
        framebuffer.use()
        bind(linked, self._constants, textures)
        vao.render(ctx.TRIANGLES, vertices=3)

    def profile(self, frames: int = 5) -> list[dict[str, Any]]:
        """Per pass, medians over `frames` of each drawn alone and finished: GPU (timer
        query), wall and CPU milliseconds -- where the chain's time goes."""
        import time

        self.run()
        self.ctx.finish()
        query = self.ctx.query(time=True)
        found: list[list[tuple[float, float, float]]] = [[] for _ in self._passes]
        for _ in range(frames):
            for index in range(len(self._passes)):
                start, cpu = time.perf_counter(), time.process_time()
                with query:
                    self._draw(index)
                self.ctx.finish()
                found[index].append((query.elapsed / 1e6, (time.perf_counter() - start) * 1e3,
                                     (time.process_time() - cpu) * 1e3))
        return [{"pass": name, **{key: statistics.median(t[column] for t in times)
                                  for column, key in enumerate(("ms", "wall_ms", "cpu_ms"))}}
                for name, times in zip(self.pass_names, found, strict=True)]

    def timed(self, frames: int = 7, warmup: int = 2) -> list[float]:
        """GPU milliseconds of the whole chain, one per frame, after `warmup` frames."""
        for _ in range(warmup):
            self.run()
        self.ctx.finish()
        times = []
        query = self.ctx.query(time=True)
        for _ in range(frames):
            with query:
                self.run()
            times.append(query.elapsed / 1e6)
        return times

    def wall(self, frames: int = 7) -> list[tuple[float, float]]:
        """(wall, CPU) milliseconds of the chain drawn and finished (glFinish), one per frame.

        On llvmpipe a timer query's end is stamped before the last draws are shaded,
        so the GPU time undercounts; the wall time includes them (and the CPU's draw
        submission, which is small beside them here).  The CPU time is this process's
        (llvmpipe's rasteriser threads run in it): the work itself, which other
        processes on a shared machine do not stretch as they stretch the wall time.
        """
        import time

        self.ctx.finish()
        times = []
        for _ in range(frames):
            start, cpu = time.perf_counter(), time.process_time()
            self.run()
            self.ctx.finish()
            times.append(((time.perf_counter() - start) * 1e3, (time.process_time() - cpu) * 1e3))
        return times

    def median_ms(self, frames: int = 7) -> float:
        return statistics.median(self.timed(frames))

    def result(self) -> np.ndarray:
        """(H, W) visibility, row 0 at the top."""
        width, height = self.size
        data = np.frombuffer(self._output.read(), self._dtype).reshape(height, width)
        return data[::-1].astype(np.float32)

    def ao_target(self) -> np.ndarray:
        """(h, w) AO-resolution output of the last pass before upsampling, row 0 at the top."""
        width, height = self.ao_size
        data = np.frombuffer(self._ao.read(), self._dtype).reshape(height, width,
                                                                   self._ao.components)
        return data[::-1, :, 0].astype(np.float32)

    def release(self) -> None:
        for resource in reversed(self._resources):
            resource.release()
        self._resources.clear()


def run_chain(method: AoMethod, parameters: AoParameters, inputs: ChainInputs,
              translator: str = SHADERGEN) -> np.ndarray:
    """One frame of `method`: full-resolution visibility (H, W), row 0 at the top."""
    chain = AoChain(method, parameters, inputs, translator)
    try:
        chain.run()
        return chain.result()
    finally:
        chain.release()
