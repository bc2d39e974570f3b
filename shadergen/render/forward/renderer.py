"""The forward reference renderer: every object with the generated `forward` pass.

Opaque and alpha-tested objects first, then transparent ones alpha-blended on top
without depth writes; the pass's built-in lighting takes the first directional light
(no shadows).  A test compares it with the light pre-pass under default lighting.
"""

from __future__ import annotations

from typing import Any

from shadergen.render.core.draw import DrawState
from shadergen.render.core.frame import Frame
from shadergen.render.core.renderer import SceneRenderer, release
from shadergen.render.forward import RENDERER


class Forward(SceneRenderer):
    info = RENDERER

    def render(self) -> Frame:
        opaque, clear = self.split_transparent()
        keep: list[Any] = []
        try:
            color = self.targets([4], keep, clear=(*self.scene.background, 1.0))
            self.draw_pass("forward", self.camera, opaque, color.framebuffer)
            self.draw_pass("forward", self.camera, clear, color.framebuffer,
                           state=DrawState(blend=True, depth_write=False))
            return self.frame(color.color(0))
        finally:
            release(keep)
