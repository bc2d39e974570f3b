"""From a checked surface to the stage programs and reflection of each (pass, mesh type).

For one variant: select what each stage needs (`selection`), synthesize the
surface structs (`interface`), print the selected declarations lowered to plain
HLSL (`lowering`, `line_printer`) and render them into the pass and mesh
templates (`emit`).  Registers and cbuffer layouts are fixed per surface, so every
variant of a surface binds its resources in the same slots.

A surface with `tessFunc` gets hull and domain stages in every pass: the vertex
stage only runs the mesh template (skinning, the instance's columns) and writes
control points, the hull stage runs `tessFunc` in its patch-constant function, the
domain stage interpolates the corners and runs `vtxFunc` (frames `frame/tess_vs`,
`frame/hs`, `frame/ds`).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.analysis.selection import (
    Item,
    ProgramIndex,
    Selection,
    pixel_only,
    select,
    side_effects,
)
from shadergen.analysis.stage_plan import Plan, StagePlan, plan_pruned
from shadergen.codegen.backend import StageRequest
from shadergen.codegen.interface import Field, build_interface
from shadergen.codegen.lowering import Lowering
from shadergen.codegen.mesh_types import MeshType
from shadergen.codegen.passes import PassSpec
from shadergen.codegen.program import Variant
from shadergen.codegen.reflection import build_reflection
from shadergen.codegen.stages import BY_NAME as STAGE_TABLE
from shadergen.codegen.stages import pipeline_order
from shadergen.codegen.targets import TARGETS
from shadergen.frontend import ast
from shadergen.frontend.parse import parse
from shadergen.semantics import types as T
from shadergen.semantics.check import CheckedUnit
from shadergen.semantics.checker import SemanticModel, analyze
from shadergen.semantics.keywords import suffix as keyword_suffix
from shadergen.semantics.material_params import (
    MaterialParam,
    RenderState,
    material_params,
    render_state,
)
from shadergen.semantics.sampler_blocks import surface_sampler_states
from shadergen.semantics.stage_rules import pixel_only_message
from shadergen.semantics.surface import (
    DERIVED_FUNCTIONS,
    DERIVED_INTERPOLANTS,
    DERIVED_LIGHT_INPUTS,
    DERIVED_SURFACE_INPUTS,
    LIGHT_LOOP_FUNCTIONS,
    PER_LIGHT_INPUTS,
    TESS_ENTRY,
    VERTEX_INPUTS,
    FieldUse,
    SurfaceStructs,
    engine_include,
    pass_resources,
)
from shadergen.semantics.symbols import Symbol
from shadergen.semantics.tessellation import TessSettings, tess_settings
from shadergen.util.diagnostics import CompileError, Diagnostic, Note
from shadergen.util.naming import surface_name
from shadergen.util.source import Location, Span

VERTEX_ENTRY = "vtxFunc"
SURFACE_ENTRY = "sufFunc"
TESS_STAGES = ("hull", "domain")
# the vertex frame of a tessellated variant: the mesh template, then control points out
TESS_VERTEX_FRAMES = {"hlsl": "frame/tess_vs.hlsl.j2", "glsl": "frame/tess_vs.glsl.j2"}


@functools.lru_cache(maxsize=16)
def _default_lighting(path: Path, template_dirs: tuple[Path, ...]
                      ) -> tuple[ast.TranslationUnit, SemanticModel, SurfaceStructs]:
    """A pass's default lighting function, parsed and analyzed once per process."""
    unit = parse(path)
    structs = SurfaceStructs()
    model = analyze(unit, predeclared=[engine_include(template_dirs)], surface=structs)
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
        self.name = surface_name(self.path) + keyword_suffix(self.checked.combination)
        self.index = ProgramIndex()
        self.index.add_unit(engine_include(tuple(self.template_dirs)), "engine",
                            self.checked.model)
        self.index.add_unit(self.checked.unit, "user", self.checked.model)
        self.lowering = Lowering(self.index)
        self.params: list[MaterialParam] = material_params(self.checked.unit)[0]
        self.render_state: RenderState = render_state(self.checked.unit)[0]
        self.tessellation: TessSettings | None = tess_settings(self.checked.unit)[0]
        self.sampler_states = surface_sampler_states(self.checked.unit)[0]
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
            unit, model, structs = _default_lighting(spec.default_lighting,
                                                     tuple(self.template_dirs))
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
                stable_cbuffers: bool = False, targets: Sequence[str] = ("hlsl",)) -> Variant:
        """One variant; `prune=False` keeps whole functions (the unpruned programs).
        HLSL is always generated (the reflection describes its programs); `targets` names
        the other backends whose stages are added (`<pass>.<mesh>.vs.glsl`, ...)."""
        structs = self.checked.surface
        assert structs is not None
        vertex_root = self.function_item(VERTEX_ENTRY)
        surface_root = self.function_item(SURFACE_ENTRY)
        assert vertex_root is not None and surface_root is not None
        provided = [i for i in self.index.items
                    if i.origin == "engine" and i.names and set(i.names) <= mesh.provides]
        light_item, light_structs = self._light_function(spec)
        tess_root = self.function_item(TESS_ENTRY) if self.tessellation is not None else None
        roots = {"vertex": [vertex_root], "pixel": [surface_root, *self._engine(spec.uses)]}
        if light_item is not None:
            roots["pixel"].append(light_item)
        for extra in spec.stages:  # a stage of the pass's own: its template and `uses`
            roots.setdefault(extra, self._engine(spec.uses))
        excluded = {"vertex": provided}
        all_stages = list(spec.stages)
        if tess_root is not None:  # vtxFunc moves to the domain stage, tessFunc to the hull
            roots.update(vertex=[], hull=[tess_root], domain=[vertex_root])
            excluded.update(hull=provided, domain=provided)
            all_stages = [s.name for s in pipeline_order([*spec.stages, *TESS_STAGES])]
        # The whole program decides the checks and whether a pixel shader runs at all.
        whole = {name: select(self.index, roots[name], excluded=excluded.get(name, ()))
                 for name in all_stages}
        for name in ("vertex", *TESS_STAGES):
            if name in whole:
                _check_vertex_stage(whole[name])
        omitted = None
        if spec.pixel_shader == "side-effects" and not side_effects(whole["pixel"]):
            omitted = "the pass writes no render target and the pixel code has no side effects"
        stage_names = [n for n in all_stages if not (n == "pixel" and omitted is not None)]
        self._check_resources(spec, mesh, {n: whole[n] for n in stage_names},
                              set(excluded))

        if prune:  # the analysis does not depend on the mesh type: once per pass
            key = (spec.name, str(spec.folder), omitted is None)
            if key not in self._plans:
                written = {u.name for u in structs.uses
                           if u.struct == "SUF_FUNC_OUTPUT" and u.write}
                self._plans[key] = plan_pruned(
                    self.index, self._model_of, spec.name, spec.surface_outputs, light_item,
                    surface_root, vertex_root, structs.vertex_outputs, stage_names,
                    written=written, tess=tess_root)
            plan = self._plans[key]
        else:
            plan = Plan({n: StagePlan(kept=_node_ids(whole[n])) for n in stage_names})
        uses = list(structs.uses) + (list(light_structs.uses) if light_structs else [])

        def kept(stage: str, struct: str) -> set[str]:
            found = plan.stages.get(stage)
            return {u.name for u in uses if found is not None and u.struct == struct
                    and id(u.node) in found.kept}

        derived = _derived(kept("pixel", "SUF_FUNC_INPUT"), kept("pixel", "LIGHT_FUNC_INPUT"),
                           structs.vertex_outputs, "pixel" in stage_names)
        self._check_per_light(spec, derived, uses)
        tessellated = tess_root is not None
        vtx_stage = "domain" if tessellated else "vertex"  # where vtxFunc runs
        reads = self._stage_reads(plan, kept, mesh, prune, tessellated, derived,
                                  set(spec.vertex_inputs))
        engine_reads = set().union(*reads.provided.values())
        for name, names in reads.template.items():  # engine names the mesh template reads
            roots[name] = [*roots[name], *self._engine(names)]
        roots[vtx_stage] = [*roots[vtx_stage], *self._engine(derived.vertex_functions)]
        if "pixel" in roots:
            roots["pixel"] += self._engine(derived.pixel_functions)
        selections = {n: select(self.index, roots[n], excluded=excluded.get(n, ()),
                                view=plan[n].view) for n in stage_names}
        carried = kept(vtx_stage, "VTX_FUNC_OUTPUT") | kept("pixel", "SUF_FUNC_INPUT")
        interpolants = {n: t for n, t in structs.vertex_outputs.items()
                        if n == "position" or n in carried}
        interpolants.update({name: DERIVED_INTERPOLANTS[kind][0]
                             for name, kind in derived.interpolants})
        interpolants |= {i.name: T.numeric_type_by_name(i.type) for i in spec.interpolants}
        interface = build_interface(mesh, reads.vertex, interpolants,
                                    kept("pixel", "SUF_FUNC_OUTPUT"),
                                    kept("pixel", "LIGHT_FUNC_INPUT"), engine_reads,
                                    derived.surface, derived.interpolants,
                                    _tess_points(reads, mesh) if tessellated else None,
                                    reads.hull)
        by_name = {f.name: f for f in interface.interpolants}
        targets_ = tuple(Field(t.name, T.numeric_type_by_name(t.type), t.semantic)
                         for t in spec.targets)
        context = {
            "surface_name": self.name, "source": self.path, "pass_": spec, "mesh": mesh,
            "interface": interface, "targets": targets_,
            "surface_fields": [f.name for f in interface.surface_outputs],
            "light_function": spec.light_function if light_item is not None else None,
            "engine_reads": sorted(engine_reads),
            "pass_interpolants": [(by_name[i.name], i.source) for i in spec.interpolants],
        }
        contexts = {n: context for n in stage_names}
        if tessellated:  # each stage derives only the per-instance matrices it reads
            for name in ("vertex", *TESS_STAGES):
                contexts[name] = {**context, "tessellation": self.tessellation,
                                  "engine_reads": sorted(reads.provided.get(name, ()))}
        template_reads = {n: frozenset(r) for n, r in reads.template.items()}
        requests = [StageRequest(STAGE_TABLE[n], f"{spec.name}.{mesh.name}",
                                 self._stage_templates(spec, n, tessellated), selections[n],
                                 plan[n], template_reads.get(n, frozenset(spec.uses)),
                                 prune and not stable_cbuffers) for n in stage_names]
        hlsl = TARGETS["hlsl"].backend()
        programs = [hlsl.stage(self, request, contexts[request.stage.name])
                    for request in requests]
        reflection = build_reflection(self, spec, mesh, interface, programs, omitted,
                                      all_stages, self.tessellation if tessellated else None)
        hlsl_programs = list(programs)
        for name in targets:
            if name == hlsl.name:
                continue
            backend = TARGETS[name].backend()
            own = [backend.stage_after(self, request, contexts[request.stage.name], source)
                   for request, source in zip(requests, hlsl_programs, strict=True)]
            section = backend.reflection_section(self, own, all_stages)
            if section is not None:
                reflection[backend.target.reflection_key] = section
            programs += own
        return Variant(self.name, spec.name, mesh.name, programs, reflection, omitted,
                       plan, whole, interface)

    def _stage_reads(self, plan: Plan, kept: Callable[[str, str], set[str]], mesh: MeshType,
                     prune: bool, tessellated: bool, derived: _Derived,
                     pass_inputs: set[str]) -> _StageReads:
        """What the stages read of the vertex inputs and of the mesh template's names
        (the derived interpolants' included: the stage that runs vtxFunc writes them;
        `pass_inputs`: the vertex inputs the pass's own vertex code reads)."""
        vtx_stage = "domain" if tessellated else "vertex"
        provided = {n: (self._names_read(plan[n], mesh.provides) if prune
                        else set(mesh.provides))
                    for n in (vtx_stage, "hull") if n in plan.stages}
        if "worldNormal" in derived.kinds:
            provided[vtx_stage] |= {"worldInv"} & mesh.provides
        domain = kept(vtx_stage, "VTX_FUNC_INPUT") | derived.vertex_inputs
        hull = kept("hull", "TESS_FUNC_INPUT") if tessellated else set()
        if tessellated and self.tessellation.phong > 0 and "position" in domain:
            domain |= {"normal"}  # Phong smoothing projects onto the corners' planes
        inputs = [n for n in VERTEX_INPUTS if n in domain | hull | pass_inputs]
        # a tessellated variant's vertex stage skins but derives no per-instance matrix
        template = {"vertex": mesh.uses_for(
            inputs, set() if tessellated else set().union(*provided.values()))}
        if tessellated:
            template |= {n: mesh.uses_for([], provided[n]) for n in TESS_STAGES}
        return _StageReads(domain | hull | pass_inputs, domain, hull, provided, template)

    @staticmethod
    def _stage_templates(spec: PassSpec, stage: str, tessellated: bool) -> dict[str, str]:
        """The pass's templates, or a tessellated variant's frames for its first three
        stages (the vertex stage writes control points)."""
        if tessellated and stage in TESS_STAGES:
            return dict(STAGE_TABLE[stage].frames)
        if tessellated and stage == "vertex":
            return dict(TESS_VERTEX_FRAMES)
        return spec.stage_templates(stage)

    def _check_per_light(self, spec: PassSpec, derived: _Derived,
                         uses: Sequence[FieldUse]) -> None:
        """Per-light inputs only where the pass offers the light loop's functions."""
        if not derived.per_light or LIGHT_LOOP_FUNCTIONS[0] in spec.offers:
            return
        use = next(u for u in uses if u.struct == "LIGHT_FUNC_INPUT"
                   and u.name in PER_LIGHT_INPUTS)
        raise CompileError(Diagnostic.error(
            f"LIGHT_FUNC_INPUT.{use.name} is given per light, only in passes that light with "
            f"every light of the scene (the forward pass); pass '{spec.name}' does not",
            use.node.span))

    def _names_read(self, stage: StagePlan, names: frozenset[str]) -> set[str]:
        """Which of the engine `names` the stage's kept code reads."""
        found = set()
        for node_id in stage.kept:
            symbol = self.checked.model.symbols.get(node_id)
            if isinstance(symbol, Symbol) and symbol.name in names and symbol.kind == "uniform":
                found.add(symbol.name)
        return found

    def _check_resources(self, spec: PassSpec, mesh: MeshType,
                         stages: Mapping[str, Selection],
                         instance_stages: set[str] = frozenset({"vertex"})) -> None:
        """Pass-specific engine names only where the pass offers them; per-instance
        matrices only where vtxFunc or tessFunc runs (`instance_stages`)."""
        problems = []
        dirs = tuple(self.template_dirs)
        for stage, selection in stages.items():
            for item in selection.by_origin("engine"):
                names = set(item.names)
                missing = sorted((names & set(pass_resources(dirs))) - spec.offers)
                if stage not in instance_stages and names & mesh.provides:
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


@dataclass(frozen=True)
class _StageReads:
    """What a variant's stages read of the vertex inputs and of the mesh template."""

    vertex: set[str]  # VTX_FUNC_INPUT fields loaded from the vertex stream
    domain: set[str]  # of those, what vtxFunc reads (the domain stage's, when tessellated)
    hull: set[str]    # TESS_FUNC_INPUT fields tessFunc reads
    provided: dict[str, set[str]]  # stage -> the mesh template's names (world, ...) it reads
    template: dict[str, list[str]]  # stage -> engine names the mesh template's code reads


def _tess_points(reads: _StageReads, mesh: MeshType) -> dict[str, list[str]]:
    """The fields of the two control points: vertex → hull carries what either tessellation
    stage reads, hull → domain only what the domain stage reads; each with the instance's
    columns when that stage derives a per-instance matrix."""
    columns = [a.name for a in mesh.attributes if a.per_instance]
    hull = [n for n in VERTEX_INPUTS if n in reads.vertex]
    domain = [n for n in VERTEX_INPUTS if n in reads.domain]
    later = reads.provided["hull"] | reads.provided["domain"]
    return {"vertex": hull + (columns if later else []),
            "hull": domain + (columns if reads.provided["domain"] else [])}


@dataclass(frozen=True)
class _Derived:
    """The derived inputs one variant computes (README "Derived inputs")."""

    surface: tuple[str, ...]        # SUF_FUNC_INPUT fields the pixel frame computes
    interpolants: tuple[tuple[str, str], ...]  # (name, kind) the vertex frame writes
    per_light: bool                 # the lighting reads lightDir, lightColor or attenuation
    vertex_functions: tuple[str, ...]
    pixel_functions: tuple[str, ...]

    @property
    def kinds(self) -> set[str]:
        return {kind for _, kind in self.interpolants}

    @property
    def vertex_inputs(self) -> set[str]:
        return {DERIVED_INTERPOLANTS[kind][2] for kind in self.kinds} - {None}


_NEEDS_POSITION = frozenset({"worldPos", "viewDir", "worldRefl", "lightDir", "attenuation"})


def _derived(surface_reads: set[str], light_reads: set[str], vertex_outputs: Mapping[str, T.Type],
             has_pixel: bool) -> _Derived:
    """Which derived fields the kept code reads, and what computing them takes: the
    interpolants the vertex frame adds (named as the field, or `shadergen<Field>` where
    vtxFunc writes an interpolant of that name) and the engine functions."""
    if not has_pixel:
        return _Derived((), (), False, (), ())
    fields = [n for n in DERIVED_SURFACE_INPUTS if n in surface_reads and n not in vertex_outputs]
    light = [n for n in DERIVED_LIGHT_INPUTS if n in light_reads]
    kinds = [k for k in DERIVED_INTERPOLANTS if k in fields]
    if _NEEDS_POSITION & {*fields, *light} and "worldPos" not in kinds:
        kinds.append("worldPos")
    if "worldRefl" in fields and "worldNormal" not in kinds:
        kinds.append("worldNormal")
    kinds.sort(key=list(DERIVED_INTERPOLANTS).index)
    carried = tuple((k if k not in vertex_outputs else f"shadergen{k[0].upper()}{k[1:]}", k)
                    for k in kinds)
    computed = tuple(n for n in fields if n not in DERIVED_INTERPOLANTS)
    per_light = any(n in PER_LIGHT_INPUTS for n in light)
    pixel = [f for n in [*computed, *light] for f in DERIVED_FUNCTIONS.get(n, ())]
    pixel += LIGHT_LOOP_FUNCTIONS if per_light else ()
    vertex = tuple(f for k in kinds if (f := DERIVED_INTERPOLANTS[k][1]) is not None)
    return _Derived(computed, carried, per_light, vertex, tuple(dict.fromkeys(sorted(pixel))))


def _node_ids(selection: Selection) -> set[int]:
    return {id(n) for item in selection.items for n in ast.walk(item.decl)}


def _check_vertex_stage(vs: Selection) -> None:
    problems = [Diagnostic.error(pixel_only_message(spelling), node.span)
                for node, spelling in pixel_only(vs)]
    if problems:
        raise CompileError(problems)


def _where(node: ast.Node | None) -> Span | None:
    return node.span if node is not None else None


def _file_start(checked: CheckedUnit) -> Location | None:
    first = checked.unit.span.begin if checked.unit.span is not None else None
    return Location(first.file, 1, 1) if first is not None else None


