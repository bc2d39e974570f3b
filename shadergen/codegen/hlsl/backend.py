"""The HLSL backend: the selected (pruned) declarations printed back as HLSL, `#line`
directives into the user's files, cbuffers trimmed to the members kept code reads."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from shadergen.analysis.prune import cbuffer_with_members
from shadergen.codegen.backend import Backend, StageRequest
from shadergen.codegen.emit import render
from shadergen.codegen.hlsl.line_printer import LineMappedPrinter
from shadergen.codegen.program import StageProgram, SurfaceView
from shadergen.codegen.stages import Stage
from shadergen.codegen.targets import TARGETS
from shadergen.frontend import ast
from shadergen.frontend.printer import HlslPrinter
from shadergen.tools.validate import ValidationResult, validate_hlsl


class HlslBackend(Backend):
    target = TARGETS["hlsl"]

    def stage(self, surface: SurfaceView, request: StageRequest,
              context: Mapping[str, Any]) -> StageProgram:
        """Print the selected items (pruned copies where the plan has them) into the template.

        With `trim`, cbuffers keep only the members kept code or the template reads;
        their explicit packoffsets keep every member where the full layout has it.
        """
        used = surface.globals_read(request.selection, request.plan) | request.template_reads
        groups: dict[str, list[ast.Node]] = {"engine": [], "user": [], "lighting": []}
        for item in request.selection.items:
            decl = request.plan.view.get(id(item)) or surface.lowering.lowered(item).decl
            if request.trim and isinstance(decl, ast.BufferDecl):
                decl = cbuffer_with_members(decl, used)
            groups[item.origin.split(":")[0]].append(decl)
        printer = HlslPrinter()
        filename = self.filename(request)
        text = render(request.templates["hlsl"], {
            **context, "stage": request.stage.name, "language": "hlsl",
            "frame": request.stage.frame("hlsl"),
            "defines": dict(sorted(surface.defines.items())),
            "engine_declarations": "\n\n".join(printer.print(d).rstrip("\n")
                                                for d in groups["engine"]),
            "user_declarations": _user_text(groups["user"]),
            "lighting_declarations": "\n\n".join(printer.print(d).rstrip("\n")
                                                  for d in groups["lighting"]),
        }, filename, surface.template_dirs)
        return StageProgram(filename, request.stage.name, text, request.selection, used,
                            language="hlsl")

    def validate(self, path: Path, stage: Stage) -> ValidationResult:
        return validate_hlsl(path, stage.glslang)


def _user_text(decls: list[ast.Node]) -> str:
    return LineMappedPrinter().declarations(decls) if decls else ""
