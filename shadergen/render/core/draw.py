"""The one draw path: a variant's program, its inputs bound by reflection, fixed state.

Renderers draw many objects into shared targets with `draw`; a single variant drawn
once into fresh float32 targets (`render`, what the crosscheck and the tests use) is
the same `draw` into targets made from its reflection.  Render state is pinned down:
depth test `<`, culling off, front faces clockwise as D3D has them (so gl_FrontFacing is
SV_IsFrontFace), alpha blending only when asked, so two translations of one
variant drawn with the same inputs must agree (~1e-5).  Triangles, or patches of
`patch_vertices` control points when the program has tessellation stages (for a
generated variant, its reflection's `stages.hull.control_points`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from shadergen.render.core.bindings import INTERFACES, bind
from shadergen.render.core.context import HarnessError, gl_context, gl_strings
from shadergen.render.core.program import Sources, program, tessellated
from shadergen.render.core.scene_inputs import Inputs
from shadergen.render.core.spirv_cross import spirv_cross_fixups
from shadergen.render.core.targets import RenderResult, for_reflection, result

Reflection = Mapping[str, Any]


@dataclass(frozen=True)
class DrawState:
    """What a draw may change: blending, depth writes, the patch size of a tessellated one."""

    blend: bool = False
    depth_write: bool = True
    patch_vertices: int | None = None   # tessellation: control points per patch


def draw(framebuffer: Any, sources: Sources, reflection: Reflection, inputs: Inputs,
         state: DrawState | None = None, interface: str = "ubo") -> None:
    """One draw of a variant (stage name -> GLSL) into the caller's framebuffer.

    `interface` is "ubo" (shadergen's GLSL) or "plain" (SPIRV-Cross with plain
    uniforms); see bindings.py.  Raises HarnessError when the program does not fit
    the reflection, e.g. an attribute at a location the reflection does not have or
    a uniform that matches no cbuffer member.
    """
    import moderngl

    state = state or DrawState()
    if interface not in INTERFACES:
        raise ValueError(f"interface must be one of {INTERFACES}, not {interface!r}")
    if interface == "plain":
        sources = spirv_cross_fixups(sources)
    patches = tessellated(sources)
    if patches and not state.patch_vertices:  # a generated variant's reflection says it
        hull = (reflection.get("stages") or {}).get("hull") or {}
        if hull.get("control_points"):
            state = replace(state, patch_vertices=hull["control_points"])
    if patches and not state.patch_vertices:
        raise HarnessError("a program with tessellation stages draws patches: "
                           "give DrawState(patch_vertices=N)")
    ctx = gl_context()
    keep: list[Any] = []
    try:
        vao = bind(ctx, program(ctx, sources), reflection, inputs, interface, keep)
        framebuffer.use()
        framebuffer.depth_mask = state.depth_write
        ctx.disable(moderngl.CULL_FACE)
        ctx.front_face = "cw"  # D3D's default front; the readback flip keeps it as seen
        if state.blend:
            ctx.enable(moderngl.BLEND)
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        else:
            ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        if patches:
            ctx.patch_vertices = state.patch_vertices
            vao.render(moderngl.PATCHES, instances=instances)
        else:
            vao.render(moderngl.TRIANGLES, instances=instances)
        framebuffer.depth_mask = True
        ctx.disable(moderngl.BLEND)
    finally:
        for resource in reversed(keep):
            resource.release()


def render(sources: Sources, reflection: Reflection, inputs: Inputs,
           size: tuple[int, int] | None = None, interface: str = "ubo",
           state: DrawState | None = None) -> RenderResult:
    """Draw the variant once into fresh targets; `size` (width, height) defaults to inputs.size.

    Pass a different `size` only with inputs made for it: `renderTargetSizeInv`
    and the projection's aspect come from `make_inputs(..., size=...)`.
    """
    if interface not in INTERFACES:
        raise ValueError(f"interface must be one of {INTERFACES}, not {interface!r}")
    ctx = gl_context()
    keep: list[Any] = []
    try:
        made, targets = for_reflection(ctx, reflection, size or inputs.size, keep)
        made.framebuffer.use()
        made.framebuffer.depth_mask = True
        made.framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        draw(made.framebuffer, sources, reflection, inputs, state, interface)
        return result(made, targets, *gl_strings())
    finally:
        for resource in reversed(keep):
            resource.release()


def capture_positions(sources: Sources, reflection: Reflection, inputs: Inputs) -> Any:
    """(instances, indices, 4) clip-space `gl_Position` of every index the variant draws.

    Transform feedback of the vertex shader alone ("ubo" interface), drawing the
    mesh's index buffer as points: each triangle's corners in draw order, exactly
    as the rasteriser sees them (skinning, instancing and any displacement in
    vtxFunc included).  For ground truths that trace what was drawn.  A tessellated
    variant is captured after its domain stage instead: (1, 3 x triangles, 4), every
    tessellated triangle's corners (`capture_tessellated`).
    """
    import moderngl
    import numpy as np

    if tessellated(sources):
        return capture_tessellated(sources, reflection, inputs)
    ctx = gl_context()
    keep: list[Any] = []
    try:
        try:
            linked = ctx.program(vertex_shader=sources["vertex"], varyings=["gl_Position"])
        except moderngl.Error as error:
            raise HarnessError(f"the GL program does not build:\n{error}") from None
        keep.append(linked)
        vao = bind(ctx, linked, reflection, inputs, "ubo", keep)
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        count = len(inputs.mesh.indices)
        output = ctx.buffer(reserve=instances * count * 16)
        keep.append(output)
        target = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1))])
        keep += [*target.color_attachments, target]
        target.use()  # surfaceless EGL has no default framebuffer; a draw needs one bound
        vao.transform(output, mode=moderngl.POINTS, instances=instances)
        return np.frombuffer(output.read(), np.float32).reshape(instances, count, 4).copy()
    finally:
        for resource in reversed(keep):
            resource.release()


def capture_tessellated(sources: Sources, reflection: Reflection, inputs: Inputs) -> Any:
    """(1, 3 x triangles, 4) clip-space corners of the triangles a tessellated variant's
    domain stage emits, by transform feedback of its vertex, hull and domain stages.

    The count is not known before the hull stage has run: a first draw counts the
    primitives generated (a GL query counts them whether or not they fit the buffer),
    the second captures them."""
    import moderngl
    import numpy as np

    from shadergen.render.core.patch_feedback import capture_patches

    ctx = gl_context()
    keep: list[Any] = []
    try:
        try:
            linked = ctx.program(vertex_shader=sources["vertex"],
                                 tess_control_shader=sources["hull"],
                                 tess_evaluation_shader=sources["domain"],
                                 varyings=["gl_Position"])
        except moderngl.Error as error:
            raise HarnessError(f"the GL program does not build:\n{error}") from None
        keep.append(linked)
        vao = bind(ctx, linked, reflection, inputs, "ubo", keep)
        instances = inputs.mesh.instance_count if inputs.mesh.instance else 1
        target = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1))])
        keep += [*target.color_attachments, target]
        target.use()
        ctx.patch_vertices = reflection["stages"]["hull"]["control_points"]
        count = len(inputs.mesh.indices)
        probe = ctx.buffer(reserve=16 * 3)
        keep.append(probe)
        query = ctx.query(primitives=True)
        with query:
            capture_patches(linked, vao, probe, count, instances)
        triangles = query.primitives
        output = ctx.buffer(reserve=max(triangles, 1) * 3 * 16)
        keep.append(output)
        capture_patches(linked, vao, output, count, instances)
        data = np.frombuffer(output.read(), np.float32)[:triangles * 12]
        return data.reshape(1, triangles * 3, 4).copy()
    finally:
        for resource in reversed(keep):
            resource.release()
