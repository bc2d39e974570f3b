"""The forward reference renderer: every object with the generated `forward` pass.

Opaque and alpha-tested objects first, then transparent ones alpha-blended on top
without depth writes; the pass's built-in lighting takes every light of the scene
(ForwardLights, no shadows).  Tests compare it with the light pre-pass under default
lighting, with a sun and with a sun and a point light.

Ambient occlusion (`--ao METHOD` or the scene's `[ao]`, render/ssao): the pass adds
`ambientColor * albedo`, so by linearity the frame is drawn with and without the
ambient colour and the difference scaled by the visibility, computed from the light
pre-pass's G-buffer of the same scene (AOV `ao`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shadergen.render.core.draw import DrawState
from shadergen.render.core.frame import Frame
from shadergen.render.core.renderer import SceneRenderer, release
from shadergen.render.forward import RENDERER
from shadergen.render.ssao.apply import ao_target, chosen_method, scene_ao


class Forward(SceneRenderer):
    info = RENDERER
    aovs = {"color": ("color", "hdr"), "ao": ("ao", "unit")}

    def render(self) -> Frame:
        shape = (self.size[1], self.size[0])
        if chosen_method(self.scene, self.options["ao"]) is None:
            return self.frame(self._color(), {"ao": ao_target(None, shape)})
        from shadergen.render.lpp.renderer import LightPrePass

        self.progress("ambient occlusion")
        gbuffer, depth = LightPrePass(self.scene, self.size).geometry_buffers()
        visibility = scene_ao(self.scene, self.camera, gbuffer, depth, self.options["ao"])
        lit = self._color()
        ambient = self.scene.ambient
        self.scene.ambient = np.zeros(3)
        try:
            unlit = self._color()
        finally:
            self.scene.ambient = ambient
        color = unlit.copy()
        color[..., :3] += visibility[..., None] * (lit[..., :3] - unlit[..., :3])
        return self.frame(color, {"ao": ao_target(visibility, shape)})

    def _color(self) -> np.ndarray:
        opaque, clear = self.split_transparent()
        keep: list[Any] = []
        try:
            color = self.targets([4], keep, clear=(*self.scene.background, 1.0))
            self.draw_pass("forward", self.camera, opaque, color.framebuffer)
            self.draw_pass("forward", self.camera, clear, color.framebuffer,
                           state=DrawState(blend=True, depth_write=False))
            return color.color(0)
        finally:
            release(keep)
