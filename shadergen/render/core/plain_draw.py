"""Drawing translated plain-HLSL vertex and pixel shaders, for cross-checks.

A pixel shader is drawn as one full-screen triangle whose vertex shader is HLSL
(`templates/translate/driver.vs.hlsl.j2`, written for the pixel shader's inputs and
translated by shadergen); every render target comes back as an array.  A vertex
shader runs on seeded attributes and its outputs are captured with transform
feedback.  Inputs and outputs are matched by location, so shadergen's GLSL and
SPIRV-Cross's (which spells them `in_var_<SEMANTIC>`) see the same data.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from shadergen.codegen.emit import render as render_template
from shadergen.render.core.compute import ComputeResources, bind_resources
from shadergen.render.core.context import gl_context
from shadergen.render.core.spirv_cross import frag_coord_upper_left

_LOCATED = re.compile(r"layout\(location = (\d+)\)\s+(?:flat\s+|noperspective\s+|centroid\s+)*"
                      r"(in|out)\s+(\w+)\s+(\w+)\s*;")
_COMPONENTS = {"float": 1, "int": 1, "uint": 1}


def _components(glsl_type: str) -> int:
    return _COMPONENTS.get(glsl_type) or int(glsl_type[-1])


def _kind(glsl_type: str) -> str:
    return "i4" if glsl_type.startswith(("int", "ivec")) else \
        "u4" if glsl_type.startswith(("uint", "uvec")) else "f4"


def located(source: str, direction: str) -> dict[int, tuple[str, str]]:
    """A GLSL program's `layout(location = i) in|out T name;`: location -> (type, name)."""
    return {int(loc): (kind, name) for loc, way, kind, name in _LOCATED.findall(source)
            if way == direction}


def capture_ps_hlsl(bindings: Mapping[str, Any]) -> str:
    """A pixel shader writing a domain shader's outputs to render targets, for comparing."""
    outputs = []
    for v in sorted(bindings["outputs"], key=lambda v: v["location"]):
        integer = v["type"].startswith(("int", "uint", "ivec", "uvec"))
        padding = ", 0.0f" * (4 - _components(v["type"]))
        outputs.append({**v, "modifier": "nointerpolation " if integer else "",
                        "padding": padding})
    return render_template("translate/driver.ps.hlsl.j2", {"outputs": outputs},
                           "driver.ps.hlsl")


# GLSL's interpolation qualifiers (the bindings') as HLSL's modifiers
_HLSL_INTERPOLATION = {"flat": "nointerpolation", "noperspective": "noperspective",
                       "centroid": "centroid", "sample": "sample"}


def driver_hlsl(bindings: Mapping[str, Any]) -> str:
    """The driving vertex shader's HLSL for a pixel shader with these bindings."""
    inputs = []
    for index, v in enumerate(sorted(bindings["inputs"], key=lambda v: v["location"])):
        integer = v["type"].startswith(("int", "uint", "ivec", "uvec"))
        qualifiers = ["flat"] if integer else v["interpolation"].split()
        # as the pixel shader reads them: Mesa refuses to link `sample` to a plain output
        modifier = "".join(f"{_HLSL_INTERPOLATION[q]} " for q in qualifiers
                           if q in _HLSL_INTERPOLATION)
        base, _, dims = v["hlsl_type"].partition("[")  # an array: a value per element
        sizes = [int(d) for d in re.findall(r"\d+", dims)]
        elements = [""]
        for size in sizes:
            elements = [f"{e}[{i}]" for e in elements for i in range(size)]
        inputs.append({**v, "index": index, "integer": integer, "modifier": modifier,
                       "base": base,
                       "dims": "".join(f"[{d}]" for d in sizes), "elements": elements})
    return render_template("translate/driver.vs.hlsl.j2", {"inputs": inputs}, "driver.vs.hlsl")


def draw_pixel(ps_source: str, vs_source: str, bindings: Mapping[str, Any],
               resources: ComputeResources, size: int = 32,
               oracle: bool = False) -> dict[str, np.ndarray]:
    """Each render target (by output semantic) and the depth after drawing the full-screen
    triangle with the depth test on (so SV_Depth counts)."""
    import moderngl

    ctx = gl_context()
    if oracle:
        ps_source = frag_coord_upper_left(ps_source)
    program = ctx.program(vertex_shader=vs_source, fragment_shader=ps_source)
    keep: list[Any] = [program]
    try:
        bind_resources(ctx, program, bindings, resources, oracle, keep)
        targets = {}
        outputs = sorted(bindings["outputs"], key=lambda o: o["location"])
        by_location = {o["location"]: o for o in outputs}
        # attachment i is draw buffer i, which location i writes: a location no output
        # takes gets a texture of its own, unread (GL leaves what lands there undefined)
        attachments = []
        for location in range(max(by_location, default=-1) + 1):
            output = by_location.get(location)
            texture = ctx.texture((size, size), 4,
                                  dtype=_kind(output["type"]) if output else "f4")
            keep.append(texture)
            attachments.append(texture)
            if output is not None:
                targets[output["name"]] = texture
        depth = ctx.depth_texture((size, size))
        keep.append(depth)
        framebuffer = ctx.framebuffer(color_attachments=attachments, depth_attachment=depth)
        keep.append(framebuffer)
        framebuffer.use()
        framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        vao = ctx.vertex_array(program, [])
        keep.append(vao)
        ctx.enable(moderngl.DEPTH_TEST)
        try:
            vao.render(vertices=3)
        finally:
            ctx.disable(moderngl.DEPTH_TEST)
        result = {}
        for output in outputs:
            texture = targets[output["name"]]
            data = np.frombuffer(texture.read(), _kind(output["type"])).reshape(size, size, 4)
            result[output["semantic"]] = data[..., :_components(output["type"])].copy()
        result["depth"] = np.frombuffer(depth.read(), "f4").reshape(size, size).copy()
        return result
    finally:
        for thing in reversed(keep):
            thing.release()


def run_vertex(source: str, bindings: Mapping[str, Any], resources: ComputeResources,
               attributes: Mapping[int, np.ndarray], count: int,
               oracle: bool = False) -> dict[str, np.ndarray]:
    """Every output of `count` vertices (by location, and gl_Position) via transform feedback."""
    ctx = gl_context()
    outputs = located(source, "out")
    position = ["gl_Position"] if "gl_Position =" in source else []
    names = position + [outputs[loc][1] for loc in sorted(outputs)]
    if not names:  # (an empty vertex shader: there is nothing to capture)
        return {}
    program = ctx.program(vertex_shader=source, varyings=names)
    keep: list[Any] = [program]
    try:
        bind_resources(ctx, program, bindings, resources, oracle, keep)
        inputs = located(source, "in")
        content = []
        for loc, (kind, name) in sorted(inputs.items()):
            if program.get(name, None) is None:  # declared but unread: the linker dropped it
                continue
            data = attributes[loc]
            buffer = ctx.buffer(np.ascontiguousarray(data).tobytes())
            keep.append(buffer)
            letter = {"f4": "f", "i4": "i", "u4": "u"}[_kind(kind)]
            content.append((buffer, f"{_components(kind)}{letter}", name))
        sizes = [4] * len(position) + [_components(outputs[loc][0]) for loc in sorted(outputs)]
        out = ctx.buffer(reserve=count * 4 * sum(sizes))
        keep.append(out)
        vao = ctx.vertex_array(program, content)
        keep.append(vao)
        import moderngl

        vao.transform(out, mode=moderngl.POINTS, vertices=count)
        return _split_capture(out.read(), count, sizes, len(position), outputs)
    finally:
        for thing in reversed(keep):
            thing.release()


def _split_capture(data: bytes, vertices: int, sizes: list[int], positions: int,
                   outputs: Mapping[int, tuple[str, str]]) -> dict[str, np.ndarray]:
    """A transform-feedback buffer (gl_Position first, if captured, then each located output
    in location order) as raw 32-bit words per output: `SV_Position`, `location<i>`."""
    raw = np.frombuffer(data, np.uint32).reshape(vertices, sum(sizes))
    keys = ["SV_Position"] * positions + [f"location{loc}" for loc in sorted(outputs)]
    result = {}
    column = 0
    for width, key in zip(sizes, keys, strict=True):
        result[key] = raw[:, column:column + width].copy()
        column += width
    return result


_PRIMITIVE_MODES = {"points": 0x0000, "lines": 0x0001, "triangles": 0x0004,
                    "lines_adjacency": 0x000A, "triangles_adjacency": 0x000C}
_PER_PRIMITIVE = {"points": 1, "lines": 2, "triangles": 3, "lines_adjacency": 4,
                  "triangles_adjacency": 6}


def run_geometry(gs_source: str, vs_source: str, bindings: Mapping[str, Any],
                 resources: ComputeResources, primitives: int = 4,
                 oracle: bool = False) -> dict[str, np.ndarray]:
    """Every vertex a geometry shader emits for `primitives` input primitives from the
    driving vertex shader, captured by transform feedback (gl_Position and each
    located output); the capture buffer starts zeroed, so fewer vertices compare too."""
    ctx = gl_context()
    outputs = located(gs_source, "out")
    position = ["gl_Position"] if "gl_Position =" in gs_source else []
    names = position + [outputs[loc][1] for loc in sorted(outputs)]
    if not names:  # (only built-ins transform feedback does not capture, or none)
        return {}
    program = ctx.program(vertex_shader=vs_source, geometry_shader=gs_source, varyings=names)
    keep: list[Any] = [program]
    try:
        bind_resources(ctx, program, bindings, resources, oracle, keep)
        sizes = [4] * len(position) + [_components(outputs[loc][0]) for loc in sorted(outputs)]
        primitive = bindings["input_primitive"]
        capacity = primitives * bindings["maxvertexcount"] * max(1, bindings.get(
            "instance") or 1)
        out = ctx.buffer(reserve=capacity * 4 * sum(sizes))
        keep.append(out)
        vao = ctx.vertex_array(program, [])
        keep.append(vao)
        vao.transform(out, mode=_PRIMITIVE_MODES[primitive],
                      vertices=primitives * _PER_PRIMITIVE[primitive])
        return _split_capture(out.read(), capacity, sizes, len(position), outputs)
    finally:
        for thing in reversed(keep):
            thing.release()


def merged_bindings(*stages: Mapping[str, Any]) -> dict[str, Any]:
    """The resources of several stages of one program, each once (by name)."""
    merged: dict[str, Any] = {}
    for key in ("constant_buffers", "textures", "samplers", "combined_samplers", "images",
                "storage_buffers"):
        seen: dict[str, Any] = {}
        for bindings in stages:
            for entry in bindings[key]:
                seen.setdefault(entry["name"], entry)
        merged[key] = list(seen.values())
    return merged


def run_tessellation(vs_source: str, hs_source: str, ds_source: str, ps_source: str,
                     hs_bindings: Mapping[str, Any], ds_bindings: Mapping[str, Any],
                     resources: ComputeResources, patch_vertices: int, patches: int = 2,
                     oracle: bool = False, size: int = 48) -> dict[str, np.ndarray]:
    """The `patches` tessellated patches rasterized (moderngl's transform feedback takes no
    patches), each domain shader output in its own float32 render target via
    `ps_source`, and the depth."""
    import moderngl

    ctx = gl_context()
    program = ctx.program(vertex_shader=vs_source, tess_control_shader=hs_source,
                          tess_evaluation_shader=ds_source, fragment_shader=ps_source)
    keep: list[Any] = [program]
    try:
        bind_resources(ctx, program, merged_bindings(hs_bindings, ds_bindings), resources,
                       oracle, keep)
        count = max(1, len(located(ps_source, "out")))
        targets = [ctx.texture((size, size), 4, dtype="f4") for _ in range(count)]
        depth = ctx.depth_texture((size, size))
        keep += [*targets, depth]
        framebuffer = ctx.framebuffer(color_attachments=targets, depth_attachment=depth)
        keep.append(framebuffer)
        framebuffer.use()
        framebuffer.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        vao = ctx.vertex_array(program, [])
        keep.append(vao)
        ctx.patch_vertices = patch_vertices
        ctx.enable(moderngl.DEPTH_TEST)
        try:
            vao.render(mode=moderngl.PATCHES, vertices=patches * patch_vertices)
        finally:
            ctx.disable(moderngl.DEPTH_TEST)
        result = {f"target{i}": np.frombuffer(t.read(), "f4").reshape(size, size, 4).copy()
                  for i, t in enumerate(targets)}
        result["depth"] = np.frombuffer(depth.read(), "f4").reshape(size, size).copy()
        return result
    finally:
        for thing in reversed(keep):
            thing.release()


def seeded_attributes(bindings: Mapping[str, Any], count: int,
                      seed: int = 1) -> dict[int, np.ndarray]:
    """Per vertex input location, `count` seeded values of its type."""
    rng = np.random.default_rng(seed + 1000)
    out = {}
    for v in bindings["inputs"]:
        shape = (count, _components(v["type"]))
        kind = _kind(v["type"])
        out[v["location"]] = (rng.uniform(-1, 1, shape).astype(np.float32) if kind == "f4"
                              else rng.integers(0, 8, shape).astype(kind))
    return out

