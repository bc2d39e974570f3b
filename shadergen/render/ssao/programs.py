"""The SSAO passes' HLSL, translated to GLSL by shadergen and linked into GL programs.

Every pass is an HLSL file under `shaders/` (a full-screen vertex shader plus one
pixel shader per pass), compiled with defines.  `glsl()` translates it with
shadergen's own translator (`build/translate.py`, `shadergen translate`), like any
user's plain HLSL.  The second path, glslang's HLSL front end -> SPIR-V ->
SPIRV-Cross GLSL 450, is the oracle: the chain can be run through either
(`TRANSLATORS`), and tests/test_ssao.py checks the two give the same AO, so the
renderer is also a cross-check of the translator.  Both keep what the binding
needs: the one cbuffer is a std140 block (all float4 members, so HLSL and std140
packing agree) and each texture's sampler uniform contains the texture's name.
"""

from __future__ import annotations

import functools
import tempfile
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from shadergen.tools.glslang import ToolError, find_tool

SHADERGEN = "shadergen translate"
SPIRV_CROSS = "glslang + SPIRV-Cross"
TRANSLATORS = (SHADERGEN, SPIRV_CROSS)
_SPIRV_CROSS_ARGS = ("--version", "450", "--no-es")
_GLSLANG_STAGES = {"vs": "vert", "ps": "frag"}


def shader_dir() -> Path:
    return Path(str(resources.files("shadergen.render.ssao") / "shaders"))


@functools.cache
def glsl(name: str, stage: str, defines: tuple[tuple[str, str], ...] = (),
         translator: str = SHADERGEN) -> str:
    """GLSL 450 for shaders/`name` (`stage` "vs" or "ps", entry `main`)."""
    path = shader_dir() / name
    if translator == SHADERGEN:
        from shadergen.build.translate import translate

        return translate(path, stage, "main", include_dirs=[shader_dir()],
                         defines=dict(defines)).text
    if translator == SPIRV_CROSS:
        return _spirv_cross_glsl(path, _GLSLANG_STAGES[stage], dict(defines))
    raise ValueError(f"unknown translator {translator!r}; known: {', '.join(TRANSLATORS)}")


def _spirv_cross_glsl(path: Path, stage: str, defines: Mapping[str, str]) -> str:
    """The oracle: glslang (HLSL) -> SPIR-V -> SPIRV-Cross."""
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


def program(ctx: Any, pixel: str, defines: Mapping[str, Any] | None = None,
            translator: str = SHADERGEN) -> Any:
    """A linked program: the full-screen vertex shader and shaders/`pixel` with `defines`."""
    key = tuple(sorted((k, str(v)) for k, v in (defines or {}).items()))
    return _linked(ctx, pixel, key, translator)


@functools.cache
def _linked(ctx: Any, pixel: str, defines: tuple[tuple[str, str], ...], translator: str) -> Any:
    return ctx.program(vertex_shader=glsl("fullscreen.vs.hlsl", "vs", (), translator),
                       fragment_shader=glsl(pixel, "ps", defines, translator))


def bind(program: Any, constants: Any, textures: Mapping[str, Any]) -> None:
    """Bind the constants buffer to the one uniform block and each texture to its sampler.

    A sampler uniform belongs to the longest texture name it contains (shadergen
    names it `<texture>_texel`, SPIRV-Cross `SPIRV_Cross_Combined<texture><sampler>`).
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
