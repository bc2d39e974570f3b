"""The light pre-pass reference renderer, driven by the generated shaders.

A frame, as in the seed's renderer:

1. shadow map: the generated `depth` pass of every opaque and alpha-tested object,
   drawn from the shadow-casting directional light (orthographic);
2. geometry pass 1: the generated `gbuffer` pass -> normal and glossiness, depth;
3. light accumulation (lighting.py) -> the light buffer;
4. geometry pass 2: the generated `material` pass, reading the light buffer;
5. transparent objects: the generated `forward` pass, alpha-blended on top;
6. Reinhard tone mapping and sRGB -> an 8-bit image (core/frame.py).

The albedo AOV is the material pass again with a white light buffer.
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

AOVS = RENDERER.aovs


class LightPrePass(SceneRenderer):
    info = RENDERER
    aovs = {"color": ("color", "hdr"), "normal": ("gbuffer", "unit"),
            "depth": ("depth", "depth"), "light": ("light", "hdr"),
            "albedo": ("albedo", "unit")}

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
            gbuffer = self.targets([4], keep)
            self.draw_pass("gbuffer", self.camera, opaque, gbuffer.framebuffer)
            targets["gbuffer"] = gbuffer.color(0)
            targets["depth"] = gbuffer.depth_image()

            self.progress("light accumulation")
            targets["light"] = accumulate(self.scene, self.camera, targets["gbuffer"],
                                          targets["depth"], shadow)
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
                           {"lightBuffer": TextureData("Texture2D", white)})
            targets["albedo"] = albedo.color(0)
        finally:
            release(keep)
        return self.frame(frame_color, targets)
