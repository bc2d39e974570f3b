"""The light pre-pass reference renderer, driven by the generated shaders.

A frame, as in the seed's renderer:

1. shadow map: the generated `depth` pass of every opaque and alpha-tested object,
   drawn from the shadow-casting directional light (orthographic);
2. geometry pass 1: the generated `gbuffer` pass -> normal and glossiness, depth;
3. light accumulation (lighting.py) -> the light buffer; with ambient occlusion
   (`--ao METHOD` or the scene's `[ao]`, render/ssao) its ambient term times the
   visibility (AOV `ao`);
4. geometry pass 2: the generated `material` pass, reading the light buffer;
5. transparent objects: the generated `forward` pass, alpha-blended on top;
6. Reinhard tone mapping and sRGB -> an 8-bit image (core/frame.py).

With `--gi vct` (render/vct) the voxel cone traced indirect light is added to the light
buffer's rgb after step 2, and its occupancy AO takes the ambient term's visibility
when no SSAO method runs (AOVs `indirect`, `ao`, `voxels`).  With `--gi lightmap`
(render/gi.py) the material pass is `material-lightmap`, adding each object's baked
indirect light, and the scene's ambient term is zero.

The albedo AOV is the material pass again with a white light buffer (and, with
`--gi lightmap`, dark lightmaps).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shadergen.render.core.draw import DrawState
from shadergen.render.core.frame import Frame
from shadergen.render.core.renderer import SceneRenderer, release
from shadergen.render.core.scene_inputs import TextureData
from shadergen.render.lpp import RENDERER
from shadergen.render.lpp.lighting import accumulate
from shadergen.render.ssao.apply import ao_target, scene_ao

AOVS = RENDERER.aovs


class LightPrePass(SceneRenderer):
    info = RENDERER
    aovs = {"color": ("color", "hdr"), "normal": ("gbuffer", "unit"),
            "depth": ("depth", "depth"), "light": ("light", "hdr"),
            "albedo": ("albedo", "unit"), "ao": ("ao", "unit"),
            "indirect": ("indirect", "hdr"), "voxels": ("voxels", "hdr")}

    def render(self) -> Frame:
        width, height = self.size
        opaque, clear = self.split_transparent()
        targets: dict[str, np.ndarray] = {}
        keep: list[Any] = []
        try:
            self.progress("shadow map")
            shadow = self.shadow_map(opaque, self.options["shadow_size"])
            if shadow is not None:  # for --check-finite: every target is in the frame
                targets["shadow"] = shadow[0]

            self.progress("geometry pass 1 (gbuffer)")
            targets["gbuffer"], targets["depth"] = self.geometry_buffers(opaque)

            self.progress("ambient occlusion")
            visibility = scene_ao(self.scene, self.camera, targets["gbuffer"], targets["depth"],
                                  self.options["ao"])
            targets["ao"] = ao_target(visibility, targets["depth"].shape)

            indirect = None
            if self.options["gi"] == "vct":
                self.progress("global illumination (voxel cone tracing)")
                gi, targets["voxels"] = self.voxel_cone_tracing(targets, shadow)
                indirect = gi.indirect
                if visibility is None:
                    visibility = np.where(targets["depth"] < 1.0, gi.ao, 1.0)
                    targets["ao"] = ao_target(visibility, targets["depth"].shape)
            else:
                targets["voxels"] = np.zeros((height, width, 4), np.float32)
            covered = (targets["depth"] < 1.0)[..., None]
            targets["indirect"] = np.where(covered, indirect, 0.0).astype(np.float32) \
                if indirect is not None else np.zeros((height, width, 3), np.float32)

            self.progress("light accumulation")
            targets["light"] = accumulate(self.scene, self.camera, targets["gbuffer"],
                                          targets["depth"], shadow, visibility)
            targets["light"][..., :3] += targets["indirect"]
            light_texture = {"lightBuffer": TextureData("Texture2D", targets["light"])}

            self.progress("geometry pass 2 (material)")
            color = self.targets([4], keep, clear=(*self.scene.background, 1.0))
            self.draw_pass("material", self.camera, opaque, color.framebuffer, light_texture)
            if clear:
                self.progress("transparent objects (forward)")
                self.draw_pass("forward", self.camera, clear, color.framebuffer,
                               state=DrawState(blend=True, depth_write=False))
            frame_color = color.color(0)

            self.progress("albedo")
            white = np.zeros((height, width, 4), np.float32)
            white[..., :3] = 1.0
            albedo = self.targets([4], keep)
            self.draw_pass("material", self.camera, opaque, albedo.framebuffer,
                           {"lightBuffer": TextureData("Texture2D", white),
                            **(self.gi.dark if self.gi is not None else {})})
            targets["albedo"] = albedo.color(0)
        finally:
            release(keep)
        return self.frame(frame_color, targets)

    def voxel_cone_tracing(self, targets: dict[str, np.ndarray], shadow):
        """The GI of this frame (render/vct) and the `voxels` inspection AOV."""
        from shadergen.render.vct.inspect import slices_mosaic
        from shadergen.render.vct.pipeline import FrameBuffers, VctPipeline
        from shadergen.render.vct.settings import VctSettings

        pipeline = VctPipeline(self.scene, VctSettings(voxels=self.options["voxels"]))
        try:
            camera = self.scene.camera
            gi = pipeline.run(FrameBuffers(targets["depth"], targets["gbuffer"], self.camera,
                                           camera.near, camera.far, shadow))
            return gi, slices_mosaic(pipeline, self.size, float(camera.target[1]))
        finally:
            pipeline.release()

    def geometry_buffers(self, objects=None) -> tuple[np.ndarray, np.ndarray]:
        """The `gbuffer` pass: (encoded normal + glossiness (H, W, 4), window depth (H, W))."""
        if objects is None:
            objects = self.split_transparent()[0]
        keep: list[Any] = []
        try:
            gbuffer = self.targets([4], keep)
            self.draw_pass("gbuffer", self.camera, objects, gbuffer.framebuffer)
            return gbuffer.color(0), gbuffer.depth_image()
        finally:
            release(keep)
