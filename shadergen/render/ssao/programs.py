"""The SSAO passes' HLSL, translated to GLSL and linked into GL programs.

Every pass is an HLSL file under `shaders/` (a full-screen vertex shader plus one
pixel shader per pass), compiled with defines.  The deliverable path is
shadergen's own translator (`shadergen translate`, the translate issue).  Until
it is on main, the INTERIM path is glslang's HLSL front end -> SPIR-V ->
SPIRV-Cross GLSL 450 (`INTERIM_TRANSLATOR`); `translator()` says which one ran,
and the benchmark records it.  Both keep the HLSL's resources findable: the one
cbuffer is a std140 block named `SsaoConstants` (all float4 members, so HLSL and
std140 packing agree), and each texture's sampler uniform contains the texture's
name.
"""

from __future__ import annotations

import functools
import tempfile
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from shadergen.tools.glslang import ToolError, find_tool

INTERIM_TRANSLATOR = "glslang + SPIRV-Cross (interim, until shadergen translate lands)"
_SPIRV_CROSS_ARGS = ("--version", "450", "--no-es")


def shader_dir() -> Path:
    return Path(str(resources.files("shadergen.render.ssao") / "shaders"))


def translator() -> str:
    """The name of the HLSL -> GLSL path `glsl()` uses."""
    return INTERIM_TRANSLATOR


@functools.cache
def glsl(name: str, stage: str, defines: tuple[tuple[str, str], ...] = ()) -> str:
    """GLSL 450 for shaders/`name` (`stage` "vert" or "frag", entry `main`)."""
    return _interim_glsl(shader_dir() / name, stage, dict(defines))


def _interim_glsl(path: Path, stage: str, defines: Mapping[str, str]) -> str:
    """INTERIM: glslang (HLSL) -> SPIR-V -> SPIRV-Cross.  Replace with shadergen translate."""
    with tempfile.TemporaryDirectory(prefix="shadergen-ssao-") as folder:
        spirv = Path(folder) / "pass.spv"
        args = ["-D", "-V", "-S", stage, "-e", "main", f"-I{path.parent}",
                *(f"-D{k}={v}" for k, v in sorted(defines.items())), "-o", str(spirv), str(path)]
        result = find_tool("glslangValidator").run(args)
        if result.returncode != 0 or not spirv.is_file():
            raise ToolError(f"glslang rejected {path.name}",
                            (result.stdout + result.stderr).decode(errors="replace"))
        cross = find_tool("spirv-cross").run([*_SPIRV_CROSS_ARGS, str(spirv)])
        if cross.returncode != 0:
            raise ToolError(f"spirv-cross failed on {path.name}",
                            (cross.stdout + cross.stderr).decode(errors="replace"))
        return cross.stdout.decode()


def program(ctx: Any, pixel: str, defines: Mapping[str, Any] | None = None) -> Any:
    """A linked program: the full-screen vertex shader and shaders/`pixel` with `defines`."""
    key = tuple(sorted((k, str(v)) for k, v in (defines or {}).items()))
    return _linked(ctx, pixel, key)


@functools.cache
def _linked(ctx: Any, pixel: str, defines: tuple[tuple[str, str], ...]) -> Any:
    return ctx.program(vertex_shader=glsl("fullscreen.vs.hlsl", "vert"),
                       fragment_shader=glsl(pixel, "frag", defines))


def bind(program: Any, constants: Any, textures: Mapping[str, Any]) -> None:
    """Bind the constants buffer to the `SsaoConstants` block and each texture to its sampler.

    A sampler uniform belongs to the longest texture name it contains (SPIRV-Cross
    names it `SPIRV_Cross_Combined<texture><sampler>`, shadergen `<texture>_...`).
    """
    import moderngl

    unit = 0
    for name in program:
        member = program[name]
        if isinstance(member, moderngl.UniformBlock):
            member.binding = 0
            continue
        owners = [t for t in textures if t in name]
        if not owners or not isinstance(member, moderngl.Uniform):
            continue
        textures[max(owners, key=len)].use(location=unit)
        member.value = unit
        unit += 1
    constants.bind_to_uniform_block(0)
