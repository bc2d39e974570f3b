"""The SPIR-V backend: each stage's generated HLSL compiled by glslang, as a binary file.

HLSL is always generated first (codegen/targets.py); this backend takes the HLSL
backend's program of the same stage and compiles it with glslang's HLSL front end
(`-D -V -e main`), the same compile that validates the HLSL, with its errors
blamed the same way: an error in the user's code is a `CompileError` at their
line, anything else a `SpirvError` (shadergen's bug).  The stage file
`<pass>.<mesh>.<suffix>.spv` holds the module's bytes; `validate` runs
spirv-val on it.  glslang writes no path or time into the module, so the same
HLSL gives the same bytes and a rebuild changes nothing.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from shadergen.codegen.backend import Backend, StageRequest
from shadergen.codegen.program import StageProgram, SurfaceView
from shadergen.codegen.reflection import reflected_stages
from shadergen.codegen.stages import Stage
from shadergen.codegen.targets import TARGETS
from shadergen.tools.validate import ValidationResult, validate_hlsl, validate_spirv
from shadergen.util.diagnostics import CompileError

ENTRY = "main"  # the generated HLSL's entry point in every stage


class SpirvError(Exception):
    """glslang or spirv-val failed on generated HLSL for a reason that is not the user's."""


class SpirvBackend(Backend):
    target = TARGETS["spirv"]

    def stage(self, surface: SurfaceView, request: StageRequest,
              context: Mapping[str, Any]) -> StageProgram:
        hlsl = TARGETS["hlsl"].backend().stage(surface, request, context)
        return self.stage_after(surface, request, context, hlsl)

    def stage_after(self, surface: SurfaceView, request: StageRequest,
                    context: Mapping[str, Any], hlsl: StageProgram) -> StageProgram:
        """glslang's SPIR-V of the HLSL program, compiled from a file of its own name (so
        the blame for an error follows its `#line` directives as in HLSL validation)."""
        assert isinstance(hlsl.text, str)
        with tempfile.TemporaryDirectory(prefix="shadergen-spirv-") as folder:
            path = Path(folder) / hlsl.filename
            path.write_text(hlsl.text, encoding="utf-8", newline="\n")
            result = validate_hlsl(path, request.stage.glslang, ENTRY)
        if result.user_errors:
            raise CompileError(result.user_errors)
        if not result.ok or result.spirv is None:
            raise SpirvError("\n".join(result.internal_errors) or
                             f"{hlsl.filename}: glslang made no SPIR-V")
        return StageProgram(self.filename(request), request.stage.name, result.spirv,
                            request.selection, hlsl.globals_read, language=self.name)

    def reflection_section(self, surface: SurfaceView, programs: list[StageProgram],
                           stage_names: Sequence[str]) -> dict[str, Any]:
        """`spirv`: each stage's module and its entry point (resources bind as the HLSL's
        registers: glslang gives `register(t3, space2)` binding 3 in descriptor set 2)."""
        files = {p.stage: p.filename for p in programs}
        return {name: ({"file": f"{surface.name}/{files[name]}", "entry": ENTRY}
                       if name in files else None)
                for name in reflected_stages(stage_names)}

    def validate(self, path: Path, stage: Stage) -> ValidationResult:
        return validate_spirv(path)
