"""The VCT compute shaders' HLSL, translated to GLSL and linked, and their binding.

Every pass is an HLSL compute shader under `shaders/`; `glsl()` translates it with
shadergen's own translator like any user's plain HLSL, or -- the oracle, kept for
tests/test_vct.py -- with glslang -> SPIR-V -> SPIRV-Cross.  `run()` binds by name, so
either translation binds the same way: the one cbuffer's block to binding 0, each
sampled texture to the sampler uniform containing its name (shadergen spells it
`<texture>_<sampler>`, SPIRV-Cross `SPIRV_Cross_Combined<texture><sampler>`), each image
to the image uniform of its name, each storage buffer to the block of its name
(shadergen's `<name>_buffer`, glslang's and so SPIRV-Cross's `<name>`).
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
GL_FORMATS = {"r32ui": 0x8236, "rgba32f": 0x8814}


def shader_dir() -> Path:
    return Path(str(resources.files("shadergen.render.vct") / "shaders"))


@functools.cache
def glsl(name: str, defines: tuple[tuple[str, str], ...] = (),
         translator: str = SHADERGEN) -> str:
    """GLSL 450 of the compute shader shaders/`name` (entry `main`)."""
    path = shader_dir() / name
    if translator == SHADERGEN:
        from shadergen.build.translate import translate

        return translate(path, "cs", "main", include_dirs=[shader_dir()],
                         defines=dict(defines)).text
    if translator == SPIRV_CROSS:
        return _spirv_cross(path, dict(defines))
    raise ValueError(f"unknown translator {translator!r}; known: {', '.join(TRANSLATORS)}")


def _spirv_cross(path: Path, defines: Mapping[str, str]) -> str:
    with tempfile.TemporaryDirectory(prefix="shadergen-vct-") as folder:
        spirv = Path(folder) / "pass.spv"
        args = ["-D", "-V", "-S", "comp", "-e", "main", f"-I{path.parent}",
                *(f"-D{k}={v}" for k, v in sorted(defines.items())), "-o", str(spirv), str(path)]
        result = find_tool("glslangValidator").run(args)
        if result.returncode != 0 or not spirv.is_file():
            raise ToolError(f"glslang rejected {path.name}",
                            (result.stdout + result.stderr).decode(errors="replace"))
        cross = find_tool("spirv-cross").run(["--version", "450", "--no-es", str(spirv)])
        if cross.returncode != 0:
            raise ToolError(f"spirv-cross failed on {path.name}",
                            (cross.stdout + cross.stderr).decode(errors="replace"))
        return cross.stdout.decode()


@functools.cache
def _linked(ctx: Any, name: str, defines: tuple[tuple[str, str], ...], translator: str) -> Any:
    return ctx.compute_shader(glsl(name, defines, translator))


def compute(ctx: Any, name: str, defines: Mapping[str, Any] | None = None,
            translator: str = SHADERGEN) -> Any:
    """The linked compute program of shaders/`name` with `defines` (cached per context)."""
    key = tuple(sorted((k, str(v)) for k, v in (defines or {}).items()))
    return _linked(ctx, name, key, translator)


@functools.cache
def _image_units(source: str) -> dict[str, int]:
    """image name -> its `layout(binding = N)` (moderngl cannot set an image uniform's unit,
    so each image is bound to the unit its declaration names)."""
    import re

    found = re.findall(r"layout\(binding\s*=\s*(\d+),\s*\w+\)\s*uniform\s+(?:\w+\s+)*?"
                       r"[iu]?image\w+\s+(\w+)\s*;", source)
    return {name: int(unit) for unit, name in found}


@functools.cache
def _local_size(source: str) -> tuple[int, int, int]:
    import re

    found = re.search(r"local_size_x\s*=\s*(\d+),\s*local_size_y\s*=\s*(\d+),"
                      r"\s*local_size_z\s*=\s*(\d+)", source)
    assert found is not None, "a compute shader without local_size"
    x, y, z = (int(v) for v in found.groups())
    return x, y, z


def run(ctx: Any, name: str, threads: tuple[int, int, int], constants: Any,
        textures: Mapping[str, Any], images: Mapping[str, tuple[Any, int, str]],
        defines: Mapping[str, Any] | None = None, translator: str = SHADERGEN,
        buffers: Mapping[str, Any] | None = None) -> None:
    """Dispatch shaders/`name` over `threads` (x, y, z) with its resources bound.

    `images`: name -> (texture, mip level, GL format name); every image is bound
    read-write; `buffers`: name -> storage buffer.  A memory barrier follows, so the
    next pass sees what this one wrote.
    """
    import moderngl

    key = tuple(sorted((k, str(v)) for k, v in (defines or {}).items()))
    program = _linked(ctx, name, key, translator)
    texture_unit = buffer_unit = 0
    image_units = _image_units(glsl(name, key, translator))
    storage = {spelling: buffer for hlsl, buffer in (buffers or {}).items()
               for spelling in (hlsl, f"{hlsl}_buffer")}
    for uniform in program:
        member = program[uniform]
        if isinstance(member, moderngl.UniformBlock):
            member.binding = 0
            continue
        if isinstance(member, moderngl.StorageBlock):
            if uniform in storage:
                member.binding = buffer_unit
                storage[uniform].bind_to_storage_buffer(buffer_unit)
                buffer_unit += 1
            continue
        if not isinstance(member, moderngl.Uniform):
            continue
        if uniform in images:
            texture, level, fmt = images[uniform]
            texture.bind_to_image(image_units[uniform], read=True, write=True, level=level,
                                  format=GL_FORMATS[fmt])
            continue
        owners = [t for t in textures if t in uniform]
        if owners:
            textures[max(owners, key=len)].use(location=texture_unit)
            member.value = texture_unit
            texture_unit += 1
    if constants is not None:
        constants.bind_to_uniform_block(0)
    size = _local_size(glsl(name, key, translator))
    program.run(*(-(-t // s) for t, s in zip(threads, size, strict=True)))
    ctx.memory_barrier()
