"""The front end's public entries: `parse` (preprocess, parse) and `check` (then analyze)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from . import ast
from .ast import TranslationUnit
from .diagnostics import Diagnostic
from .material_params import material_params, render_state
from .parser import parse_text
from .preprocessor import PreprocessedSource, preprocess
from .semantics import SemanticModel, analyze
from .source import Location, SourceFile
from .surface import (
    SurfaceStructs,
    check_entry_points,
    check_globals,
    check_pending_reads,
    check_vertex_outputs,
    engine_include,
)


def load_source(source_or_path: str | Path) -> SourceFile:
    """A `Path`, or a `str` naming an existing file, is read; any other `str` is source text."""
    if isinstance(source_or_path, Path):
        return SourceFile.read(source_or_path)
    text = source_or_path
    if "\n" not in text and len(text) < 4096 and Path(text).is_file():
        return SourceFile.read(text)
    return SourceFile("<input>", text.removeprefix("\ufeff"))


def preprocess_source(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
                      defines: Mapping[str, str] | None = None) -> PreprocessedSource:
    return preprocess(load_source(source_or_path), include_dirs, defines or {})


def parse(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
          defines: Mapping[str, str] | None = None) -> TranslationUnit:
    """Preprocess and parse HLSL or a surface file; bad input raises `CompileError`."""
    pre = preprocess_source(source_or_path, include_dirs, defines)
    return parse_text(pre.text, pre.source_map)


def is_surface(unit: ast.TranslationUnit, path: str | None) -> bool:
    """`*.surf.hlsl` files are surfaces; so is source text with surface blocks or entries."""
    if path is not None and path != "<input>":
        return path.endswith(".surf.hlsl")
    return any(isinstance(d, ast.RenderTypeBlock | ast.ShaderConstantBlock |
                          ast.TextureResourceBlock) or
               (isinstance(d, ast.FunctionDecl) and d.name in ("vtxFunc", "sufFunc"))
               for d in unit.decls)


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
          defines: Mapping[str, str] | None = None) -> CheckedUnit:
    """Parse and type-check; syntax errors raise CompileError, semantic ones are collected."""
    file = load_source(source_or_path)
    pre = preprocess(file, include_dirs, defines or {})
    unit = parse_text(pre.text, pre.source_map)
    diagnostics = list(pre.diagnostics)
    if is_surface(unit, file.path):
        structs = SurfaceStructs()
        model = analyze(unit, predeclared=[engine_include()], surface=structs)
        diagnostics += check_entry_points(unit, Location(file, 1, 1))
        diagnostics += model.diagnostics
        diagnostics += check_pending_reads(structs)
        diagnostics += check_vertex_outputs(structs) + check_globals(unit)
        diagnostics += material_params(unit)[1] + render_state(unit)[1]
        return CheckedUnit(unit, model, structs, diagnostics, list(pre.files))
    model = analyze(unit)
    return CheckedUnit(unit, model, None, diagnostics + model.diagnostics, list(pre.files))
