"""Inputs bound to a GL program by reflection facts, never by a GLSL identifier.

Attributes by *location*, cbuffers by *slot*, samplers by names built from texture +
sampler, so a translator that renames things (SPIRV-Cross) binds the same way as
shadergen's own GLSL.  Two conventions for getting constants and textures in
(`interface`):

"ubo"   shadergen's GLSL: each cbuffer is a std140 uniform block at
        `binding = <slot>` whose bytes are exactly the HLSL cbuffer's (fxc
        packing, offsets from the reflection); the core uploads those bytes
        and the shader finds its members where HLSL put them.  Textures are
        combined samplers `uniform sampler2D <texture>_<sampler>;` (`<texture>_texel`
        for one only read with Load, which samples nothing).
"plain" SPIRV-Cross with `--glsl-emit-ubo-as-plain-uniforms`: each cbuffer is a
        plain uniform struct with a made-up instance name (`uniform Material _39;`),
        so members are found by the `.<member>` suffix of the active uniform's
        name.  Samplers are `SPIRV_Cross_Combined<texture><sampler>`.  The
        fix-ups that make that output link are in spirv_cross.py.
        Matrices: SPIRV-Cross turns HLSL `floatRxC M` into GLSL `matRxC` (R
        columns of C rows), i.e. the transpose, and `mul(v, M)` into `M * v`,
        so GLSL column j is HLSL row j: the matrix's HLSL values in row-major
        order are exactly the column-major data GL expects.  Checked by
        tests/test_render_harness.py against the "ubo" path with square and
        non-square, row_major and column_major matrices.

Textures go to units in sorted uniform-name order.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from shadergen.render.core.constants import cbuffer_bytes, member_value, plain_uniform_bytes
from shadergen.render.core.context import HarnessError
from shadergen.render.core.scene_inputs import Inputs, TextureData, parse_type

Reflection = Mapping[str, Any]
INTERFACES = ("ubo", "plain")

# GL enums this module needs
_GL_FLOAT, _GL_INT, _GL_UNSIGNED_INT = 0x1406, 0x1404, 0x1405
_SAMPLER_TEXTURE_TYPES = {0x8B5E: "Texture2D", 0x8B5F: "Texture3D", 0x8B60: "TextureCube",
                          0x8DC1: "Texture2DArray", 0x8B62: "Texture2D"}
_SHADOW_SAMPLER_TYPES = frozenset({0x8B62})  # sampler2DShadow: a depth texture, compared
_ALL_SAMPLER_TYPES = frozenset({
    *range(0x8B5D, 0x8B65),     # sampler1D .. sampler2DRectShadow
    *range(0x8DC0, 0x8DC6),     # sampler1DArray .. samplerCubeShadow
    *range(0x8DC9, 0x8DD9),     # isampler* / usampler*
    *range(0x900C, 0x9010),     # samplerCubeMapArray (+ shadow, int, uint)
    *range(0x9108, 0x910E),     # sampler2DMS*
})
_SPIRV_CROSS_DUMMY = "SPIRV_Cross_DummySampler"

def _members(program: Any) -> dict[str, Any]:
    return {name: program[name] for name in program}


def _sampler_names(reflection: Reflection, interface: str) -> dict[str, tuple[str, str | None]]:
    """Combined-sampler uniform name -> (texture, sampler or None for a texel fetch)."""
    names: dict[str, tuple[str, str | None]] = {}
    textures = [t["name"] for t in reflection.get("textures") or ()]
    samplers = [s["name"] for s in reflection.get("samplers") or ()]
    for texture in textures:
        if interface == "plain":
            names["SPIRV_Cross_Combined" + texture + _SPIRV_CROSS_DUMMY] = (texture, None)
        else:
            names[texture] = names[texture + "_texel"] = (texture, None)
        for sampler in samplers:
            if interface == "plain":
                names["SPIRV_Cross_Combined" + texture + sampler] = (texture, sampler)
            else:
                names[f"{texture}_{sampler}"] = (texture, sampler)
    return names


def _bind_blocks(ctx: Any, blocks: list[Any], reflection: Reflection, inputs: Inputs,
                 keep: list[Any]) -> None:
    by_slot = {cb["slot"]: cb for cb in reflection.get("constant_buffers") or ()}
    for block in blocks:
        cbuffer = by_slot.get(block.binding)
        if cbuffer is None:
            raise HarnessError(f"uniform block '{block.name}' is at binding {block.binding}, "
                               "where the reflection has no cbuffer")
        data = cbuffer_bytes(cbuffer, inputs.constants)
        data += bytes(max(0, block.size - len(data)))   # GL wants at least the block's size
        buffer = ctx.buffer(data)
        keep.append(buffer)
        buffer.bind_to_uniform_block(block.binding)


def _set_plain_uniforms(uniforms: list[Any], reflection: Reflection, inputs: Inputs) -> None:
    members = {m["name"]: m for cb in reflection.get("constant_buffers") or ()
               for m in cb["members"]}
    for uniform in uniforms:
        member = members.get(uniform.name.rsplit(".", 1)[-1]) if "." in uniform.name else None
        if member is None:
            raise HarnessError(f"uniform '{uniform.name}' is not a reflected cbuffer member "
                               "(expected '<instance>.<member>')")
        value_type = parse_type(member["type"])
        element = 4 * value_type.components
        if uniform.element_size != element:
            raise HarnessError(f"uniform '{uniform.name}' has {uniform.element_size} bytes per "
                               f"element; '{member['type']}' has {element}")
        if uniform.array_length > (value_type.array or 1):
            raise HarnessError(f"uniform '{uniform.name}' has {uniform.array_length} elements; "
                               f"'{member['type']}' has {value_type.array or 1}")
        data = plain_uniform_bytes(member_value(inputs.constants, member, value_type), value_type)
        uniform.write(data[:uniform.array_length * element])


def _texture(ctx: Any, texture: TextureData) -> Any:
    data = np.ascontiguousarray(texture.data, dtype=np.float32)
    if texture.type == "Texture2D":
        height, width, _ = data.shape
        return ctx.texture((width, height), 4, data.tobytes(), dtype="f4")
    if texture.type == "Texture2DArray":
        layers, height, width, _ = data.shape
        return ctx.texture_array((width, height, layers), 4, data.tobytes(), dtype="f4")
    if texture.type == "TextureCube":
        _, height, width, _ = data.shape
        return ctx.texture_cube((width, height), 4, data.tobytes(), dtype="f4")
    if texture.type == "Texture3D":
        depth, height, width, _ = data.shape
        return ctx.texture3d((width, height, depth), 4, data.tobytes(), dtype="f4")
    raise HarnessError(f"texture type '{texture.type}' is not supported")


def _depth_texture(ctx: Any, texture: TextureData) -> Any:
    """A Texture2D's red channel as a depth texture (what a comparison sampler reads)."""
    depth = np.ascontiguousarray(texture.data[..., 0], dtype=np.float32)
    height, width = depth.shape
    return ctx.depth_texture((width, height), depth.tobytes())


def _sampler(ctx: Any, state: Mapping[str, Any] | None, texel_fetch: bool) -> Any:
    """A GL sampler for the reflection's sampler state (linear wrap where it has none)."""
    import moderngl

    state = state or {"filter": "linear", "address": "wrap", "comparison": None}
    kind = moderngl.NEAREST if texel_fetch or state["filter"] == "point" else moderngl.LINEAR
    wrap = state["address"] == "wrap"
    sampler = ctx.sampler(repeat_x=wrap, repeat_y=wrap, repeat_z=wrap, filter=(kind, kind))
    if state["comparison"] == "less_equal":
        sampler.compare_func = "<="
    return sampler


def _bind_samplers(ctx: Any, sampler_uniforms: list[Any], reflection: Reflection,
                   inputs: Inputs, interface: str, keep: list[Any]) -> None:
    names = _sampler_names(reflection, interface)
    states = {s["name"]: s.get("state") for s in reflection.get("samplers") or ()}
    textures: dict[tuple[str, bool], Any] = {}
    for unit, uniform in enumerate(sorted(sampler_uniforms, key=lambda u: u.name)):
        if uniform.name not in names:
            raise HarnessError(f"sampler uniform '{uniform.name}' names no reflected texture "
                               f"and sampler (interface '{interface}')")
        texture_name, sampler_name = names[uniform.name]
        if texture_name not in inputs.textures:
            raise HarnessError(f"no data for texture '{texture_name}' in the inputs")
        data = inputs.textures[texture_name]
        expected = _SAMPLER_TEXTURE_TYPES.get(uniform.gl_type)
        if expected != data.type:
            raise HarnessError(f"sampler uniform '{uniform.name}' (GL type {uniform.gl_type:#x})"
                               f" does not sample a {data.type}")
        shadow = uniform.gl_type in _SHADOW_SAMPLER_TYPES
        key = (texture_name, shadow)
        if key not in textures:
            textures[key] = _depth_texture(ctx, data) if shadow else _texture(ctx, data)
            keep.append(textures[key])
        sampler = _sampler(ctx, states.get(sampler_name), sampler_name is None)
        keep.append(sampler)
        textures[key].use(location=unit)
        sampler.use(location=unit)
        uniform.value = unit


def _vertex_array(ctx: Any, program: Any, attributes: list[Any], reflection: Reflection,
                  inputs: Inputs, keep: list[Any]) -> Any:
    by_location = {a["location"]: a for a in reflection.get("vertex_attributes") or ()}
    mesh = inputs.mesh
    content = []
    for attribute in attributes:
        if attribute.location < 0:   # gl_VertexID and friends
            continue
        reflected = by_location.get(attribute.location)
        if reflected is None:
            raise HarnessError(f"vertex input '{attribute.name}' is at location "
                               f"{attribute.location}, where the reflection has no attribute")
        name = reflected["name"]
        instanced = reflected.get("rate") == "instance"
        data = (mesh.instance if instanced else mesh.vertex).get(name)
        if data is None:
            raise HarnessError(f"no data for vertex attribute '{name}' in the inputs")
        value_type = parse_type(reflected["type"])
        gl_kind = {"float": _GL_FLOAT, "int": _GL_INT}.get(value_type.kind, _GL_UNSIGNED_INT)
        if attribute.scalar_type != gl_kind:
            raise HarnessError(f"vertex input '{attribute.name}' (location {attribute.location})"
                               f" has GL component type {attribute.scalar_type:#x}; the "
                               f"reflection's '{reflected['type']}' needs {gl_kind:#x}")
        letter = {"float": "f", "int": "i"}.get(value_type.kind, "u")
        layout = f"{value_type.cols}{letter}" + ("/i" if instanced else "")
        buffer = ctx.buffer(np.ascontiguousarray(data, dtype=value_type.dtype).tobytes())
        keep.append(buffer)
        content.append((buffer, layout, attribute.location))
    index_buffer = ctx.buffer(np.ascontiguousarray(mesh.indices, dtype=np.uint32).tobytes())
    keep.append(index_buffer)
    vao = ctx.vertex_array(program, content, index_buffer=index_buffer, index_element_size=4)
    keep.append(vao)
    return vao


def bind(ctx: Any, program: Any, reflection: Reflection, inputs: Inputs, interface: str,
         keep: list[Any]) -> Any:
    """Every input of `program` bound from `inputs` by the reflection; the vertex array.

    GL objects made on the way go to `keep`, for the caller to release after the draw.
    """
    import moderngl

    if interface not in INTERFACES:
        raise ValueError(f"interface must be one of {INTERFACES}, not {interface!r}")
    members = _members(program)
    attributes = [m for m in members.values() if isinstance(m, moderngl.Attribute)]
    uniforms = [m for m in members.values() if isinstance(m, moderngl.Uniform)]
    blocks = [m for m in members.values() if isinstance(m, moderngl.UniformBlock)]
    sampler_uniforms = [u for u in uniforms if u.gl_type in _ALL_SAMPLER_TYPES]
    # images a pass offers (voxelize) keep their layout binding; the renderer binds the unit
    images = {i["name"] for i in (reflection.get("glsl") or {}).get("images", ())}
    loose = [u for u in uniforms if u.gl_type not in _ALL_SAMPLER_TYPES and u.name not in images]
    if interface == "ubo" and loose:
        raise HarnessError("interface 'ubo' expects cbuffers as uniform blocks, but the "
                           f"program has plain uniforms: {sorted(u.name for u in loose)}")
    _bind_blocks(ctx, blocks, reflection, inputs, keep)
    _set_plain_uniforms(loose, reflection, inputs)
    _bind_samplers(ctx, sampler_uniforms, reflection, inputs, interface, keep)
    return _vertex_array(ctx, program, attributes, reflection, inputs, keep)
