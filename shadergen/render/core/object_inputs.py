"""A scene object's inputs for one variant: camera, object, lights and material constants,
its textures (or defaults a scene does not give) and its mesh, by the variant's reflection.

Every renderer binds objects this way, so every renderer's shaders see the same engine
constants (names as the engine include declares them).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.core.scene_inputs import Inputs, Mesh, TextureData, parse_type
from shadergen.render.core.scene_textures import fitted
from shadergen.render.core.transforms import Camera, bone_palette, world_matrix
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.toml_file import TomlFile


def object_constants(scene: RenderScene, obj: SceneObject, camera: Camera,
                     reflection: dict[str, Any], size: tuple[int, int],
                     extra: dict[str, Any] | None = None) -> dict[str, np.ndarray]:
    """Every cbuffer member the variant reads: camera, object, lights, material, and a
    renderer's own (`extra`, e.g. the lightmap reconstruction)."""
    world = world_matrix(obj.position, obj.rotation, obj.scale)
    values: dict[str, np.ndarray] = {
        "view": camera.view, "proj": camera.proj, "viewProj": camera.view_proj,
        "viewProjInv": np.linalg.inv(camera.view_proj),
        "cameraPos": camera.position, "time": np.array(scene.time),
        "renderTargetSizeInv": np.array([1 / size[0], 1 / size[1]]),
        "world": world, "worldInv": np.linalg.inv(world),
        "worldViewProj": world @ camera.view_proj,
        "bonePalette": bone_palette(obj.bend, obj.pivot_y),
        "ambientColor": np.asarray(scene.ambient, float),
    }
    # the forward pass's Lighting cbuffer: the first directional light, for lighting
    # functions that light with one light (ForwardLights below has every light)
    sun = next((li for li in scene.lights if li.kind == "directional"), None)
    if sun is not None:
        values["lightDirection"] = -np.asarray(sun.direction, float)
        values["lightColor"] = np.asarray(sun.color, float)
    else:
        values["lightDirection"] = np.array([0.0, 1.0, 0.0])
        values["lightColor"] = np.zeros(3)
    values.update(forward_lights(scene))
    values.update(extra or {})
    for param in reflection["material_parameters"]:
        if param["widget"] == "texture":
            continue
        values[param["name"]] = _material_value(param, obj.constants.get(param["name"]))
    for cbuffer in reflection["constant_buffers"]:  # anything else (user cbuffers): zero
        for member in cbuffer["members"]:
            if member["name"] not in values:
                values[member["name"]] = np.zeros(parse_type(member["type"]).shape)
    return {k: np.asarray(v, np.float64) for k, v in values.items()}


MAX_FORWARD_LIGHTS = 8  # the ForwardLights cbuffer's arrays (forward pass resources.hlsli)


def forward_lights(scene: RenderScene) -> dict[str, np.ndarray]:
    """The forward pass's ForwardLights cbuffer: every light of the scene (up to 8)."""
    vectors = np.zeros((MAX_FORWARD_LIGHTS, 4))
    colors = np.zeros((MAX_FORWARD_LIGHTS, 4))
    lights = scene.lights[:MAX_FORWARD_LIGHTS]
    for index, light in enumerate(lights):
        if light.kind == "point":
            vectors[index] = (*np.asarray(light.position, float), 1.0)
        else:
            direction = -np.asarray(light.direction, float)
            vectors[index] = (*(direction / np.linalg.norm(direction)), 0.0)
        colors[index] = (*np.asarray(light.color, float), light.range)
    return {"lightVectors": vectors, "lightColors": colors, "lightCount": np.array(len(lights))}


def object_inputs(scene: RenderScene, obj: SceneObject, camera: Camera,
                  reflection: dict[str, Any], size: tuple[int, int],
                  extra_textures: dict[str, TextureData] | None = None,
                  extra_constants: dict[str, Any] | None = None) -> Inputs:
    """Constants, textures (`extra_textures`: a renderer's own, e.g. the light buffer), mesh."""
    constants = object_constants(scene, obj, camera, reflection, size, extra_constants)
    textures = {t["name"]: _object_texture(scene, obj, t["name"], t["type"])
                for t in reflection["textures"]}
    textures.update(extra_textures or {})
    return Inputs(constants=constants, textures=textures, mesh=_mesh(obj, reflection),
                  size=size, seed=0, scene={})

def _object_texture(scene: RenderScene, obj: SceneObject, name: str, kind: str) -> TextureData:
    """The scene's texture as the shader declares it; the default where the scene gives none."""
    given = obj.textures.get(name)
    if given is None:
        return _default_texture(name, kind)
    texture = fitted(given, kind)
    if texture is None:
        form = {"Texture3D": "{ slices = [...] }", "Texture2DArray": "{ layers = [...] }"}.get(
            kind, "an image")
        raise CompileError(Diagnostic.error(
            f"texture '{name}' of {obj.key} is a {kind} in '{obj.surface.name}', but the scene "
            f"gives a {given.type}; give it as {form}", TomlFile(scene.path, "scene file").at(
                "textures")))
    return texture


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


