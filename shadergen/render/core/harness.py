"""Draw one generated variant headlessly and hand back its render targets as arrays.

The point is differential testing of GLSL translations: two GLSL versions of the
same variant (shadergen's own, SPIRV-Cross's from glslang's SPIR-V) are drawn
with the same inputs in the same GL, and their images must agree to ~1e-5.  So
everything that is not the shaders is pinned down here: the mesh, constants and
textures come from `scene_inputs`, the render state is fixed (depth test on,
culling and blending off, whatever the variant's render_state says), targets are
float32 so nothing is quantised away, and every binding is made by reflection
facts (attribute and output *locations*, cbuffer *slots*, sampler names built
from texture + sampler), never by a GLSL identifier that a translator may rename.

Two conventions for getting constants and textures in (`interface`):

"ubo"   shadergen's GLSL: each cbuffer is a std140 uniform block at
        `binding = <slot>` whose bytes are exactly the HLSL cbuffer's (fxc
        packing, offsets from the reflection); the harness uploads those bytes
        and the shader finds its members where HLSL put them.  Textures are
        combined samplers `uniform sampler2D <texture>_<sampler>;` (`<texture>_texel`
        for one only read with Load, which samples nothing).
"plain" SPIRV-Cross with `--glsl-emit-ubo-as-plain-uniforms`: each cbuffer is a
        plain uniform struct with a made-up instance name (`uniform Material _39;`),
        so members are found by the `.<member>` suffix of the active uniform's
        name.  Samplers are `SPIRV_Cross_Combined<texture><sampler>`.
        Two fix-ups make that output link and mean what the HLSL means: each
        stage's struct instances get a stage suffix (`stage_unique_uniforms`), and
        a pixel shader gets `layout(origin_upper_left) in vec4 gl_FragCoord;`
        (`frag_coord_upper_left`), which SPIRV-Cross leaves out for GL.
        Matrices: SPIRV-Cross turns HLSL `floatRxC M` into GLSL `matRxC` (R
        columns of C rows), i.e. the transpose, and `mul(v, M)` into `M * v`,
        so GLSL column j is HLSL row j: the matrix's HLSL values in row-major
        order are exactly the column-major data GL expects.  Checked by
        tests/test_render_harness.py against the "ubo" path with square and
        non-square, row_major and column_major matrices.

Textures go to units in sorted uniform-name order.  One GL context per process,
created on first use (EGL, so no display is needed; Mesa's llvmpipe is fine).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from shadergen.render.core.scene_inputs import Inputs, TextureData, ValueType, parse_type

Reflection = Mapping[str, Any]
INTERFACES = ("ubo", "plain")

# GL enums this module needs
_GL_FLOAT, _GL_INT, _GL_UNSIGNED_INT = 0x1406, 0x1404, 0x1405
_SAMPLER_TEXTURE_TYPES = {0x8B5E: "Texture2D", 0x8B5F: "Texture3D", 0x8B60: "TextureCube",
                          0x8DC1: "Texture2DArray"}
_ALL_SAMPLER_TYPES = frozenset({
    *range(0x8B5D, 0x8B65),     # sampler1D .. sampler2DRectShadow
    *range(0x8DC0, 0x8DC6),     # sampler1DArray .. samplerCubeShadow
    *range(0x8DC9, 0x8DD9),     # isampler* / usampler*
    *range(0x900C, 0x9010),     # samplerCubeMapArray (+ shadow, int, uint)
    *range(0x9108, 0x910E),     # sampler2DMS*
})
_SPIRV_CROSS_DUMMY = "SPIRV_Cross_DummySampler"
_POINT_SAMPLERS = frozenset({"samplerPoint"})


class HarnessError(Exception):
    """The program and the reflection do not fit together, or GL refused something."""


@dataclass
class RenderResult:
    """What one draw produced.

    `targets` maps each reflected render target's name to a float32 array
    (height, width, components) -- (H, W, 4) for a float4 target; a variant with
    no render targets gets {"depth": (H, W)} instead.  Row 0 is the top row of the
    image.  `depth` is the window-space depth buffer in every case (1.0 where
    nothing was drawn; GL maps the D3D clip z in [0, 1] to depth in [0.5, 1]).
    """

    targets: dict[str, np.ndarray]
    depth: np.ndarray
    renderer: str
    version: str


_contexts = threading.local()


def gl_context() -> Any:
    """This thread's moderngl context (GL 4.5 core, headless EGL), created on first use.

    A GL context is current in one thread only; the CLI runs its work on a worker
    thread, tests on the main one, so each thread gets its own.
    """
    context = getattr(_contexts, "context", None)
    if context is None:
        import moderngl
        try:
            context = moderngl.create_standalone_context(backend="egl", require=450)
        except Exception as error:   # moderngl raises plain Exception for EGL failures
            raise HarnessError(f"no headless OpenGL 4.5 context: {error}") from error
        _contexts.context = context
    return context


# ------------------------------------------------------------------ constants as bytes

def _round_up(value: int, multiple: int) -> int:
    return -(-value // multiple) * multiple


def _value(constants: Mapping[str, np.ndarray], member: Mapping[str, Any],
           value_type: ValueType) -> np.ndarray:
    name = member["name"]
    if name not in constants:
        raise HarnessError(f"no value for cbuffer member '{name}' in the inputs")
    try:
        return np.asarray(constants[name], dtype=value_type.dtype).reshape(value_type.shape)
    except ValueError as error:
        raise HarnessError(f"cbuffer member '{name}': value does not fit "
                           f"'{member['type']}': {error}") from None


def cbuffer_bytes(cbuffer: Mapping[str, Any], constants: Mapping[str, np.ndarray]) -> bytes:
    """The cbuffer's contents as D3D would see them: `registers * 16` bytes, fxc layout.

    Members sit at their reflected offsets; an array element starts every
    `array_stride` bytes; a column_major floatRxC is C registers, register k holding
    HLSL column k, a row_major one R registers each holding a row.  Bool is uint 0/1.
    """
    out = bytearray(cbuffer["registers"] * 16)

    def put(offset: int, data: np.ndarray, name: str) -> None:
        raw = data.tobytes()
        if offset < 0 or offset + len(raw) > len(out):
            raise HarnessError(f"cbuffer '{cbuffer['name']}' member '{name}': bytes "
                               f"{offset}..{offset + len(raw)} lie outside its {len(out)}")
        out[offset:offset + len(raw)] = raw

    for member in cbuffer["members"]:
        value_type = parse_type(member["type"])
        value = _value(constants, member, value_type)
        elements = value.reshape((value_type.array or 1, *value_type.element_shape))
        if value_type.matrix:
            vectors, length = ((value_type.rows, value_type.cols) if member.get("row_major")
                               else (value_type.cols, value_type.rows))
            element_bytes = (vectors - 1) * 16 + 4 * length
        else:
            element_bytes = 4 * value_type.components
        stride = member.get("array_stride") or _round_up(element_bytes, 16)
        for index, element in enumerate(elements):
            base = member["offset"] + index * stride
            if value_type.matrix:
                vectors = element if member.get("row_major") else element.T
                for k, vector in enumerate(vectors):
                    put(base + 16 * k, np.ascontiguousarray(vector), member["name"])
            else:
                put(base, element.ravel(), member["name"])
    return bytes(out)


def plain_uniform_bytes(value: np.ndarray, value_type: ValueType) -> bytes:
    """A member's value as the data of SPIRV-Cross's plain uniform (see the module doc).

    Scalars, vectors and arrays are their components in order; a matrix is its HLSL
    values row by row, which GL reads as the columns of the transposed GLSL matrix.
    """
    return np.ascontiguousarray(value, dtype=value_type.dtype).tobytes()


# ------------------------------------------------------------------ binding

_STRUCT = re.compile(r"^\s*struct\s+(\w+)", re.MULTILINE)
_PLAIN_UNIFORM = re.compile(r"^\s*uniform\s+(\w+)\s+(\w+)\s*;", re.MULTILINE)
_FRAG_COORD_ORIGIN = re.compile(r"\borigin_upper_left\b|\bpixel_center_integer\b")


def stage_unique_uniforms(source: str, stage: str) -> str:
    """Rename a stage's plain uniform struct instances to `<name>_<stage>`.

    SPIRV-Cross names each cbuffer's instance after its SPIR-V id (`uniform Material
    _45;`), and a vertex and a pixel shader translated separately can both have a
    `_45` -- of two different `Material` structs when the stages use different
    members -- which GL refuses to link.  Members are matched by their `.<member>`
    suffix, so the instance name is free to change.
    """
    structs = set(_STRUCT.findall(source))
    for type_name, instance in _PLAIN_UNIFORM.findall(source):
        if type_name in structs and not instance.endswith(f"_{stage}"):
            source = re.sub(rf"\b{re.escape(instance)}\b", f"{instance}_{stage}", source)
    return source


def frag_coord_upper_left(source: str) -> str:
    """Redeclare gl_FragCoord with its origin in the upper left, as SV_Position has it.

    glslang marks an HLSL pixel shader OriginUpperLeft, but SPIRV-Cross's desktop
    GLSL drops that, so its gl_FragCoord.y counts from the bottom and anything
    computed from SV_Position (screen uvs, a light-buffer lookup) comes out
    mirrored.  The redeclaration goes after the preprocessor preamble (#version,
    #extension), before the first declaration.
    """
    if "gl_FragCoord" not in source or _FRAG_COORD_ORIGIN.search(source):
        return source
    lines = source.split("\n")
    at = next((i for i, line in enumerate(lines)
               if line.strip() and not line.lstrip().startswith("#")), len(lines))
    lines.insert(at, "layout(origin_upper_left) in vec4 gl_FragCoord;\n")
    return "\n".join(lines)


def spirv_cross_fixups(vs_source: str, ps_source: str | None) -> tuple[str, str | None]:
    """What interface "plain" does to SPIRV-Cross output before linking it (see above)."""
    vs_source = stage_unique_uniforms(vs_source, "vs")
    if ps_source is not None:
        ps_source = frag_coord_upper_left(stage_unique_uniforms(ps_source, "ps"))
    return vs_source, ps_source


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
        data = plain_uniform_bytes(_value(inputs.constants, member, value_type), value_type)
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


def _bind_samplers(ctx: Any, sampler_uniforms: list[Any], reflection: Reflection,
                   inputs: Inputs, interface: str, keep: list[Any]) -> None:
    import moderngl

    names = _sampler_names(reflection, interface)
    textures: dict[str, Any] = {}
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
        if texture_name not in textures:
            textures[texture_name] = _texture(ctx, data)
            keep.append(textures[texture_name])
        point = sampler_name is None or sampler_name in _POINT_SAMPLERS
        kind = moderngl.NEAREST if point else moderngl.LINEAR
        sampler = ctx.sampler(repeat_x=True, repeat_y=True, repeat_z=True, filter=(kind, kind))
        keep.append(sampler)
        textures[texture_name].use(location=unit)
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


_TARGET_INDEX = re.compile(r"SV_Target(\d*)$", re.IGNORECASE)


def _render_targets(reflection: Reflection) -> dict[int, tuple[str, int]]:
    """Render-target index (= fragment output location) -> (name, components)."""
    targets: dict[int, tuple[str, int]] = {}
    for target in reflection.get("render_targets") or ():
        match = _TARGET_INDEX.match(target["semantic"])
        if match is None:
            raise HarnessError(f"render target '{target['name']}': semantic "
                               f"'{target['semantic']}' is not SV_TargetN")
        value_type = parse_type(target["type"])
        if value_type.kind != "float" or value_type.matrix or value_type.array is not None:
            raise HarnessError(f"render target '{target['name']}': only float targets are "
                               f"supported, not '{target['type']}'")
        targets[int(match.group(1) or 0)] = (target["name"], value_type.cols)
    return targets


# ------------------------------------------------------------------ the draw

def draw(framebuffer: Any, vs_source: str, ps_source: str | None, reflection: Reflection,
         inputs: Inputs, blend: bool = False, depth_write: bool = True) -> None:
    """One draw of a variant's GLSL ("ubo" interface) into the caller's framebuffer.

    For renderers that draw many objects into shared targets: depth test on
    (`<`), culling off, alpha blending when `blend`.
    """
    import moderngl

    ctx = gl_context()
    keep: list[Any] = []
    try:
        program = _program(ctx, vs_source, ps_source)
        members = _members(program)
        attributes = [m for m in members.values() if isinstance(m, moderngl.Attribute)]
        uniforms = [m for m in members.values() if isinstance(m, moderngl.Uniform)]
        blocks = [m for m in members.values() if isinstance(m, moderngl.UniformBlock)]
        samplers = [u for u in uniforms if u.gl_type in _ALL_SAMPLER_TYPES]
        _bind_blocks(ctx, blocks, reflection, inputs, keep)
        _bind_samplers(ctx, samplers, reflection, inputs, "ubo", keep)
        vao = _vertex_array(ctx, program, attributes, reflection, inputs, keep)
        framebuffer.use()
        framebuffer.depth_mask = depth_write
        ctx.disable(moderngl.CULL_FACE)
        if blend:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        else:
            ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        vao.render(moderngl.TRIANGLES, instances=instances)
        framebuffer.depth_mask = True
        ctx.disable(moderngl.BLEND)
    finally:
        for resource in reversed(keep):
            resource.release()


_PROGRAMS = threading.local()


def _program(ctx: Any, vs_source: str, ps_source: str | None) -> Any:
    """Programs are cached per thread: a renderer draws the same variants many times."""
    import moderngl

    cache = getattr(_PROGRAMS, "cache", None)
    if cache is None:
        cache = _PROGRAMS.cache = {}
    key = (vs_source, ps_source)
    if key not in cache:
        try:
            cache[key] = ctx.program(vertex_shader=vs_source, fragment_shader=ps_source)
        except moderngl.Error as error:
            raise HarnessError(f"the GL program does not build:\n{error}") from None
    return cache[key]

def render(vs_source: str, ps_source: str | None, reflection: Reflection, inputs: Inputs,
           size: tuple[int, int] | None = None, interface: str = "ubo") -> RenderResult:
    """Draw the variant once with `inputs`; `size` (width, height) defaults to inputs.size.

    Pass a different `size` only with inputs made for it: `renderTargetSizeInv`
    and the projection's aspect come from `make_inputs(..., size=...)`.

    `interface` is "ubo" (shadergen's GLSL) or "plain" (SPIRV-Cross with plain
    uniforms); see the module docstring.  Raises HarnessError when the program
    does not fit the reflection, e.g. an attribute at a location the reflection
    does not have or a uniform that matches no cbuffer member.
    """
    import moderngl

    if interface not in INTERFACES:
        raise ValueError(f"interface must be one of {INTERFACES}, not {interface!r}")
    ctx = gl_context()
    width, height = size if size is not None else inputs.size
    keep: list[Any] = []
    try:
        if interface == "plain":
            vs_source, ps_source = spirv_cross_fixups(vs_source, ps_source)
        try:
            program = ctx.program(vertex_shader=vs_source, fragment_shader=ps_source)
        except moderngl.Error as error:
            raise HarnessError(f"the GL program does not build:\n{error}") from None
        keep.append(program)
        members = _members(program)
        attributes = [m for m in members.values() if isinstance(m, moderngl.Attribute)]
        uniforms = [m for m in members.values() if isinstance(m, moderngl.Uniform)]
        blocks = [m for m in members.values() if isinstance(m, moderngl.UniformBlock)]
        sampler_uniforms = [u for u in uniforms if u.gl_type in _ALL_SAMPLER_TYPES]
        loose = [u for u in uniforms if u.gl_type not in _ALL_SAMPLER_TYPES]
        if interface == "ubo" and loose:
            raise HarnessError("interface 'ubo' expects cbuffers as uniform blocks, but the "
                               f"program has plain uniforms: {sorted(u.name for u in loose)}")
        _bind_blocks(ctx, blocks, reflection, inputs, keep)
        _set_plain_uniforms(loose, reflection, inputs)
        _bind_samplers(ctx, sampler_uniforms, reflection, inputs, interface, keep)
        vao = _vertex_array(ctx, program, attributes, reflection, inputs, keep)

        targets = _render_targets(reflection)
        colors: dict[int, Any] = {}
        for index in range(max(targets, default=-1) + 1):
            components = targets[index][1] if index in targets else 4
            colors[index] = ctx.texture((width, height), components, dtype="f4")
            keep.append(colors[index])
        depth = ctx.depth_texture((width, height))
        keep.append(depth)
        framebuffer = ctx.framebuffer(color_attachments=[colors[i] for i in sorted(colors)],
                                      depth_attachment=depth)
        keep.append(framebuffer)

        framebuffer.use()
        framebuffer.depth_mask = True
        ctx.disable(moderngl.CULL_FACE | moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        vao.render(moderngl.TRIANGLES, instances=instances)

        images: dict[str, np.ndarray] = {}
        for index, (name, components) in sorted(targets.items()):
            raw = np.frombuffer(colors[index].read(), dtype=np.float32)
            images[name] = raw.reshape(height, width, components)[::-1].copy()
        depth_image = np.frombuffer(depth.read(), dtype=np.float32)
        depth_image = depth_image.reshape(height, width)[::-1].copy()
        if not targets:
            images["depth"] = depth_image
        return RenderResult(images, depth_image, ctx.info["GL_RENDERER"], ctx.info["GL_VERSION"])
    finally:
        for resource in reversed(keep):
            resource.release()


def capture_positions(vs_source: str, reflection: Reflection, inputs: Inputs) -> np.ndarray:
    """(instances, indices, 4) clip-space `gl_Position` of every index the variant draws.

    Transform feedback of the vertex shader alone ("ubo" interface), drawing the
    mesh's index buffer as points: each triangle's corners in draw order, exactly
    as the rasteriser would see them (skinning, instancing and any displacement in
    vtxFunc included).  For ground truths that trace what was drawn.
    """
    import moderngl

    ctx = gl_context()
    keep: list[Any] = []
    try:
        try:
            program = ctx.program(vertex_shader=vs_source, varyings=["gl_Position"])
        except moderngl.Error as error:
            raise HarnessError(f"the GL program does not build:\n{error}") from None
        keep.append(program)
        members = _members(program)
        attributes = [m for m in members.values() if isinstance(m, moderngl.Attribute)]
        uniforms = [m for m in members.values() if isinstance(m, moderngl.Uniform)]
        blocks = [m for m in members.values() if isinstance(m, moderngl.UniformBlock)]
        _bind_blocks(ctx, blocks, reflection, inputs, keep)
        _bind_samplers(ctx, [u for u in uniforms if u.gl_type in _ALL_SAMPLER_TYPES],
                       reflection, inputs, "ubo", keep)
        vao = _vertex_array(ctx, program, attributes, reflection, inputs, keep)
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        count = len(inputs.mesh.indices)
        output = ctx.buffer(reserve=instances * count * 16)
        keep.append(output)
        target = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1))])
        keep += [target, *target.color_attachments]
        target.use()  # surfaceless EGL has no default framebuffer; a draw needs one bound
        vao.transform(output, mode=moderngl.POINTS, instances=instances)
        return np.frombuffer(output.read(), np.float32).reshape(instances, count, 4).copy()
    finally:
        for resource in reversed(keep):
            resource.release()
