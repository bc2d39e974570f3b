"""From a checked surface to the stage programs and reflection of each (pass, mesh type).

For one variant: select what each stage needs (`selection`), synthesize the
surface structs (`interface`), print the selected declarations lowered to plain
HLSL (`lowering`, `line_printer`) and render them into the pass and mesh
templates (`emit`).  Registers and cbuffer layouts are fixed per surface, so every
variant of a surface binds its resources in the same slots.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.analysis.prune import cbuffer_with_members
from shadergen.analysis.selection import (
    Item,
    ProgramIndex,
    Selection,
    pixel_only,
    select,
    side_effects,
)
from shadergen.analysis.stage_plan import Plan, StagePlan, plan_pruned
from shadergen.codegen.emit import render
from shadergen.codegen.hlsl.line_printer import LineMappedPrinter
from shadergen.codegen.interface import Field, build_interface
from shadergen.codegen.lowering import Lowering
from shadergen.codegen.mesh_types import MeshType
from shadergen.codegen.passes import PASS_RESOURCES, PassSpec
from shadergen.codegen.program import StageProgram, Variant
from shadergen.codegen.reflection import build_reflection
from shadergen.frontend import ast
from shadergen.frontend.parse import parse
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics import types as T
from shadergen.semantics.check import CheckedUnit
from shadergen.semantics.checker import SemanticModel, analyze
from shadergen.semantics.material_params import (
    MaterialParam,
    RenderState,
    material_params,
    render_state,
)
from shadergen.semantics.surface import VERTEX_INPUTS, SurfaceStructs, engine_include
from shadergen.semantics.symbols import Symbol
from shadergen.util.diagnostics import CompileError, Diagnostic, Note
from shadergen.util.naming import surface_name
from shadergen.util.source import Location, Span

VERTEX_ENTRY = "vtxFunc"
SURFACE_ENTRY = "sufFunc"


@functools.lru_cache(maxsize=16)
def _default_lighting(path: Path) -> tuple[ast.TranslationUnit, SemanticModel, SurfaceStructs]:
    """A pass's default lighting function, parsed and analyzed once per process."""
    unit = parse(path)
    structs = SurfaceStructs()
    model = analyze(unit, predeclared=[engine_include()], surface=structs)
    if model.errors:  # a user pass's lighting file: its author's input error
        raise CompileError(model.errors)
    return unit, model, structs


@dataclass
class SurfaceProgram:
    """A checked surface, indexed and lowered once for all its variants."""

    checked: CheckedUnit
    path: str
    defines: Mapping[str, str] = field(default_factory=dict)
    template_dirs: Sequence[Path] = ()

    def __post_init__(self) -> None:
        self.name = surface_name(self.path)
        self.index = ProgramIndex()
        self.index.add_unit(engine_include(), "engine", self.checked.model)
        self.index.add_unit(self.checked.unit, "user", self.checked.model)
        self.lowering = Lowering(self.index)
        self.params: list[MaterialParam] = material_params(self.checked.unit)[0]
        self.render_state: RenderState = render_state(self.checked.unit)[0]
        self._lighting: dict[str, tuple[list[Item], SurfaceStructs]] = {}
        self._plans: dict[tuple[str, str, bool], Plan] = {}

    # ------------------------------------------------------------ lookups

    def vertex_outputs(self) -> dict[str, T.Type]:
        assert self.checked.surface is not None
        return dict(self.checked.surface.vertex_outputs)

    def fields_read(self, selection: Selection, struct: str) -> set[str]:
        """Fields of surface struct `struct` that the selected (unpruned) code uses."""
        assert self.checked.surface is not None
        nodes = _node_ids(selection)
        return {u.name for u in self.checked.surface.uses
                if u.struct == struct and id(u.node) in nodes}

    def function_item(self, name: str) -> Item | None:
        """The surface's definition of function `name` (an entry point, a helper)."""
        found = [i for i in self.index.named(name, ["user"])
                 if i.is_function and i.decl.body is not None]
        return found[0] if found else None

    def _engine(self, names: Sequence[str]) -> list[Item]:
        return [i for n in names for i in self.index.named(n, ["engine"])]

    def _light_function(self, spec: PassSpec) -> tuple[Item | None, SurfaceStructs | None]:
        """The surface's own lighting function for the pass, else the pass's default."""
        if spec.light_function is None:
            return None, None
        own = self.function_item(spec.light_function)
        if own is not None:
            return own, None
        if spec.default_lighting is None:
            raise CompileError(Diagnostic.error(
                f"pass '{spec.name}' calls '{spec.light_function}', which the surface does not "
                f"define", _file_start(self.checked)))
        key = str(spec.default_lighting)
        if key not in self._lighting:
            unit, model, structs = _default_lighting(spec.default_lighting)
            start = len(self.index.items)
            self.index.add_unit(unit, f"lighting:{spec.name}", model)
            self._lighting[key] = (self.index.items[start:], structs)
        items, structs = self._lighting[key]
        return next(i for i in items if i.is_function), structs

    # ------------------------------------------------------------ variants

    def _model_of(self, decl: ast.FunctionDecl) -> SemanticModel:
        item = self.index.owner.get(id(decl))
        return item.model if item is not None else self.checked.model

    def variant(self, spec: PassSpec, mesh: MeshType, prune: bool = True,
                stable_cbuffers: bool = False, glsl: bool = False) -> Variant:
        """One variant; `prune=False` keeps whole functions (the unpruned programs);
        `glsl` adds the GLSL stages (`<pass>.<mesh>.vs.glsl`, `.ps.glsl`)."""
        structs = self.checked.surface
        assert structs is not None
        vertex_root = self.function_item(VERTEX_ENTRY)
        surface_root = self.function_item(SURFACE_ENTRY)
        assert vertex_root is not None and surface_root is not None
        provided = [i for i in self.index.items
                    if i.origin == "engine" and i.names and set(i.names) <= mesh.provides]
        light_item, light_structs = self._light_function(spec)
        ps_roots = [surface_root, *self._engine(spec.uses)]
        if light_item is not None:
            ps_roots.append(light_item)
        # The whole program decides the checks and whether a pixel shader runs at all.
        vs_all = select(self.index, [vertex_root], excluded=provided)
        ps_all = select(self.index, ps_roots)
        _check_vertex_stage(vs_all)
        omitted = None
        if spec.pixel_shader == "side-effects" and not side_effects(ps_all):
            omitted = "the pass writes no render target and the pixel code has no side effects"
        self._check_resources(spec, mesh, vs_all, ps_all if omitted is None else None)

        if prune:  # the analysis does not depend on the mesh type: once per pass
            key = (spec.name, str(spec.folder), omitted is None)
            if key not in self._plans:
                written = {u.name for u in structs.uses
                           if u.struct == "SUF_FUNC_OUTPUT" and u.write}
                self._plans[key] = plan_pruned(
                    self.index, self._model_of, spec.name, spec.surface_outputs, light_item,
                    surface_root, vertex_root, structs.vertex_outputs,
                    has_pixel=omitted is None, written=written)
            plan = self._plans[key]
        else:
            plan = Plan(StagePlan(kept=_node_ids(vs_all)), StagePlan(kept=_node_ids(ps_all)))
        uses = list(structs.uses) + (list(light_structs.uses) if light_structs else [])

        def kept(stage: StagePlan, struct: str) -> set[str]:
            return {u.name for u in uses if u.struct == struct and id(u.node) in stage.kept}

        vertex_reads = kept(plan.vertex, "VTX_FUNC_INPUT")
        engine_reads = (self._names_read(plan.vertex, mesh.provides) if prune
                        else set(mesh.provides))
        inputs = [n for n in VERTEX_INPUTS if n in vertex_reads]
        mesh_reads = mesh.uses_for(inputs, engine_reads)
        vs = select(self.index, [vertex_root, *self._engine(mesh_reads)], excluded=provided,
                    view=plan.vertex.view)
        ps = select(self.index, ps_roots, view=plan.pixel.view)
        carried = kept(plan.vertex, "VTX_FUNC_OUTPUT") | (
            kept(plan.pixel, "SUF_FUNC_INPUT") if omitted is None else set())
        interpolants = {n: t for n, t in structs.vertex_outputs.items()
                        if n == "position" or n in carried}
        interface = build_interface(mesh, vertex_reads, interpolants,
                                    kept(plan.pixel, "SUF_FUNC_OUTPUT"),
                                    kept(plan.pixel, "LIGHT_FUNC_INPUT"), engine_reads)
        targets = tuple(Field(t.name, T.numeric_type_by_name(t.type), t.semantic)
                        for t in spec.targets)
        stem = f"{spec.name}.{mesh.name}"
        context = {
            "surface_name": self.name, "source": self.path, "pass_": spec, "mesh": mesh,
            "interface": interface, "targets": targets,
            "surface_fields": [f.name for f in interface.surface_outputs],
            "light_function": spec.light_function if light_item is not None else None,
            "engine_reads": sorted(engine_reads),
            "language": "hlsl", "frame": "frame/ps.hlsl.j2",
        }
        trim = prune and not stable_cbuffers
        stages = [self._stage(f"{stem}.vs.hlsl", "vertex", spec.vertex_template, vs,
                              plan.vertex, context, trim, set(mesh_reads))]
        if omitted is None:
            stages.append(self._stage(f"{stem}.ps.hlsl", "pixel", spec.pixel_template, ps,
                                      plan.pixel, context, trim, set(spec.uses)))
        reflection = build_reflection(self, spec, mesh, interface, stages, omitted)
        if glsl:
            from shadergen.codegen.glsl.stage import glsl_stages

            glsl_programs, glsl_reflection = glsl_stages(
                self, spec, mesh, context, vs, ps if omitted is None else None, plan, trim,
                set(mesh_reads), set(spec.uses), interface)
            stages += glsl_programs
            reflection["glsl"] = glsl_reflection
        return Variant(self.name, spec.name, mesh.name, stages, reflection, omitted,
                       plan, (vs_all, ps_all))

    def _names_read(self, stage: StagePlan, names: frozenset[str]) -> set[str]:
        """Which of the engine `names` the stage's kept code reads."""
        found = set()
        for node_id in stage.kept:
            symbol = self.checked.model.symbols.get(node_id)
            if isinstance(symbol, Symbol) and symbol.name in names and symbol.kind == "uniform":
                found.add(symbol.name)
        return found

    def _check_resources(self, spec: PassSpec, mesh: MeshType, vs: Selection,
                         ps: Selection | None) -> None:
        """Pass-specific engine names only where the pass offers them; per-instance
        matrices only in the vertex stage."""
        problems = []
        for stage, selection in (("vertex", vs), ("pixel", ps)):
            if selection is None:
                continue
            for item in selection.by_origin("engine"):
                names = set(item.names)
                missing = sorted((names & PASS_RESOURCES) - spec.offers)
                if stage == "pixel" and names & mesh.provides:
                    problems.append(Diagnostic.error(
                        f"'{sorted(names & mesh.provides)[0]}' is per instance in the "
                        f"'{mesh.name}' mesh type and exists only in the vertex stage; pass it "
                        "to sufFunc through an interpolant", _where(selection.used_node(item))))
                elif missing:
                    problems.append(Diagnostic.error(
                        f"'{missing[0]}' is not available in pass '{spec.name}' (only passes "
                        f"that offer it may use it)", _where(selection.used_node(item)),
                        [Note(f"pass '{spec.name}' is defined in {spec.folder}")]))
        if problems:
            raise CompileError(problems)

    def _stage(self, filename: str, stage: str, template: str, selection: Selection,
               plan: StagePlan, context: dict[str, Any], trim: bool,
               template_reads: set[str]) -> StageProgram:
        """Print the selected items (pruned copies where the plan has them) into the template.

        With `trim`, cbuffers keep only the members kept code or the template reads;
        their explicit packoffsets keep every member where the full layout has it.
        """
        used = self.globals_read(selection, plan) | template_reads
        groups: dict[str, list[ast.Node]] = {"engine": [], "user": [], "lighting": []}
        for item in selection.items:
            decl = plan.view.get(id(item)) or self.lowering.lowered(item).decl
            if trim and isinstance(decl, ast.BufferDecl):
                decl = cbuffer_with_members(decl, used)
            groups[item.origin.split(":")[0]].append(decl)
        printer = HlslPrinter()
        context = {
            **context, "stage": stage,
            "defines": dict(sorted(self.defines.items())),
            "engine_declarations": "\n\n".join(printer.print(d).rstrip("\n")
                                                for d in groups["engine"]),
            "user_declarations": _user_text(groups["user"]),
            "lighting_declarations": "\n\n".join(printer.print(d).rstrip("\n")
                                                  for d in groups["lighting"]),
        }
        text = render(template, context, filename, self.template_dirs)
        return StageProgram(filename, stage, text, selection, used)

    def globals_read(self, selection: Selection, plan: StagePlan) -> set[str]:
        """Names of the uniforms (cbuffer members, resources) the stage's code reads."""
        names: set[str] = set()
        for item in selection.items:
            if isinstance(item.decl, ast.BufferDecl | ast.ShaderConstantBlock):
                continue
            for node in ast.walk(plan.view.get(id(item)) or item.decl):
                if isinstance(node, ast.Identifier):
                    symbol = item.model.symbols.get(id(node))
                    if isinstance(symbol, Symbol) and symbol.kind == "uniform":
                        names.add(symbol.name)
        return names


def _node_ids(selection: Selection) -> set[int]:
    return {id(n) for item in selection.items for n in ast.walk(item.decl)}


def _check_vertex_stage(vs: Selection) -> None:
    problems = [Diagnostic.error(
        f"'{spelling}' needs a pixel shader (derivatives or a pixel to kill) but vtxFunc "
        f"reaches it; in a vertex shader use SampleLevel or SampleGrad", node.span)
        for node, spelling in pixel_only(vs)]
    if problems:
        raise CompileError(problems)


def _user_text(decls: list[ast.Node]) -> str:
    return LineMappedPrinter().declarations(decls) if decls else ""


def _where(node: ast.Node | None) -> Span | None:
    return node.span if node is not None else None


def _file_start(checked: CheckedUnit) -> Location | None:
    first = checked.unit.span.begin if checked.unit.span is not None else None
    return Location(first.file, 1, 1) if first is not None else None


