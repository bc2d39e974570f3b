"""Deterministic random inputs for drawing one generated shader variant.

Two GLSL translations of the same variant can only be compared pixel for pixel if
they see exactly the same inputs, and a comparison only means something if those
inputs make the shader do real work: geometry on screen, sane transforms, no
constant that zeroes everything.  `make_inputs` derives all of it from the
variant's reflection and a seed, so the same (reflection, seed) gives the same
bytes in every process.  Every value has its own random stream keyed by its name,
so adding a member to a cbuffer does not change the values of the others.

Conventions are HLSL's, as in the generated shaders: row vectors
(`mul(float4(p, 1), worldViewProj)`), `M[row][col]`, D3D clip space (z in [0, 1]).
Values are kept in HLSL terms here (a float4x4 is a 4x4 array indexed [row, col]);
how they reach a GL program is bindings.py's business.
"""

from __future__ import annotations

import math
import re
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shadergen.frontend.type_names import SCALAR_KINDS
from shadergen.render.core.transforms import perspective
from shadergen.semantics.types import MatrixType, ScalarType, VectorType, numeric_type_by_name

Reflection = Mapping[str, Any]

GRID_QUADS = 8            # the test mesh is GRID_QUADS x GRID_QUADS quads
GRID_EXTENT = 0.8         # object-space half size of the grid
BONES = 64                # bonePalette entries; boneIndices stay below this
TEXTURE_SIZE = 16         # 2D and array textures are TEXTURE_SIZE^2
SMALL_TEXTURE_SIZE = 8    # cube faces and 3D textures are SMALL_TEXTURE_SIZE per side
ARRAY_LAYERS = 4
CAMERA_DISTANCE = 3.0     # the camera looks along +z at the origin from about this far
NEAR, FAR = 0.5, 10.0
FOCAL = 3.4               # cot(fov / 2): the grid fills most of the viewport
_64_BIT = frozenset({"double", "float64_t", "int64_t", "uint64_t"})


# ------------------------------------------------------------------ value types

@dataclass(frozen=True)
class ValueType:
    """A reflected member or attribute type: `float3`, `float4x4`, `float2[3]`, `bool`.

    `shape` is the numpy shape of one value in HLSL terms: () for a scalar,
    (n,) for a vector, (rows, cols) for a matrix, with the array size in front.
    """

    kind: str                # 'float', 'int', 'uint' or 'bool'
    rows: int                # vectors and scalars: 1
    cols: int                # components (vectors), columns (matrices), 1 for scalars
    matrix: bool
    array: int | None        # element count, or None when not an array

    @property
    def element_shape(self) -> tuple[int, ...]:
        if self.matrix:
            return (self.rows, self.cols)
        return (self.cols,) if self.cols > 1 or self.rows > 1 else ()

    @property
    def shape(self) -> tuple[int, ...]:
        return ((self.array,) if self.array is not None else ()) + self.element_shape

    @property
    def dtype(self) -> np.dtype:
        """How a component is stored: 32-bit, bool as uint 0/1 (as in a cbuffer)."""
        return np.dtype({"float": "<f4", "int": "<i4"}.get(self.kind, "<u4"))

    @property
    def components(self) -> int:
        return self.rows * self.cols


_ARRAY = re.compile(r"^(\w+)((?:\[\d+\])+)$")


def parse_type(spelling: str) -> ValueType:
    """'float2[3]' -> ValueType; ValueError for structs, 64-bit and non-numeric types.  An
    array of arrays ('float[3][2]') is its flat array: in a cbuffer every element starts a
    register either way, so both lay out alike."""
    array = None
    match = _ARRAY.match(spelling)
    if match:
        spelling, array = match.group(1), math.prod(int(n) for n in re.findall(
            r"\d+", match.group(2)))
    found = numeric_type_by_name(spelling)
    if found is None:
        raise ValueError(f"unsupported type '{spelling}' (only numeric scalars, vectors, "
                         "matrices and arrays of them)")
    scalar = found if isinstance(found, ScalarType) else found.scalar
    if scalar.name in _64_BIT:
        raise ValueError(f"64-bit type '{spelling}' is not supported")
    kind = SCALAR_KINDS[scalar.name]
    if isinstance(found, MatrixType):
        return ValueType(kind, found.rows, found.cols, True, array)
    if isinstance(found, VectorType):
        return ValueType(kind, 1, found.size, False, array)
    return ValueType(kind, 1, 1, False, array)


# ------------------------------------------------------------------ the inputs

@dataclass
class TextureData:
    """One texture's texels, float32 RGBA in [0, 1].

    Shapes: Texture2D (h, w, 4); Texture2DArray (layers, h, w, 4);
    TextureCube (6, h, w, 4) in GL face order +x -x +y -y +z -z; Texture3D (d, h, w, 4).
    """

    type: str
    data: np.ndarray


@dataclass
class Mesh:
    """An indexed triangle list; attribute arrays are keyed by reflection name.

    `vertex` arrays are (vertex count, components), `instance` arrays
    (instance_count, components), with the reflected component type.
    """

    vertex: dict[str, np.ndarray]
    instance: dict[str, np.ndarray]
    indices: np.ndarray          # uint32, three per triangle
    instance_count: int          # 1 when there are no per-instance attributes


@dataclass
class Inputs:
    """Everything a draw of one variant reads, apart from the shaders themselves."""

    constants: dict[str, np.ndarray]   # cbuffer member name -> value (ValueType.shape)
    textures: dict[str, TextureData]
    mesh: Mesh
    size: tuple[int, int]              # (width, height) of the render targets
    seed: int
    scene: dict[str, np.ndarray] = field(default_factory=dict)  # the engine matrices used


def _rng(seed: int, key: str) -> np.random.Generator:
    return np.random.default_rng([seed, zlib.crc32(key.encode("utf-8"))])


# ------------------------------------------------------------------ the camera and the object

def _rotation(rng: np.random.Generator, max_angle: float) -> np.ndarray:
    """A random 3x3 rotation by at most `max_angle` radians (row-vector convention)."""
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    angle = rng.uniform(-max_angle, max_angle)
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    column_form = np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)
    return column_form.T


def _affine(rotation: np.ndarray, translation: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """Row-vector affine: rows 0-2 the scaled rotation, row 3 the translation."""
    m = np.eye(4)
    m[:3, :3] = rotation * scale
    m[3, :3] = translation
    return m


def make_scene(seed: int, size: tuple[int, int] = (64, 64)) -> dict[str, np.ndarray]:
    """The engine's per-frame and per-object values, consistent with each other.

    The object (`world`) is turned a little and moved a little; the camera sits at
    about (0, 0, -CAMERA_DISTANCE) looking along +z, so the grid in the object's
    z = 0 plane faces it and fills most of the viewport.
    """
    rng = _rng(seed, "scene")
    world = _affine(_rotation(rng, 0.3), rng.uniform(-0.05, 0.05, 3), rng.uniform(0.95, 1.05))
    camera = np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), -CAMERA_DISTANCE])
    view = _affine(np.eye(3), -camera)
    proj = perspective(FOCAL, size[0] / size[1], NEAR, FAR)
    view_proj = view @ proj
    return {
        "world": world,
        "worldInv": np.linalg.inv(world),
        "worldViewProj": world @ view_proj,
        "view": view,
        "viewInv": np.linalg.inv(view),
        "proj": proj,
        "projInv": np.linalg.inv(proj),
        "viewProj": view_proj,
        "viewProjInv": np.linalg.inv(view_proj),
        "cameraPos": camera,
        "renderTargetSize": np.array([size[0], size[1]], dtype=np.float64),
        "renderTargetSizeInv": 1.0 / np.array([size[0], size[1]], dtype=np.float64),
        "time": np.array(rng.uniform(0.0, 10.0)),
    }


def bone_palette(seed: int, count: int = BONES) -> np.ndarray:
    """`count` near-identity rigid transforms (row-vector 4x4s): small turns and shifts."""
    rng = _rng(seed, "bonePalette")
    return np.stack([_affine(_rotation(rng, 0.15), rng.uniform(-0.05, 0.05, 3))
                     for _ in range(count)])


# ------------------------------------------------------------------ constants

def _material_ranges(reflection: Reflection) -> dict[str, tuple[float, float]]:
    ranges = {}
    for parameter in reflection.get("material_parameters") or ():
        low, high = parameter.get("min"), parameter.get("max")
        if low is not None and high is not None and high >= low:
            ranges[parameter["name"]] = (float(low), float(high))
    return ranges


def _random_value(name: str, value_type: ValueType, rng: np.random.Generator,
                  value_range: tuple[float, float] | None) -> np.ndarray:
    shape = value_type.shape
    if value_type.kind == "bool":
        return rng.integers(0, 2, size=shape).astype(value_type.dtype)
    if value_type.kind in ("int", "uint"):
        low, high = value_range if value_range is not None else (0, 3)
        return rng.integers(int(np.ceil(low)), int(np.floor(high)) + 1,
                            size=shape).astype(value_type.dtype)
    if value_type.matrix:
        # identity plus noise: transforms that keep things roughly where they are
        noise = rng.uniform(-0.25, 0.25, size=shape)
        return np.eye(value_type.rows, value_type.cols) + noise
    if value_range is not None:
        return rng.uniform(*value_range, size=shape)
    lowered = name.lower()
    if "dir" in lowered or "offset" in lowered:
        return rng.uniform(-1.0, 1.0, size=shape)
    return rng.uniform(0.0, 1.0, size=shape)


def _engine_value(name: str, value_type: ValueType, scene: Mapping[str, np.ndarray],
                  seed: int) -> np.ndarray | None:
    if name == "bonePalette" and value_type.matrix and value_type.array is not None \
            and value_type.element_shape == (4, 4):
        return bone_palette(seed, value_type.array)
    value = scene.get(name)
    if value is None or value_type.kind != "float":
        return None
    if value.shape == value_type.shape:
        return value
    if value.ndim == 1 and value_type.shape and len(value_type.shape) == 1:
        out = np.zeros(value_type.shape)   # e.g. cameraPos declared as a float4: w = 0
        count = min(len(value), value_type.shape[0])
        out[:count] = value[:count]
        return out
    return None


def make_constants(reflection: Reflection, seed: int,
                   size: tuple[int, int] = (64, 64)) -> dict[str, np.ndarray]:
    """A value for every member of every reflected cbuffer, used or not."""
    scene = make_scene(seed, size)
    ranges = _material_ranges(reflection)
    constants: dict[str, np.ndarray] = {}
    for cbuffer in reflection.get("constant_buffers") or ():
        for member in cbuffer["members"]:
            name = member["name"]
            value_type = parse_type(member["type"])
            value = _engine_value(name, value_type, scene, seed)
            if value is None:
                value = _random_value(name, value_type, _rng(seed, "constant:" + name),
                                      ranges.get(name))
            constants[name] = np.asarray(value, dtype=value_type.dtype).reshape(value_type.shape)
    return constants


# ------------------------------------------------------------------ the mesh

def _grid(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Jittered grid positions in the z = 0 plane, its uvs in [0, 1], its indices."""
    n = GRID_QUADS + 1
    u, v = np.meshgrid(np.linspace(0.0, 1.0, n), np.linspace(0.0, 1.0, n))
    uv = np.stack([u.ravel(), v.ravel()], axis=1)
    cell = 2 * GRID_EXTENT / GRID_QUADS
    position = np.zeros((n * n, 3))
    position[:, 0] = (uv[:, 0] * 2 - 1) * GRID_EXTENT
    position[:, 1] = (1 - uv[:, 1] * 2) * GRID_EXTENT
    position[:, :2] += rng.uniform(-0.15, 0.15, (n * n, 2)) * cell   # never folds a quad
    position[:, 2] = rng.uniform(-0.05, 0.05, n * n)
    indices = []
    for row in range(GRID_QUADS):
        for col in range(GRID_QUADS):
            a = row * n + col
            b, c, d = a + 1, a + n, a + n + 1
            indices += [a, b, c, b, d, c]
    return position, uv, np.array(indices, dtype=np.uint32)


def _normalized(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _vertex_attribute(name: str, value_type: ValueType, count: int, rng: np.random.Generator,
                      grid: Mapping[str, np.ndarray]) -> np.ndarray:
    components = value_type.cols
    lowered = name.lower()
    if value_type.kind in ("int", "uint", "bool"):
        high = BONES if "bone" in lowered or "blendindices" in lowered else 4
        return rng.integers(0, high, size=(count, components))
    if lowered.startswith("position"):
        base = grid["position"]
    elif lowered.startswith("normal"):
        base = _normalized(np.array([0.0, 0.0, -1.0]) + rng.uniform(-0.3, 0.3, (count, 3)))
    elif lowered.startswith("tangent"):
        tangent = _normalized(np.array([1.0, 0.0, 0.0]) + rng.uniform(-0.3, 0.3, (count, 3)))
        sign = np.where(rng.random(count) < 0.5, -1.0, 1.0)[:, None]
        base = np.concatenate([tangent, sign], axis=1)
    elif lowered.startswith("uv") or lowered.startswith("texcoord"):
        base = grid["uv"] * 2.0 + rng.uniform(-0.5, 0.5, 2)
    elif "weight" in lowered:
        weights = rng.uniform(0.05, 1.0, (count, components))
        base = weights / weights.sum(axis=1, keepdims=True)
    else:   # colours and anything else
        base = rng.uniform(0.0, 1.0, (count, components))
    out = np.zeros((count, components))
    used = min(components, base.shape[1])
    out[:, :used] = base[:, :used]
    if lowered.startswith("position") and components == 4:
        out[:, 3] = 1.0
    return out


INSTANCE_OFFSETS = np.array([[0.0, 0.0, 0.0], [-0.25, 0.2, 0.4], [0.2, -0.15, 0.8]])


def instance_worlds(seed: int, count: int = len(INSTANCE_OFFSETS)) -> np.ndarray:
    """(count, 4, 4) row-vector world matrices: the scene's world, shifted per instance.

    Each instance is also pushed further from the camera so overlapping instances
    are far apart in depth and the depth test never hinges on rounding.
    """
    world = make_scene(seed)["world"]
    rng = _rng(seed, "instances")
    worlds = []
    for offset in INSTANCE_OFFSETS[:count]:
        m = world @ _affine(_rotation(rng, 0.1), offset)
        worlds.append(m)
    return np.stack(worlds)


def make_mesh(reflection: Reflection, seed: int) -> Mesh:
    """The grid with every reflected vertex attribute, and instance data if any."""
    rng = _rng(seed, "mesh")
    position, uv, indices = _grid(rng)
    grid = {"position": position, "uv": uv}
    count = len(position)
    vertex: dict[str, np.ndarray] = {}
    instance: dict[str, np.ndarray] = {}
    worlds = instance_worlds(seed)
    for attribute in reflection.get("vertex_attributes") or ():
        name = attribute["name"]
        value_type = parse_type(attribute["type"])
        if value_type.matrix or value_type.array is not None:
            raise ValueError(f"vertex attribute '{name}': type '{attribute['type']}' "
                             "is not a scalar or vector")
        if attribute.get("rate") == "instance":
            match = re.fullmatch(r"instanceWorld(\d)", name)
            if match and value_type.kind == "float":
                # instanceWorldK = column K of the affine world matrix (rows 0-3)
                column = worlds[:, :, int(match.group(1))]
                data = np.zeros((len(worlds), value_type.cols))
                data[:, :min(4, value_type.cols)] = column[:, :value_type.cols]
            else:
                data = _vertex_attribute(name, value_type, len(worlds),
                                         _rng(seed, "instance:" + name), grid)
            instance[name] = np.ascontiguousarray(data, dtype=value_type.dtype)
        else:
            data = _vertex_attribute(name, value_type, count, _rng(seed, "vertex:" + name), grid)
            vertex[name] = np.ascontiguousarray(data, dtype=value_type.dtype)
    return Mesh(vertex, instance, indices, len(worlds) if instance else 1)


# ------------------------------------------------------------------ textures

_TEXTURE_SHAPES = {
    "Texture2D": (TEXTURE_SIZE, TEXTURE_SIZE, 4),
    "Texture2DArray": (ARRAY_LAYERS, TEXTURE_SIZE, TEXTURE_SIZE, 4),
    "TextureCube": (6, SMALL_TEXTURE_SIZE, SMALL_TEXTURE_SIZE, 4),
    "Texture3D": (SMALL_TEXTURE_SIZE, SMALL_TEXTURE_SIZE, SMALL_TEXTURE_SIZE, 4),
}


def make_textures(reflection: Reflection, seed: int) -> dict[str, TextureData]:
    """Random float32 RGBA texels in [0, 1] for every reflected texture."""
    textures = {}
    for texture in reflection.get("textures") or ():
        kind = texture["type"]
        if kind not in _TEXTURE_SHAPES:
            raise ValueError(f"texture '{texture['name']}': type '{kind}' is not supported "
                             f"(only {', '.join(sorted(_TEXTURE_SHAPES))})")
        data = _rng(seed, "texture:" + texture["name"]).random(_TEXTURE_SHAPES[kind])
        textures[texture["name"]] = TextureData(kind, data.astype(np.float32))
    return textures


def make_inputs(reflection: Reflection, seed: int = 0,
                size: tuple[int, int] = (64, 64)) -> Inputs:
    """All inputs for one draw of the variant `reflection` describes, from `seed`."""
    return Inputs(constants=make_constants(reflection, seed, size),
                  textures=make_textures(reflection, seed),
                  mesh=make_mesh(reflection, seed),
                  size=size, seed=seed, scene=make_scene(seed, size))
