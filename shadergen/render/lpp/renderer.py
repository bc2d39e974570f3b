"""The light pre-pass reference renderer, driven by the generated shaders.

A frame, as in the seed's renderer:

1. shadow map: the generated `depth` pass of every opaque and alpha-tested object,
   drawn from the shadow-casting directional light (orthographic);
2. geometry pass 1: the generated `gbuffer` pass -> normal and glossiness, depth;
3. light accumulation: Blinn-Phong of every light from normal, glossiness and the
   position rebuilt from depth, directional shadows with 3x3 PCF and slope-scaled
   bias -> the light buffer (rgb: ambient + diffuse light, a: specular intensity).
   This is renderer code, not a surface pass, so it is numpy over the read-back
   G-buffer rather than hand-written GLSL;
4. geometry pass 2: the generated `material` pass, reading the light buffer;
5. transparent objects: the generated `forward` pass, alpha-blended on top;
6. Reinhard tone mapping and sRGB -> an 8-bit image.

`render_forward` draws the same scene with the `forward` pass only (its built-in
lighting takes the first directional light): the second path a test compares.
All GPU work goes through the render harness's `draw` (reflection-driven bindings).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.render.core.harness import draw, gl_context
from shadergen.render.core.scene_file import Light, RenderScene, SceneObject
from shadergen.render.core.scene_inputs import Inputs, Mesh, TextureData, parse_type
from shadergen.render.core.transforms import (
    Camera,
    bone_palette,
    look_at,
    orthographic,
    perspective,
    world_matrix,
)

AOVS = ("color", "normal", "depth", "light", "albedo")
SHADOW_SIZE = 256


@dataclass
class Frame:
    """Every target of one frame, for AOVs and for checking (no NaN/Inf anywhere)."""

    color: np.ndarray                 # linear HDR, (h, w, 4)
    targets: dict[str, np.ndarray] = field(default_factory=dict)
    renderer: str = ""

    def image(self, aov: str = "color") -> np.ndarray:
        """8-bit sRGB (h, w, 3) of an AOV."""
        if aov == "color":
            rgb = self.color[..., :3]
            rgb = rgb / (1.0 + rgb)  # Reinhard
        elif aov == "normal":
            rgb = self.targets["gbuffer"][..., :3]
        elif aov == "depth":
            d = self.targets["depth"]
            covered = d < 1.0
            low = d[covered].min() if covered.any() else 0.0
            rgb = np.repeat(np.where(covered, 1 - (d - low) / max(1 - low, 1e-6), 0)[..., None],
                            3, axis=-1)
        elif aov == "light":
            rgb = self.targets["light"][..., :3]
            rgb = rgb / (1.0 + rgb)
        elif aov == "albedo":
            rgb = self.targets["albedo"][..., :3]
        else:
            raise ValueError(f"unknown AOV '{aov}'; known: {', '.join(AOVS)}")
        rgb = np.clip(rgb, 0.0, 1.0)
        srgb = np.where(rgb <= 0.0031308, rgb * 12.92, 1.055 * rgb ** (1 / 2.4) - 0.055)
        return (srgb * 255 + 0.5).astype(np.uint8)


# ---------------------------------------------------------------- the frame


class Renderer:
    """Draws one scene; variants are generated once and reused for every pass and frame."""

    def __init__(self, scene: RenderScene, size: tuple[int, int],
                 progress: Callable[[str], None] | None = None) -> None:
        self.scene = scene
        self.size = size
        self.progress = progress or (lambda message: None)
        self.variants = _variants(scene)
        camera = scene.camera
        focal = 1.0 / np.tan(np.radians(camera.fov) / 2)
        self.camera = Camera(look_at(camera.position, camera.target),
                              perspective(focal, size[0] / size[1], camera.near, camera.far),
                              camera.position)

    # ------------------------------------------------------------ constants

    def _constants(self, obj: SceneObject, camera: Camera,
                   reflection: dict[str, Any]) -> dict[str, np.ndarray]:
        """Every cbuffer member the variant reads: camera, object, lights, material."""
        world = world_matrix(obj.position, obj.rotation, obj.scale)
        values: dict[str, np.ndarray] = {
            "view": camera.view, "proj": camera.proj, "viewProj": camera.view_proj,
            "viewProjInv": np.linalg.inv(camera.view_proj),
            "cameraPos": camera.position, "time": np.array(self.scene.time),
            "renderTargetSizeInv": np.array([1 / self.size[0], 1 / self.size[1]]),
            "world": world, "worldInv": np.linalg.inv(world),
            "worldViewProj": world @ camera.view_proj,
            "bonePalette": bone_palette(obj.bend, obj.pivot_y),
            "ambientColor": np.asarray(self.scene.ambient, float),
        }
        # the forward pass's Lighting cbuffer: the first directional light
        sun = next((li for li in self.scene.lights if li.kind == "directional"), None)
        if sun is not None:
            values["lightDirection"] = -np.asarray(sun.direction, float)
            values["lightColor"] = np.asarray(sun.color, float)
        else:
            values["lightDirection"] = np.array([0.0, 1.0, 0.0])
            values["lightColor"] = np.zeros(3)
        for param in reflection["material_parameters"]:
            if param["widget"] == "texture":
                continue
            values[param["name"]] = _material_value(param, obj.constants.get(param["name"]))
        for cbuffer in reflection["constant_buffers"]:  # anything else (user cbuffers): zero
            for member in cbuffer["members"]:
                if member["name"] not in values:
                    values[member["name"]] = np.zeros(parse_type(member["type"]).shape)
        return {k: np.asarray(v, np.float64) for k, v in values.items()}

    def _inputs(self, obj: SceneObject, reflection, camera: Camera,
                extra_textures: dict[str, TextureData] | None = None) -> Inputs:
        constants = self._constants(obj, camera, reflection)
        textures = {t["name"]: obj.textures.get(t["name"]) or _default_texture(t["name"],
                                                                                  t["type"])
                    for t in reflection["textures"]}
        textures.update(extra_textures or {})
        return Inputs(constants=constants, textures=textures, mesh=_mesh(obj, reflection),
                      size=self.size, seed=0, scene={})

    # ------------------------------------------------------------ passes

    def _draw_pass(self, pass_name: str, camera: Camera, size, objects, framebuffer,
                   extra_textures=None, blend: bool = False, depth_write: bool = True) -> None:
        for obj in objects:
            variant = self.variants.get((obj.key, pass_name))
            if variant is None:
                continue
            stem = variant.stem
            files = variant.files
            inputs = self._inputs(obj, variant.reflection, camera, extra_textures)
            inputs.size = size
            draw(framebuffer, files[f"{stem}.vs.glsl"], files.get(f"{stem}.ps.glsl"),
                 variant.reflection, inputs, blend=blend, depth_write=depth_write)

    def render(self) -> Frame:
        ctx = gl_context()
        width, height = self.size
        opaque, clear = self._split_transparent()
        targets: dict[str, np.ndarray] = {}

        self.progress("shadow map")
        shadow = self._shadow_map(opaque)

        self.progress("geometry pass 1 (gbuffer)")
        gbuffer = ctx.texture((width, height), 4, dtype="f4")
        depth = ctx.depth_texture((width, height))
        fbo = ctx.framebuffer([gbuffer], depth)
        fbo.clear(0, 0, 0, 0, depth=1.0)
        self._draw_pass("gbuffer", self.camera, self.size, opaque, fbo)
        targets["gbuffer"] = _read(gbuffer, width, height, 4)
        targets["depth"] = _read(depth, width, height, 1)[..., 0]

        self.progress("light accumulation")
        targets["light"] = self._accumulate(targets["gbuffer"], targets["depth"], shadow)
        light_texture = {"lightBuffer": TextureData("Texture2D", targets["light"])}

        self.progress("geometry pass 2 (material)")
        color = ctx.texture((width, height), 4, dtype="f4")
        depth2 = ctx.depth_texture((width, height))
        fbo2 = ctx.framebuffer([color], depth2)
        fbo2.clear(*self.scene.background, 1.0, depth=1.0)
        self._draw_pass("material", self.camera, self.size, opaque, fbo2, light_texture)
        if clear:
            self.progress("transparent objects (forward)")
            self._draw_pass("forward", self.camera, self.size, clear, fbo2, blend=True,
                            depth_write=False)
        frame_color = _read(color, width, height, 4)

        self.progress("albedo")
        white = np.zeros((height, width, 4), np.float32)
        white[..., :3] = 1.0
        albedo = ctx.texture((width, height), 4, dtype="f4")
        depth3 = ctx.depth_texture((width, height))
        fbo3 = ctx.framebuffer([albedo], depth3)
        fbo3.clear(0, 0, 0, 0, depth=1.0)
        self._draw_pass("material", self.camera, self.size, opaque, fbo3,
                        {"lightBuffer": TextureData("Texture2D", white)})
        targets["albedo"] = _read(albedo, width, height, 4)
        for resource in (gbuffer, depth, fbo, color, depth2, fbo2, albedo, depth3, fbo3):
            resource.release()
        return Frame(frame_color, targets, ctx.info["GL_RENDERER"])

    def render_forward(self) -> Frame:
        """The same scene through the `forward` pass only (no shadows)."""
        ctx = gl_context()
        width, height = self.size
        color = ctx.texture((width, height), 4, dtype="f4")
        depth = ctx.depth_texture((width, height))
        fbo = ctx.framebuffer([color], depth)
        fbo.clear(*self.scene.background, 1.0, depth=1.0)
        opaque, clear = self._split_transparent()
        self._draw_pass("forward", self.camera, self.size, opaque, fbo)
        self._draw_pass("forward", self.camera, self.size, clear, fbo, blend=True,
                        depth_write=False)
        result = _read(color, width, height, 4)
        for resource in (color, depth, fbo):
            resource.release()
        return Frame(result, {}, ctx.info["GL_RENDERER"])

    def _split_transparent(self) -> tuple[list[SceneObject], list[SceneObject]]:
        """(opaque and alpha-tested, transparent) by each surface's RenderType."""
        def transparent(obj: SceneObject) -> bool:
            variant = self.variants.get((obj.key, "forward"))
            return variant is not None and \
                variant.reflection["render_state"]["type"] == "transparent"
        objects = self.scene.objects
        return [o for o in objects if not transparent(o)], [o for o in objects if transparent(o)]

    # ------------------------------------------------------------ shadows and light

    def _shadow_camera(self, light: Light) -> Camera:
        center = np.asarray(self.scene.bounds_center, float)
        radius = float(self.scene.bounds_radius)
        direction = np.asarray(light.direction, float)
        direction = direction / np.linalg.norm(direction)
        eye = center - direction * radius * 2
        view = look_at(eye, center, up=(0.0, 0.0, 1.0) if abs(direction[1]) > 0.99
                       else (0.0, 1.0, 0.0))
        return Camera(view, orthographic(2 * radius, 2 * radius, radius * 0.5, radius * 3.5),
                       eye)

    def _shadow_map(self, objects) -> tuple[np.ndarray, np.ndarray] | None:
        light = next((li for li in self.scene.lights
                      if li.kind == "directional" and li.shadow), None)
        if light is None:
            return None
        ctx = gl_context()
        camera = self._shadow_camera(light)
        depth = ctx.depth_texture((SHADOW_SIZE, SHADOW_SIZE))
        fbo = ctx.framebuffer(depth_attachment=depth)
        fbo.clear(depth=1.0)
        self._draw_pass("depth", camera, (SHADOW_SIZE, SHADOW_SIZE), objects, fbo)
        shadow = _read(depth, SHADOW_SIZE, SHADOW_SIZE, 1)[..., 0]
        fbo.release()
        depth.release()
        return shadow, camera.view_proj

    def _accumulate(self, gbuffer: np.ndarray, depth: np.ndarray, shadow) -> np.ndarray:
        height, width = depth.shape
        covered = depth < 1.0
        normal = gbuffer[..., :3] * 2.0 - 1.0
        normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-8)
        gloss = np.maximum(gbuffer[..., 3] * 255.0, 1.0)
        world = _positions(depth, np.linalg.inv(self.camera.view_proj))
        view = self.camera.position - world
        view /= np.maximum(np.linalg.norm(view, axis=-1, keepdims=True), 1e-8)
        light = np.zeros((height, width, 4))
        light[..., :3] = self.scene.ambient
        for source in self.scene.lights:
            if source.kind == "directional":
                to_light = np.broadcast_to(-np.asarray(source.direction, float), world.shape)
                to_light = to_light / np.linalg.norm(to_light, axis=-1, keepdims=True)
                attenuation = np.ones((height, width))
            else:
                offset = np.asarray(source.position, float) - world
                distance = np.linalg.norm(offset, axis=-1)
                to_light = offset / np.maximum(distance[..., None], 1e-8)
                attenuation = np.clip(1.0 - distance / source.range, 0.0, 1.0) ** 2
            ndl = np.clip(np.sum(normal * to_light, axis=-1), 0.0, 1.0)
            half = to_light + view
            half /= np.maximum(np.linalg.norm(half, axis=-1, keepdims=True), 1e-8)
            specular = np.clip(np.sum(normal * half, axis=-1), 0, 1) ** gloss * ndl
            visible = attenuation
            if source.kind == "directional" and source.shadow and shadow is not None:
                visible = visible * _shadowed(world, ndl, *shadow)
            color = np.asarray(source.color, float)
            light[..., :3] += color * (ndl * visible)[..., None]
            light[..., 3] += specular * visible * float(color @ [0.2126, 0.7152, 0.0722])
        light[~covered] = 0.0
        return light.astype(np.float32)


def _positions(depth: np.ndarray, view_proj_inv: np.ndarray) -> np.ndarray:
    """World positions from depth (GL window depth of D3D clip z: z_ndc = 2 d - 1)."""
    height, width = depth.shape
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2
    xs, ys = np.meshgrid(x, y)
    clip = np.stack([xs, ys, 2.0 * depth - 1.0, np.ones_like(xs)], axis=-1)
    world = clip @ view_proj_inv
    return world[..., :3] / world[..., 3:4]


def _shadowed(world: np.ndarray, ndl: np.ndarray, shadow: np.ndarray,
              light_view_proj: np.ndarray) -> np.ndarray:
    """Fraction lit: 3x3 PCF with a slope-scaled bias (steeper -> larger)."""
    clip = np.concatenate([world, np.ones(world.shape[:-1] + (1,))], axis=-1) @ light_view_proj
    ndc = clip[..., :3] / clip[..., 3:4]
    size = shadow.shape[0]
    u = (ndc[..., 0] * 0.5 + 0.5) * size
    v = (0.5 - ndc[..., 1] * 0.5) * size
    depth = 0.5 * ndc[..., 2] + 0.5
    slope = np.sqrt(np.maximum(1.0 - ndl ** 2, 0.0)) / np.maximum(ndl, 0.05)
    bias = 0.0015 + 0.003 * np.minimum(slope, 10.0)
    lit = np.zeros_like(depth)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            iu = np.clip((u + dx).astype(int), 0, size - 1)
            iv = np.clip((v + dy).astype(int), 0, size - 1)
            lit += (depth - bias <= shadow[iv, iu])
    outside = (u < 0) | (u >= size) | (v < 0) | (v >= size)
    return np.where(outside, 1.0, lit / 9.0)


def _read(texture, width: int, height: int, components: int) -> np.ndarray:
    data = np.frombuffer(texture.read(), dtype=np.float32).reshape(height, width, components)
    return data[::-1].copy()


def _material_value(param: dict[str, Any], given) -> np.ndarray:
    if given is not None:
        return np.asarray(given, float)
    if param["default"] is not None:
        return np.asarray(param["default"], float)
    shape = parse_type(param["type"]).shape
    if param["min"] is not None and param["max"] is not None:
        return np.full(shape, (param["min"] + param["max"]) / 2)
    if param["widget"] == "color":
        return np.full(shape, 0.8)
    return np.full(shape, 0.5 if param["type"] != "bool" else 0.0)


_DEFAULT_SHAPES = {"Texture2D": (8, 8, 4), "TextureCube": (6, 8, 8, 4),
                   "Texture2DArray": (2, 8, 8, 4), "Texture3D": (4, 4, 4, 4)}


def _default_texture(name: str, kind: str = "Texture2D") -> TextureData:
    """A texture the scene does not give: white, a flat normal map, mid-grey heights."""
    lowered = name.lower()
    texels = np.ones(_DEFAULT_SHAPES.get(kind, (8, 8, 4)), np.float32)
    if kind != "Texture2D":
        texels[..., :3] = 0.5
        return TextureData(kind, texels)
    if "normal" in lowered:
        texels[..., :3] = (0.5, 0.5, 1.0)
    elif "height" in lowered or "occlusion" in lowered or "dirt" in lowered:
        texels[..., :3] = 0.5
        if "dirt" in lowered:
            texels[..., 3] = 0.0
    return TextureData("Texture2D", texels)


def _mesh(obj: SceneObject, reflection: dict[str, Any]) -> Mesh:
    vertex = {}
    instance = {}
    worlds = np.array([world_matrix(p, obj.rotation, obj.scale) for p in obj.instances]) \
        if obj.instances else np.array([world_matrix(obj.position, obj.rotation, obj.scale)])
    for attribute in reflection["vertex_attributes"]:
        name = attribute["name"]
        if attribute["rate"] == "instance":
            column = int(name[-1])
            instance[name] = np.ascontiguousarray(worlds[:, :, column], np.float32)
        else:
            vertex[name] = obj.geometry[name]
    return Mesh(vertex, instance, obj.geometry["indices"], len(worlds) if instance else 1)


def _variants(scene: RenderScene) -> dict[tuple[str, str], Any]:
    """The four passes' variants of every object, generated once per (surface, mesh)."""
    from shadergen.build.driver import generate
    from shadergen.codegen.passes import discover_passes

    found = discover_passes()
    out: dict[tuple[str, str], Any] = {}
    cache: dict[tuple[Path, str], list] = {}
    for obj in scene.objects:
        key = (obj.surface, obj.mesh)
        if key not in cache:
            variants, diagnostics = generate(obj.surface, [found[p] for p in
                                                           ("gbuffer", "material", "forward",
                                                            "depth")],
                                             [obj.mesh], scene.include_dirs,
                                             targets=("hlsl", "glsl"))
            errors = [d for d in diagnostics if d.severity.value == "error"]
            if errors:
                from shadergen.util.diagnostics import CompileError

                raise CompileError(errors)
            cache[key] = variants
        for variant in cache[key]:
            out[(obj.key, variant.pass_name)] = variant
    return out
