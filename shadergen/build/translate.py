"""`translate`: one entry point of a plain HLSL file as GLSL, SPIR-V or pruned HLSL.

The Python API the renderers use::

    from shadergen.build.translate import translate
    t = translate("ssao.hlsl", "ps", "main", include_dirs=["shaders"], target="glsl")
    t.text          # the GLSL 450 core program (or pruned HLSL; SPIR-V is t.spirv)
    t.bindings      # constant_buffers (slot, binding, members with offsets),
                    # combined_samplers (name, texture, sampler, unit), images (binding,
                    # format), storage_buffers (binding, element, stride), inputs/outputs
                    # (location, semantic), numthreads

`stage` is a suffix or name from the stage table (vs, ps, cs, ...).  User errors
(syntax, types, a construct GLSL cannot express) raise `CompileError`; a tool
that is missing or rejects what shadergen wrote raises `ToolError`.  The GLSL is
compiled by glslang's GLSL front end before it is returned, and the SPIR-V is
glslang's compile of the pruned HLSL, checked by spirv-val.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

from shadergen.codegen.stages import stage as stage_row
from shadergen.codegen.translate import TARGETS, Translation, translate_program
from shadergen.semantics.check import check
from shadergen.tools.glslang import ToolError
from shadergen.util.collector import collector_paused
from shadergen.util.diagnostics import CompileError, Diagnostic

__all__ = ["TARGETS", "Translation", "compile_pruned", "translate"]


def translate(path: str | Path, stage: str, entry: str,
              include_dirs: Sequence[str | Path] = (), defines: Mapping[str, str] | None = None,
              target: str = "glsl", validate: bool = True) -> Translation:
    """Translate `entry` of the HLSL file `path` as a `stage` shader to `target`."""
    with collector_paused():  # its tree, types and printer's pieces die by refcount on return
        return _translated(path, stage, entry, include_dirs, defines, target, validate)


def _translated(path: str | Path, stage: str, entry: str, include_dirs: Sequence[str | Path],
                defines: Mapping[str, str] | None, target: str, validate: bool) -> Translation:
    if target not in TARGETS:
        raise ValueError(f"unknown target '{target}': expected one of {', '.join(TARGETS)}")
    row = stage_row(stage)
    checked = check(path, include_dirs=include_dirs, defines=defines, reach=(entry,),
                    reach_hulls=row.name == "domain")
    if checked.errors:
        raise CompileError(checked.diagnostics)
    pruned, glsl, bindings = translate_program(checked, row.name, entry)
    result = Translation(target, row.name, entry, glsl, pruned, glsl, bindings,
                         files=list(checked.files), diagnostics=list(checked.diagnostics))
    if target == "hlsl":
        result.text = result.hlsl
    if target == "spirv":
        result.spirv = compile_pruned(result.hlsl, row.glslang, entry)
        result.text = ""
    if target == "glsl" and validate:
        check_glsl(glsl, row.glslang)
    return result


def compile_pruned(hlsl: str, glslang_stage: str, entry: str) -> bytes:
    """glslang's SPIR-V of pruned HLSL, validated by spirv-val."""
    from shadergen.tools.validate import validate_hlsl  # imported by what runs the tools

    with tempfile.TemporaryDirectory(prefix="shadergen-translate-") as folder:
        path = Path(folder) / f"{entry}.{glslang_stage}.hlsl"
        path.write_text(hlsl, encoding="utf-8")
        result = validate_hlsl(path, glslang_stage, entry)
    if result.user_errors:
        raise CompileError([Diagnostic.error(f"glslang: {d.message}") for d in
                            result.user_errors])
    if not result.ok or result.spirv is None:
        raise ToolError("glslang could not compile the pruned HLSL",
                        "\n".join(result.internal_errors))
    return result.spirv


def check_glsl(glsl: str, glslang_stage: str) -> None:
    """glslang's GLSL front end accepts the translation, or ToolError (shadergen's bug)."""
    from shadergen.tools.validate import validate_glsl

    with tempfile.TemporaryDirectory(prefix="shadergen-translate-") as folder:
        path = Path(folder) / f"translated.{glslang_stage}"
        path.write_text(glsl, encoding="utf-8")
        result = validate_glsl(path, glslang_stage)
    if not result.ok:
        raise ToolError("glslang rejected the translated GLSL (a shadergen bug)",
                        "\n".join(result.internal_errors) + "\n" + glsl)
