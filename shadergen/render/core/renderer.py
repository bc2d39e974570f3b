"""What every reference renderer shares: the scene's variants, its camera, drawing a pass
of generated shaders over objects, transparency, shadow maps and the finished frame.

A renderer (one subpackage per renderer: lpp, forward, ...) subclasses `SceneRenderer`,
sets `info` (its registry entry) and `aovs`, and writes `render() -> Frame` from these
parts; the GPU work all goes through the core's one draw path (draw.py).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import replace
from typing import Any, ClassVar

import numpy as np

from shadergen.render.core.context import gl_context, gl_strings
from shadergen.render.core.draw import DrawState, draw
from shadergen.render.core.frame import Frame
from shadergen.render.core.object_inputs import object_inputs
from shadergen.render.core.program import variant_sources
from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.core.scene_inputs import TextureData
from shadergen.render.core.targets import Targets
from shadergen.render.core.transforms import Camera, scene_camera, shadow_camera
from shadergen.render.core.variants import frame_variants
from shadergen.render.registry import RendererInfo


class SceneRenderer:
    """Draws one scene; variants are generated once and reused for every pass and frame."""

    info: ClassVar[RendererInfo]
    aovs: ClassVar[Mapping[str, tuple[str, str]]] = {"color": ("color", "hdr")}

    def __init__(self, scene: RenderScene, size: tuple[int, int],
                 progress: Callable[[str], None] | None = None,
                 options: Mapping[str, Any] | None = None) -> None:
        self.scene = scene
        self.size = size
        self.progress = progress or (lambda message: None)
        self.options = {o.key: o.default for o in self.info.options} | dict(options or {})
        from shadergen.render.gi import indirect_light

        self.gi = indirect_light(scene, self.options)
        if self.gi is not None:  # baked indirect light replaces the constant ambient term
            self.scene = scene = replace(scene, ambient=np.zeros(3))
        self.variants = frame_variants(scene, self.info,
                                       self.gi.substitutes if self.gi is not None else None)
        camera = scene.camera
        self.camera = scene_camera(camera.position, camera.target, camera.fov,
                                   size[0] / size[1], camera.near, camera.far)

    def render(self) -> Frame:
        raise NotImplementedError

    # ------------------------------------------------------------ parts of a frame

    def draw_pass(self, pass_name: str, camera: Camera, objects: Iterable[SceneObject],
                  framebuffer: Any, extra_textures: dict[str, TextureData] | None = None,
                  state: DrawState | None = None) -> None:
        """Every object that has a `pass_name` variant, in scene order; `extra_textures` win
        over the GI method's own per-object textures (its `dark` ones turn it off)."""
        for obj in objects:
            variant = self.variants.get(obj, pass_name)
            if variant is None:
                continue
            for part, textures, constants in self.parts(obj, variant.pass_name):
                inputs = object_inputs(self.scene, part, camera, variant.reflection, self.size,
                                       {**textures, **(extra_textures or {})}, constants)
                draw(framebuffer, variant_sources(variant.files, variant.stem),
                     variant.reflection, inputs, state)

    def parts(self, obj: SceneObject, pass_name: str) -> list[tuple[SceneObject, dict, dict]]:
        """The draws of `obj` in a pass: itself, or what the GI method makes of it (one per
        instance, with its own lightmap) in the passes the method substitutes."""
        if self.gi is not None and pass_name in self.gi.substitutes.values():
            return self.gi.parts(obj)
        return [(obj, {}, {})]

    def split_transparent(self) -> tuple[list[SceneObject], list[SceneObject]]:
        """(opaque and alpha-tested, transparent) by each surface's RenderType."""
        objects = self.scene.objects
        clear = [o for o in objects if self.variants.render_type(o) == "transparent"]
        return [o for o in objects if o not in clear], clear

    def targets(self, colors: list[int], keep: list[Any], size: tuple[int, int] | None = None,
                clear: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)) -> Targets:
        """float32 colour targets (components each) and a depth buffer, cleared."""
        made = Targets(gl_context(), size or self.size, colors, keep)
        made.framebuffer.clear(*clear, depth=1.0)
        return made

    def shadow_light(self):
        """The directional light that casts shadows, if any (the first one)."""
        return next((li for li in self.scene.lights if li.kind == "directional" and li.shadow),
                    None)

    def shadow_map(self, objects: Iterable[SceneObject], size: int
                   ) -> tuple[np.ndarray, np.ndarray] | None:
        """(depth, light view-projection) of the renderer's shadow pass from the shadow light."""
        light = self.shadow_light()
        if light is None or self.info.shadow_pass is None:
            return None
        camera = shadow_camera(light.direction, self.scene.bounds_center,
                               float(self.scene.bounds_radius))
        keep: list[Any] = []
        try:
            made = Targets(gl_context(), (size, size), [], keep)
            made.framebuffer.clear(depth=1.0)
            self.draw_pass(self.info.shadow_pass, camera, objects, made.framebuffer)
            return made.depth_image(), camera.view_proj
        finally:
            release(keep)

    def frame(self, color: np.ndarray, targets: dict[str, np.ndarray] | None = None) -> Frame:
        return Frame(color, targets or {}, gl_strings()[0], self.aovs)


def release(keep: list[Any]) -> None:
    """Release GL objects in reverse order of making."""
    for resource in reversed(keep):
        resource.release()
