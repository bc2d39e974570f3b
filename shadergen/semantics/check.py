"""`check`: parse a file, then type-check it (and a surface file's surface rules)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.frontend import ast
from shadergen.frontend.parse import is_surface, load_source
from shadergen.frontend.parser import parse_text
from shadergen.frontend.preprocessor import preprocess
from shadergen.frontend.reach import blank_unreached
from shadergen.semantics.checker import SemanticModel, analyze
from shadergen.semantics.keywords import (
    Keywords,
    check_tested_names,
    check_untested_sets,
    declared_keywords,
    keyword_sets,
)
from shadergen.semantics.keywords import defines as keyword_defines
from shadergen.semantics.material_params import material_params, render_state
from shadergen.semantics.sampler_blocks import surface_sampler_states
from shadergen.semantics.stage_rules import check_vertex_stage
from shadergen.semantics.surface import (
    SurfaceStructs,
    check_entry_points,
    check_globals,
    check_pending_reads,
    check_per_light_inputs,
    check_registers,
    check_vertex_outputs,
    engine_include,
)
from shadergen.semantics.tessellation import check_tess_function, tess_settings
from shadergen.util.diagnostics import Diagnostic
from shadergen.util.source import Location, SourceFile


@dataclass
class CheckedUnit:
    """A parsed and type-checked file, with everything the checks found."""

    unit: ast.TranslationUnit
    model: SemanticModel
    surface: SurfaceStructs | None
    diagnostics: list[Diagnostic]
    files: list[str] = field(default_factory=list)  # the file and every include it read
    keywords: Keywords = field(default_factory=Keywords)  # the surface's keyword sets
    combination: tuple[str, ...] = ()  # the keywords this check had enabled
    tested: frozenset[str] = frozenset()  # names its conditionals tested for definition

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity.value == "error"]


def check(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
          defines: Mapping[str, str] | None = None,
          template_dirs: Sequence[Path] = (),
          keywords: Sequence[str] | None = None,
          reach: Sequence[str] | None = None, reach_hulls: bool = True) -> CheckedUnit:
    """Parse and type-check; syntax errors raise CompileError, semantic ones are collected.

    A surface sees the engine include and every pass's resources (`template_dirs` adds
    the user's passes); which pass may use which is the generator's check.  `keywords`:
    the keyword combination to check (its keywords defined); None checks every
    combination the surface's `Keywords` block makes and returns the default one, with
    what any combination found.  `reach` (a plain HLSL file, not a surface, not source
    text): only the functions these entry points can reach are parsed and checked
    (`frontend/reach.py`), and the file's hull shaders if `reach_hulls` (a domain shader
    reads them)."""
    file = load_source(source_or_path)  # read once, for the keyword scan and every check
    if keywords is not None:
        return _check_one(file, include_dirs, defines, template_dirs, keywords, reach,
                          reach_hulls)
    declared = declared_keywords(file.text)
    if not declared.sets:  # no keywords, or a bad Keywords block: reported as it is
        return _check_one(file, include_dirs, defines, template_dirs, (), reach,
                          reach_hulls)
    combinations = declared.combinations()
    results = [_check_one(file, include_dirs, defines, template_dirs, c, reach, reach_hulls)
               for c in combinations]
    default = results[0]
    default.diagnostics += check_untested_sets(
        default.keywords, set().union(*(r.tested for r in results)))
    seen = {(d.message, str(d.location)) for d in default.diagnostics}
    for combination, result in zip(combinations[1:], results[1:], strict=True):
        for d in result.diagnostics:
            if (d.message, str(d.location)) not in seen:
                seen.add((d.message, str(d.location)))
                default.diagnostics.append(dataclasses.replace(
                    d, message=f"{d.message} [keywords: {' '.join(combination) or '_'}]"))
    return default


def _check_one(file: SourceFile, include_dirs: Sequence[str | Path],
               defines: Mapping[str, str] | None, template_dirs: Sequence[Path],
               combination: Sequence[str], reach: Sequence[str] | None = None,
               reach_hulls: bool = True) -> CheckedUnit:
    given = dict(defines or {})
    pre = preprocess(file, include_dirs, {**given, **keyword_defines(combination)}, reuse=True)
    text = pre.text
    if reach is not None and file.path != "<input>" and not file.path.endswith(".surf.hlsl"):
        text = blank_unreached(text, reach, reach_hulls)  # plain HLSL (surfaces are never cut)
    unit = parse_text(text, pre.source_map)
    diagnostics = list(pre.diagnostics)
    if is_surface(unit, file.path):
        structs = SurfaceStructs()
        model = analyze(unit, predeclared=[engine_include(tuple(template_dirs))],
                        surface=structs)
        keywords, problems = keyword_sets(unit)
        diagnostics += problems + check_tested_names(keywords, pre.tested, given)
        diagnostics += check_entry_points(unit, Location(file, 1, 1))
        diagnostics += model.diagnostics
        diagnostics += check_pending_reads(structs) + check_per_light_inputs(unit, structs)
        diagnostics += check_vertex_outputs(structs) + check_globals(unit)
        diagnostics += check_registers(unit) + check_vertex_stage(unit, model)
        diagnostics += material_params(unit)[1] + render_state(unit)[1]
        diagnostics += tess_settings(unit)[1] + check_tess_function(unit, model, structs)
        diagnostics += surface_sampler_states(unit)[1]
        return CheckedUnit(unit, model, structs, diagnostics, list(pre.files), keywords,
                           tuple(combination), frozenset(name for name, _ in pre.tested))
    model = analyze(unit)
    return CheckedUnit(unit, model, None, diagnostics + model.diagnostics, list(pre.files))
