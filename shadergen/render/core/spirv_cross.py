"""SPIRV-Cross's GLSL made to link and to mean what the HLSL means (interface "plain").

Two fix-ups, applied per stage before the program is built: each stage's plain
uniform struct instances get the stage's suffix (`stage_unique_uniforms`), and a
pixel shader gets `layout(origin_upper_left) in vec4 gl_FragCoord;`
(`frag_coord_upper_left`), which SPIRV-Cross leaves out for GL.  A third, for
domain shaders whose spacing the caller knows (`tessellation_spacing`), restores
what SPIRV-Cross drops from the hull shader.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

from shadergen.codegen.stages import stage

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



_DOMAIN_LAYOUT = re.compile(r"^layout\((triangles|quads|isolines)\) in;", re.MULTILINE)


def tessellation_spacing(source: str, spacing: str, winding: str = "ccw") -> str:
    """Give a domain shader's input layout the hull stage's spacing and winding.

    glslang puts HLSL's [partitioning] and [outputtopology] on the hull shader's SPIR-V
    (where Vulkan allows them), and SPIRV-Cross's GLSL drops them there, leaving GL's
    default equal spacing on the domain shader: a fractional_odd hull would tessellate
    differently.  `spacing` is GLSL's (`fractional_odd_spacing`, ...).
    """
    return _DOMAIN_LAYOUT.sub(lambda m: f"layout({m[1]}, {spacing}, {winding}) in;", source,
                              count=1)


def spirv_cross_fixups(sources: Mapping[str, str | None]) -> dict[str, str | None]:
    """What interface "plain" does to SPIRV-Cross output (stage name -> GLSL) before linking."""
    fixed: dict[str, str | None] = {}
    for name, source in sources.items():
        if source is not None:
            source = stage_unique_uniforms(source, stage(name).suffix)
            if name == "pixel":
                source = frag_coord_upper_left(source)
        fixed[name] = source
    return fixed
