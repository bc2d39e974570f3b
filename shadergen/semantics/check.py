"""`check`: parse a file, then type-check it (and a surface file's surface rules)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.frontend import ast
from shadergen.frontend.parse import is_surface, load_source
from shadergen.frontend.parser import parse_text
from shadergen.frontend.preprocessor import preprocess
from shadergen.semantics.checker import SemanticModel, analyze
from shadergen.semantics.material_params import material_params, render_state
from shadergen.semantics.stage_rules import check_vertex_stage
from shadergen.semantics.surface import (
    SurfaceStructs,
    check_entry_points,
    check_globals,
    check_pending_reads,
    check_registers,
    check_vertex_outputs,
    engine_include,
)
from shadergen.semantics.tessellation import check_tess_function, tess_settings
from shadergen.util.diagnostics import Diagnostic
from shadergen.util.source import Location


@dataclass
class CheckedUnit:
    """A parsed and type-checked file, with everything the checks found."""

    unit: ast.TranslationUnit
    model: SemanticModel
    surface: SurfaceStructs | None
    diagnostics: list[Diagnostic]
    files: list[str] = field(default_factory=list)  # the file and every include it read

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity.value == "error"]


def check(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
          defines: Mapping[str, str] | None = None,
          template_dirs: Sequence[Path] = ()) -> CheckedUnit:
    """Parse and type-check; syntax errors raise CompileError, semantic ones are collected.

    A surface sees the engine include and every pass's resources (`template_dirs` adds
    the user's passes); which pass may use which is the generator's check."""
    file = load_source(source_or_path)
    pre = preprocess(file, include_dirs, defines or {})
    unit = parse_text(pre.text, pre.source_map)
    diagnostics = list(pre.diagnostics)
    if is_surface(unit, file.path):
        structs = SurfaceStructs()
        model = analyze(unit, predeclared=[engine_include(tuple(template_dirs))],
                        surface=structs)
        diagnostics += check_entry_points(unit, Location(file, 1, 1))
        diagnostics += model.diagnostics
        diagnostics += check_pending_reads(structs)
        diagnostics += check_vertex_outputs(structs) + check_globals(unit)
        diagnostics += check_registers(unit) + check_vertex_stage(unit, model)
        diagnostics += material_params(unit)[1] + render_state(unit)[1]
        diagnostics += tess_settings(unit)[1] + check_tess_function(unit, model, structs)
        return CheckedUnit(unit, model, structs, diagnostics, list(pre.files))
    model = analyze(unit)
    return CheckedUnit(unit, model, None, diagnostics + model.diagnostics, list(pre.files))
