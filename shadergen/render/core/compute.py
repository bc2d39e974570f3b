"""Compute dispatch on the harness's GL context: seeded resources in, written resources out.

A translated compute shader's bindings (`codegen.translate`) say which cbuffers,
textures, images and storage buffers it uses.  `seeded_resources` fills each from
a seed (floats in [-1, 1] for buffers and float images, small integers for
integer ones, texels in [0, 1]); `dispatch` binds them to a program by *name*,
so the same resources feed shadergen's GLSL and SPIRV-Cross's translation of the
same HLSL (SPIRV-Cross keeps the HLSL names of images and buffer instances and
spells combined samplers `SPIRV_Cross_Combined<texture><sampler>`), runs it, and
reads back every image and writable buffer.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from shadergen.render.core.buffer_textures import BufferTexture, point_at, texel_format
from shadergen.render.core.constants import cbuffer_bytes, plain_uniform_bytes
from shadergen.render.core.context import gl_context
from shadergen.render.core.scene_inputs import parse_type

_SPIRV_CROSS_DUMMY = "SPIRV_Cross_DummySampler"


class ComputeError(Exception):
    """The program and its bindings disagree (a resource without a binding, ...)."""


@dataclass
class ComputeResources:
    """One dispatch's inputs, keyed by HLSL name."""

    constants: dict[str, np.ndarray] = field(default_factory=dict)
    textures: dict[str, np.ndarray] = field(default_factory=dict)   # float32 (.., h, w, 4)
    images: dict[str, np.ndarray] = field(default_factory=dict)     # (.., h, w, channels)
    buffers: dict[str, np.ndarray] = field(default_factory=dict)    # uint32 words


def image_kind(glsl_type: str) -> str:
    """`image2D` for `image2D`, `uimage2D`, `iimage2D`."""
    return re.sub(r"^[iu](?=image)", "", glsl_type)


def _image_shape(image: Mapping[str, Any], size: int) -> tuple[int, ...]:
    channels = {"r": 1, "rg": 2, "rgba": 4}[re.match(r"[a-z]+", image["format"]).group(0)]
    dims = {"image1D": 1, "image2D": 2, "image3D": 3, "image1DArray": 2,
            "image2DArray": 3}[image_kind(image["type"])]
    depth = 4 if dims == 3 else 1
    return ((depth,) if dims == 3 else ()) + ((size,) if dims >= 2 else ()) + (size, channels)


def _image_dtype(image: Mapping[str, Any]) -> str:
    fmt = image["format"]
    return "u4" if fmt.endswith("ui") else "i4" if fmt.endswith("i") else "f4"


def seeded_resources(bindings: Mapping[str, Any], seed: int = 1, size: int = 16,
                     elements: int = 1024) -> ComputeResources:
    """Deterministic contents for every resource `bindings` lists."""
    rng = np.random.default_rng(seed)
    out = ComputeResources()
    for cbuffer in bindings["constant_buffers"]:
        for member in cbuffer["members"]:
            value_type = parse_type(member["type"])
            if value_type.kind == "float":
                value = rng.uniform(-1, 1, value_type.shape or ())
            else:
                value = rng.integers(0, 4, value_type.shape or ())
            out.constants[member["name"]] = np.asarray(value, value_type.dtype)
    for texture in bindings["textures"]:
        shape = (4, size, size, 4) if texture["type"].startswith("Texture3D") else \
            (size, size, 4)
        out.textures[texture["name"]] = rng.uniform(0, 1, shape).astype(np.float32)
    for image in bindings["images"]:
        shape, dtype = _image_shape(image, size), _image_dtype(image)
        data = rng.uniform(-1, 1, shape) if dtype == "f4" else rng.integers(0, 8, shape)
        out.images[image["name"]] = np.asarray(data, dtype)
    for buffer in bindings["storage_buffers"]:
        words = elements * buffer["stride"] // 4
        element = buffer["element"]
        if element.startswith(("vec", "float")) and not element.startswith("uvec"):
            data = rng.uniform(-1, 1, words).astype(np.float32).view(np.uint32)
        else:
            data = rng.integers(0, 8, words).astype(np.uint32)
        out.buffers[buffer["name"]] = data
    return out


def bind_resources(ctx: Any, program: Any, bindings: Mapping[str, Any],
                   resources: ComputeResources, oracle: bool, keep: list[Any]
                   ) -> tuple[dict[str, tuple[Any, np.ndarray]], dict[str, Any], set[str]]:
    """Bind every resource `bindings` lists to `program` by name; (images, buffers) bound,
    and the buffers given in std430 rather than D3D's layout (`to_std430`).

    `oracle`: the program is SPIRV-Cross's (cbuffer members are plain uniforms, names
    as SPIRV-Cross spells them); otherwise it is shadergen's translation.
    """
    import moderngl

    members = {name: program[name] for name in program}
    _constants(ctx, members, bindings, resources, oracle, keep)
    unit = 0
    bound: set[str] = set()
    for pair in bindings["combined_samplers"]:
        name = (f"SPIRV_Cross_Combined{pair['texture']}{pair['sampler'] or _SPIRV_CROSS_DUMMY}"
                if oracle else pair["name"])
        if name not in members:
            continue
        count = pair.get("count")  # an array: element i's data is texture `name[i]`
        sources = [f"{pair['texture']}[{i}]" for i in range(count)] if count else \
            [pair["texture"]]
        kind = moderngl.NEAREST if pair["sampler"] is None or "point" in (
            pair["sampler"] or "").lower() else moderngl.LINEAR
        units = list(range(unit, unit + len(sources)))
        for source, element_unit in zip(sources, units, strict=True):
            data = resources.textures[source]
            texture = (ctx.texture3d(data.shape[2::-1], 4, data.tobytes(), dtype="f4")
                       if data.ndim == 4 else
                       ctx.texture(data.shape[1::-1], 4, data.tobytes(), dtype="f4"))
            sampler = ctx.sampler(filter=(kind, kind), repeat_x=False, repeat_y=False,
                                  repeat_z=False)
            texture.use(element_unit)
            sampler.use(element_unit)
            keep += [texture, sampler]
        # moderngl: [1] is a scalar; the driver may keep only the elements up to the last
        # the program uses (`ts[1]` alone: two)
        active = units[:members[name].array_length]
        members[name].value = active if len(active) > 1 else unit
        unit += len(sources)
        bound.add(name)
    unbound = sorted(n for n in members if n.startswith("SPIRV_Cross_Combined") and
                     n not in bound) if oracle else []
    if unbound:  # left unbound, it would read whatever unit 0 holds, perhaps the same data
        raise ComputeError(f"the oracle samples {', '.join(unbound)}, a texture and sampler "
                           "pair shadergen's translation does not use")
    images = {}
    for unit, image in enumerate(bindings["images"]):
        if image["name"] not in members:
            continue
        data = resources.images[image["name"]]
        channels = data.shape[-1]
        dtype = data.dtype.str[1:]
        if data.ndim == 4:
            texture = ctx.texture3d(data.shape[2::-1], channels, data.tobytes(), dtype=dtype)
        else:
            texture = ctx.texture(data.shape[1::-1], channels, data.tobytes(), dtype=dtype)
        texture.bind_to_image(unit, read=True, write=True, format=_GL_FORMATS[image["format"]])
        members[image["name"]].value = unit
        images[image["name"]] = (texture, data)
        keep.append(texture)
    buffers = {}
    relaid: set[str] = set()  # the buffers the oracle reads in std430, not D3D's layout
    texture_unit, image_unit = unit, len(bindings["images"])  # the units after the others'
    for binding, buffer in enumerate(bindings["storage_buffers"]):
        # glslang names a buffer's block after the HLSL variable; SPIRV-Cross keeps it
        block = _oracle_name(buffer["name"], members) if oracle else buffer["block"]
        if block not in members:
            continue
        data = resources.buffers[buffer["name"]]
        block_member = isinstance(members[block], moderngl.StorageBlock)
        if oracle and block_member and "std430" in buffer:  # repacked: glslang's std430
            data = to_std430(data, buffer)
            relaid.add(buffer["name"])
        gl_buffer = ctx.buffer(data.tobytes())
        buffers[buffer["name"]] = gl_buffer
        keep.append(gl_buffer)
        if not block_member:  # the oracle's typed buffer
            texel = texel_format(buffer["element"])
            if texel is None:
                raise ComputeError(f"'{buffer['name']}' is a buffer texture of "
                                   f"'{buffer['element']}', which the harness cannot bind")
            texture = BufferTexture(gl_buffer, texel)
            keep.append(texture)
            if buffer["readonly"]:  # a samplerBuffer
                texture.use(texture_unit)
                point_at(program, members[block], texture_unit)
                texture_unit += 1
            else:  # an imageBuffer
                texture.bind_to_image(image_unit)
                point_at(program, members[block], image_unit)
                image_unit += 1
            continue
        members[block].binding = binding
        gl_buffer.bind_to_storage_buffer(binding)
    return images, buffers, relaid


def to_std430(words: np.ndarray, buffer: Mapping[str, Any]) -> np.ndarray:
    """A repacked buffer's D3D-layout words as std430 places them (`bindings`' `std430`:
    glslang's layout, which the oracle's GLSL reads); padding words are zero."""
    layout = buffer["std430"]
    return _relaid(words, buffer["stride"] // 4, layout["stride"], layout["words"])


def from_std430(words: np.ndarray, buffer: Mapping[str, Any]) -> np.ndarray:
    """`to_std430` undone: the D3D-layout words of a buffer read back in std430."""
    layout = buffer["std430"]
    return _relaid(words, layout["stride"], buffer["stride"] // 4,
                   [(offset, tight) for tight, offset in layout["words"]])


def _relaid(words: np.ndarray, stride: int, new_stride: int,
            moves: list[tuple[int, int]]) -> np.ndarray:
    """Elements of `stride` words as elements of `new_stride`, each (word, new word) of
    `moves` copied; the other new words zero."""
    elements = len(words) // stride
    out = np.zeros(elements * new_stride, np.uint32)
    for word, new_word in moves:
        out[new_word::new_stride] = words[word::stride][:elements]
    return out


def _oracle_name(name: str, members: Mapping[str, Any]) -> str:
    """`name` as SPIRV-Cross's GLSL spells it: a GLSL keyword (`buffer`) gets a leading
    underscore."""
    return name if name in members or f"_{name}" not in members else f"_{name}"


def read_written(bindings: Mapping[str, Any], images: Mapping[str, tuple[Any, np.ndarray]],
                 buffers: Mapping[str, Any], relaid: AbstractSet[str] = frozenset()
                 ) -> dict[str, np.ndarray]:
    """Every bound image and writable buffer's contents, in D3D's layout (those `relaid`
    in std430 are read back from it)."""
    written: dict[str, np.ndarray] = {}
    components = {i["name"]: i.get("components", 4) for i in bindings["images"]}
    for name, (texture, data) in images.items():
        values = np.frombuffer(texture.read(), data.dtype).reshape(data.shape)
        # a float3 image's fourth channel is padding the shader never meant to write
        written[name] = values[..., :components[name]].copy()
    for buffer in bindings["storage_buffers"]:
        if not buffer["readonly"] and buffer["name"] in buffers:
            words = np.frombuffer(buffers[buffer["name"]].read(), np.uint32).copy()
            written[buffer["name"]] = from_std430(words, buffer) \
                if buffer["name"] in relaid else words
    return written


def dispatch(source: str, bindings: Mapping[str, Any], resources: ComputeResources,
             groups: tuple[int, int, int], oracle: bool = False) -> dict[str, np.ndarray]:
    """Run `source` once over `groups`; every image and writable buffer afterwards."""
    ctx = gl_context()
    program = ctx.compute_shader(source)
    keep: list[Any] = [program]
    try:
        images, buffers, relaid = bind_resources(ctx, program, bindings, resources, oracle,
                                                 keep)
        program.run(*groups)
        ctx.memory_barrier()
        return read_written(bindings, images, buffers, relaid)
    finally:
        for thing in keep:
            thing.release()


_GL_FORMATS = {"r32f": 0x822E, "rg32f": 0x8230, "rgba32f": 0x8814, "r32i": 0x8235,
               "rg32i": 0x823B, "rgba32i": 0x8D82, "r32ui": 0x8236, "rg32ui": 0x823C,
               "rgba32ui": 0x8D70}


def _constants(ctx: Any, members: Mapping[str, Any], bindings: Mapping[str, Any],
               resources: ComputeResources, oracle: bool, keep: list[Any]) -> None:
    if not oracle:
        for cbuffer in bindings["constant_buffers"]:
            data = cbuffer_bytes(cbuffer, resources.constants)
            buffer = ctx.buffer(data + bytes(16))
            buffer.bind_to_uniform_block(cbuffer["binding"])
            keep.append(buffer)
        return
    by_member = {m["name"]: m for cb in bindings["constant_buffers"] for m in cb["members"]}
    for name, uniform in members.items():
        if "." not in name or not hasattr(uniform, "write"):
            continue
        path = name.split(".", 1)[1]  # SPIRV-Cross's `<instance>.<member path>`
        member = by_member.get(path) or by_member.get(re.sub(r"\[0\]$", "", path))
        first = 0
        if member is None:
            member, first = _inner_array(by_member, path)
        if member is None:
            raise ComputeError(f"uniform '{name}' is no cbuffer member")
        value_type = parse_type(member["type"])
        data = plain_uniform_bytes(resources.constants[member["name"]], value_type)
        size = 4 * value_type.components
        uniform.write(data[first * size:(first + uniform.array_length) * size])


def _inner_array(by_member: Mapping[str, Any], path: str) -> tuple[Any, int]:
    """GL names each innermost array of an array of arrays `a[i][j]` (or `a[i][j][0]`):
    the member and the flat index of that array's first element (None if none)."""
    match = re.fullmatch(r"(\w+)((?:\[\d+\])+)", path)
    member = by_member.get(match.group(1)) if match else None
    if member is None:
        return None, 0
    # the reflected type spells the innermost dimension first
    dims = [int(n) for n in re.findall(r"\[(\d+)\]", member["type"])][::-1]
    indices = [int(n) for n in re.findall(r"\d+", match.group(2))][:len(dims) - 1]
    first = 0
    for k, index in enumerate(indices):
        first += index * math.prod(dims[k + 1:])
    return member, first
