"""The render scene: the build's scene file (`shadergen/scene.py`) plus what drawing needs.

Beside `renderer`, `shadows`, `include_dirs` and the objects' `surface` and `mesh`,
a scene to render has (paths relative to the scene file; all keys checked, a bad
one is a diagnostic naming it and the file)::

    ambient = [0.05, 0.05, 0.06]
    background = [0.0, 0.0, 0.0]
    time = 0.0

    [camera]
    position = [0, 1.5, -4]
    target = [0, 1, 0]
    fov = 50            # degrees, vertical
    near = 0.1
    far = 30

    [[light]]
    type = "directional"          # or "point"
    direction = [0.3, -1, 0.4]    # directional: where the light travels
    color = [1, 1, 1]
    shadow = true                 # directional only
    # point: position = [x, y, z], range = 6

    [[object]]
    surface = "../seed.surf.hlsl"
    mesh = "static"               # static | skinned | instanced
    geometry = "box"              # plane | box | sphere | a path to an .obj file
    position = [0, 0, 0]
    rotation = [0, 0, 0]          # degrees about x, y, z
    scale = 1.0                   # or [x, y, z]
    constants = { glossiness = 40, tint = [1, 0, 0] }
    textures = { diffuseTex = "checker" }   # checker | noise | white | flat-normal | a PNG
    # or a table (scene_textures.py): { cube = [6 images] }, { equirect = IMAGE },
    # { layers = [...] } (Texture2DArray), { slices = [...] } (Texture3D); a plain image
    # bound to a TextureCube is read as an equirectangular panorama
    instances = [[0, 0, 0], [1, 0, 0]]      # instanced: one position each
    bend = 30                     # skinned: bone 1 bent by this many degrees
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.build.scene import OBJECT_KEYS, SCENE_KEYS
from shadergen.render.core.geometry import PRIMITIVES, load_obj
from shadergen.render.core.scene_inputs import TextureData
from shadergen.render.core.scene_textures import scene_texture
from shadergen.render.core.transforms import world_matrix
from shadergen.util.naming import MESH_TYPE_NAMES
from shadergen.util.toml_file import TomlFile

_CAMERA = {"position", "target", "fov", "near", "far"}
_LIGHT = {"type", "direction", "color", "shadow", "position", "range"}


@dataclass
class Camera:
    position: np.ndarray
    target: np.ndarray
    fov: float = 50.0
    near: float = 0.1
    far: float = 50.0


@dataclass
class Light:
    kind: str
    color: np.ndarray
    direction: np.ndarray = field(default_factory=lambda: np.array([0.0, -1.0, 0.0]))
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    range: float = 10.0
    shadow: bool = False


@dataclass
class SceneObject:
    key: str
    surface: Path
    mesh: str
    geometry: dict[str, np.ndarray]
    position: np.ndarray
    rotation: np.ndarray
    scale: np.ndarray
    constants: dict[str, Any]
    textures: dict[str, TextureData]
    instances: list[np.ndarray]
    bend: float
    pivot_y: float
    keywords: tuple[str, ...] = ()  # the surface's keywords it enables
    keywords_line: int = 0          # which `keywords` line of the file (diagnostics)


@dataclass
class RenderScene:
    path: Path
    camera: Camera
    lights: list[Light]
    objects: list[SceneObject]
    include_dirs: list[Path]
    ambient: np.ndarray
    background: tuple[float, float, float]
    time: float
    bounds_center: np.ndarray
    bounds_radius: float


class _Reader(TomlFile):
    """The scene's TOML, with the typed reads a render scene needs."""

    def __init__(self, path: Path) -> None:
        super().__init__(path, "scene file")

    def vector(self, table: dict, key: str, size: int, default=None) -> np.ndarray:
        value = table.get(key, default)
        if isinstance(value, int | float) and size == 3 and key == "scale":
            value = [value] * 3
        if not isinstance(value, list) or len(value) != size or \
                not all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            raise self.fail(f"'{key}' must be a list of {size} numbers", key)
        return np.asarray(value, float)

    def number(self, table: dict, key: str, default: float, low: float | None = None,
               high: float | None = None) -> float:
        value = table.get(key, default)
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise self.fail(f"'{key}' must be a number", key)
        if (low is not None and value < low) or (high is not None and value > high):
            raise self.fail(f"'{key}' = {value} is out of range [{low}, {high}]", key)
        return float(value)


def load_render_scene(path: Path) -> RenderScene:
    reader = _Reader(path)
    data = reader.load()
    reader.check_keys(data, SCENE_KEYS, "the scene file")
    base = path.parent
    camera_table = data.get("camera")
    if not isinstance(camera_table, dict):
        raise reader.fail("a scene to render needs a [camera] table", "camera")
    reader.check_keys(camera_table, _CAMERA, "[camera]")
    camera = Camera(reader.vector(camera_table, "position", 3),
                    reader.vector(camera_table, "target", 3),
                    reader.number(camera_table, "fov", 50.0, 1.0, 170.0),
                    reader.number(camera_table, "near", 0.1, 1e-4, None),
                    reader.number(camera_table, "far", 50.0, 1e-3, None))
    if camera.far <= camera.near:
        raise reader.fail("'far' must be greater than 'near'", "far")
    lights = []
    for table in data.get("light", []):
        reader.check_keys(table, _LIGHT, "[[light]]")
        kind = table.get("type")
        if kind not in ("directional", "point"):
            raise reader.fail("each [[light]] needs type = \"directional\" or \"point\"", "type")
        light = Light(kind, reader.vector(table, "color", 3, [1.0, 1.0, 1.0]))
        if kind == "directional":
            light.direction = reader.vector(table, "direction", 3)
            if np.linalg.norm(light.direction) < 1e-9:
                raise reader.fail("'direction' must not be zero", "direction")
            shadow = table.get("shadow", False)
            if not isinstance(shadow, bool):
                raise reader.fail("'shadow' must be true or false", "shadow")
            light.shadow = shadow
        else:
            light.position = reader.vector(table, "position", 3)
            light.range = reader.number(table, "range", 10.0, 1e-3, None)
        lights.append(light)
    objects = []
    keyword_lines = 0
    for number, table in enumerate(data.get("object", [])):
        reader.check_keys(table, OBJECT_KEYS, "[[object]]")
        objects.append(_object(reader, base, table, number))
        if "keywords" in table:
            keywords = table["keywords"]
            if not isinstance(keywords, list) or not all(isinstance(k, str) for k in keywords):
                raise reader.fail("'keywords' must be a list of strings", "keywords")
            objects[-1].keywords = tuple(keywords)
            objects[-1].keywords_line = keyword_lines
            keyword_lines += 1
    if not objects:
        raise reader.fail("a scene needs at least one [[object]]", "object")
    include_dirs = [base / d for d in data.get("include_dirs", [])]
    points = np.concatenate([_world_points(o) for o in objects])
    center = (points.min(axis=0) + points.max(axis=0)) / 2
    radius = float(np.max(np.linalg.norm(points - center, axis=1))) + 1e-3
    background = tuple(reader.vector(data, "background", 3, [0.0, 0.0, 0.0]))
    return RenderScene(path, camera, lights, objects, include_dirs,
                       reader.vector(data, "ambient", 3, [0.03, 0.03, 0.03]), background,
                       reader.number(data, "time", 0.0), center, radius)


def _object(reader: _Reader, base: Path, table: dict, number: int) -> SceneObject:
    if "surface" not in table or "mesh" not in table:
        raise reader.fail("each [[object]] needs 'surface' and 'mesh'", "object")
    surface = base / table["surface"]
    if not surface.is_file():
        raise reader.fail(f"no such surface file: '{table['surface']}'", "surface")
    mesh = table["mesh"]
    if mesh not in MESH_TYPE_NAMES:
        raise reader.fail(f"unknown mesh type '{mesh}'; known: {', '.join(MESH_TYPE_NAMES)}",
                          "mesh")
    geometry_name = table.get("geometry", "box")
    if not isinstance(geometry_name, str):
        raise reader.fail("'geometry' must be a primitive name or an .obj path", "geometry")
    if geometry_name in PRIMITIVES:
        geometry = PRIMITIVES[geometry_name]()
    else:
        obj_path = base / geometry_name
        if not obj_path.is_file():
            raise reader.fail(f"'geometry' = '{geometry_name}' is neither a primitive "
                              f"({', '.join(PRIMITIVES)}) nor an existing .obj file", "geometry")
        try:
            geometry = load_obj(obj_path)
        except (ValueError, IndexError) as error:
            raise reader.fail(f"cannot read '{geometry_name}': {error}", "geometry") from None
    constants = table.get("constants", {})
    if not isinstance(constants, dict):
        raise reader.fail("'constants' must be a table", "constants")
    textures = {}
    for name, value in (table.get("textures") or {}).items():
        textures[name] = scene_texture(value, name, base,
                                       lambda message: reader.fail(message, "textures"))
    instances = []
    if mesh == "instanced":
        for entry in table.get("instances", [[0.0, 0.0, 0.0]]):
            if not isinstance(entry, list) or len(entry) != 3:
                raise reader.fail("'instances' must be a list of [x, y, z] positions",
                                  "instances")
            instances.append(np.asarray(entry, float) + reader.vector(table, "position", 3,
                                                                         [0, 0, 0]))
    y = geometry["position"][:, 1]
    return SceneObject(
        key=f"object{number}", surface=surface, mesh=mesh, geometry=geometry,
        position=reader.vector(table, "position", 3, [0, 0, 0]),
        rotation=reader.vector(table, "rotation", 3, [0, 0, 0]),
        scale=reader.vector(table, "scale", 3, [1, 1, 1]), constants=constants,
        textures=textures, instances=instances,
        bend=reader.number(table, "bend", 0.0, -180.0, 180.0),
        pivot_y=float((y.min() + y.max()) / 2))


def _world_points(obj: SceneObject) -> np.ndarray:

    positions = obj.instances or [obj.position]
    points = []
    for position in positions:
        world = world_matrix(position, obj.rotation, obj.scale)
        p = np.concatenate([obj.geometry["position"], np.ones((len(obj.geometry["position"]),
                                                               1))], axis=1) @ world
        points.append(p[:, :3])
    return np.concatenate(points)
