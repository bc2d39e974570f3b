"""What each stage of a variant keeps: liveness across stages, then pruned copies.

The pixel stage is analyzed first, backwards from what the pass consumes (its
render targets through the lighting function's `color`, the manifest's surface
outputs, and side effects); the interpolants its `sufFunc` needs become the
demand on `vtxFunc`'s result, whose live inputs are the vertex attributes.  The
plan holds, per stage, pruned copies of the functions and structs (a *view*
for `selection.select`) and the ids of every node the kept code contains, from
which struct synthesis reads the surface fields still in use.

A tessellated surface (one with `tessFunc`) chains PS → DS → HS → VS: the domain
stage runs `vtxFunc` (its live inputs are what the hull stage must pass on), the
hull stage runs `tessFunc` for the factors, and the vertex stage has no user code
(the mesh template only): it feeds both what they read.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from shadergen.analysis.dataflow import Dataflow, Path
from shadergen.analysis.prune import FunctionPruner, struct_with_fields, used_fields
from shadergen.analysis.selection import Item, ProgramIndex
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.surface import LIGHT_INPUTS, LIGHT_LOOP_READS, PER_LIGHT_INPUTS
from shadergen.util.diagnostics import Diagnostic


@dataclass
class StagePlan:
    """One stage: pruned copies by item id, and the ids of the nodes kept code holds."""

    view: dict[int, ast.Node] = field(default_factory=dict)
    kept: set[int] = field(default_factory=set)
    flow: Dataflow | None = None
    kept_statements: set[int] = field(default_factory=set)  # original statements kept


@dataclass
class Plan:
    """Per stage (by stage-table name), what the variant keeps; plus the demands between."""

    stages: dict[str, StagePlan]
    warnings: list = field(default_factory=list)  # Diagnostics found by the analysis
    surface_demand: tuple[str, ...] = ()   # SUF_FUNC_OUTPUT fields the pass consumes
    light_demand: tuple[str, ...] = ()     # LIGHT_FUNC_INPUT fields the lighting reads
    interpolant_demand: tuple[str, ...] = ()  # SUF_FUNC_INPUT fields the pixel stage reads

    def __getitem__(self, stage: str) -> StagePlan:
        return self.stages[stage]


def _names(paths: Iterable[Path], every: Iterable[str]) -> list[str]:
    """First path components; the whole struct (`()`) means every field."""
    paths = list(paths)
    if () in paths:
        return list(every)
    ordered = list(every)
    wanted = {p[0] for p in paths}
    return [n for n in ordered if n in wanted]


@dataclass
class _Liveness:
    """What one variant's analysis reads, and what the stages found so far."""

    index: ProgramIndex
    model_of: Callable[[ast.FunctionDecl], SemanticModel]
    pass_name: str
    surface_outputs: tuple[str, ...]
    light: Item | None
    surface: Item
    vertex: Item
    vertex_outputs: dict[str, T.Type]
    written: set[str]
    tess: Item | None = None  # tessFunc: the surface tessellates
    flows: list[Dataflow] = field(default_factory=list)
    surface_demand: list[str] = field(default_factory=list)
    light_demand: list[str] = field(default_factory=list)


def plan_pruned(index: ProgramIndex, model_of: Callable[[ast.FunctionDecl], SemanticModel],
                pass_name: str, surface_outputs: tuple[str, ...], light: Item | None,
                surface: Item, vertex: Item, vertex_outputs: dict[str, T.Type],
                stages: Sequence[str], written: set[str], tess: Item | None = None) -> Plan:
    """Liveness over the variant's `stages` (in pipeline order), last stage first: each
    stage's analysis turns the demand on its outputs into the demand on the stage before.

    `written`: the SUF_FUNC_OUTPUT fields the surface writes anywhere; the frame takes
    the documented default for the others, so sufFunc is not asked for them.  A stage
    with no user code of its own (a pass's geometry stage) passes the demand through.
    `tess`: tessFunc, which runs in the hull stage (vtxFunc then runs in the domain stage).
    """
    state = _Liveness(index, model_of, pass_name, surface_outputs, light, surface, vertex,
                      vertex_outputs, written, tess)
    plans: dict[str, StagePlan] = {}
    demand: list[str] = []  # interpolants the stage after this one reads
    interpolants: list[str] = []
    for name in reversed(stages):
        step = _STAGE_LIVENESS.get(name)
        if step is None:
            plans[name] = StagePlan()
            continue
        plans[name], demand = step(state, demand)
        if name == "pixel":
            interpolants = list(demand)
    warnings = [Diagnostic.warning(
        f"'{name}' may be read before it is written in '{function}' (its value is undefined "
        "on some path)", node.span if node is not None else None)
        for flow in state.flows for name, node, function in flow.uninitialized_reads()]
    return Plan({name: plans[name] for name in stages}, warnings, tuple(state.surface_demand),
                tuple(state.light_demand), tuple(interpolants))


def _pixel_liveness(state: _Liveness, demand: list[str]) -> tuple[StagePlan, list[str]]:
    """From the pass's consumption (lighting `color`, surface outputs, side effects) to the
    interpolants sufFunc reads."""
    flow = Dataflow(state.model_of)
    state.flows.append(flow)
    light, pass_name = state.light, state.pass_name
    if light is not None:
        live = flow.entry(light.decl, frozenset({("color",)}),
                          f"pass '{pass_name}' writes {light.decl.name}(...).color")
        state.light_demand = _names(flow.param_demand(light.decl, live), LIGHT_INPUTS)
    consumed = list(state.surface_outputs)
    if any(f in PER_LIGHT_INPUTS for f in state.light_demand):  # the light loop's own reads
        consumed += [f for f in LIGHT_LOOP_READS if f not in consumed]
    wanted = [f for f in [*consumed,
                          *(f for f in state.light_demand
                            if f in state.written and f not in consumed)]
              if f in state.written]
    state.surface_demand = wanted
    reason = (f"pass '{pass_name}' consumes {', '.join(wanted)}" if wanted else
              f"pass '{pass_name}' runs sufFunc for its side effects")
    light_name = light.decl.name if light is not None else ""
    per_field = {(f,): (f"pass '{pass_name}' consumes {f}" if f in consumed else
                        f"{light_name} reads input.{f}") for f in wanted}
    surface = state.surface.decl
    live = flow.entry(surface, frozenset((f,) for f in wanted), reason, per_field)
    for f in wanted:  # a field's chain ends at its consumer: the pass, or the lighting
        flow.reasons[("demand", id(surface), (f,))].parent = (
            ("entry", id(light.decl)) if light is not None and f not in consumed
            else None)
    interpolants = [n for n in _names(flow.param_demand(surface, live), state.vertex_outputs)
                    if n != "position"]
    return _stage(state.index, flow), interpolants


def _vertex_liveness(state: _Liveness, demand: list[str]) -> tuple[StagePlan, list[str]]:
    """From position and the interpolants the next stage reads to the vertex attributes
    (to nothing when the surface tessellates: vtxFunc runs in the domain stage)."""
    if state.tess is not None:
        return StagePlan(), []
    return _vtx_func_liveness(state, demand)


def _domain_liveness(state: _Liveness, demand: list[str]) -> tuple[StagePlan, list[str]]:
    """vtxFunc on each tessellated vertex: its live inputs are what the hull stage passes on."""
    return _vtx_func_liveness(state, demand)


def _hull_liveness(state: _Liveness, demand: list[str]) -> tuple[StagePlan, list[str]]:
    """tessFunc in the patch-constant function, from the two factors to its corners' fields."""
    assert state.tess is not None
    flow = Dataflow(state.model_of)
    state.flows.append(flow)
    tess = state.tess.decl
    per_field = {(f,): f"the tessellator needs {tess.name}(...).{f}" for f in ("edge", "inside")}
    flow.entry(tess, frozenset(per_field), "the tessellator needs the patch's factors",
               per_field)
    for path in per_field:
        flow.reasons[("demand", id(tess), path)].parent = None
    return _stage(state.index, flow), demand


def _vtx_func_liveness(state: _Liveness, demand: list[str]) -> tuple[StagePlan, list[str]]:
    flow = Dataflow(state.model_of)
    state.flows.append(flow)
    reason = "the rasterizer needs position" + (
        f"; the pixel shader reads {', '.join(demand)}" if demand else "")
    per_field = {("position",): "the rasterizer needs position",
                 **{(n,): f"the pixel shader reads input.{n}" for n in demand}}
    vertex = state.vertex.decl
    flow.entry(vertex, frozenset({("position",), *((n,) for n in demand)}), reason, per_field)
    for path in per_field:
        flow.reasons[("demand", id(vertex), path)].parent = None
    return _stage(state.index, flow), []


_STAGE_LIVENESS: dict[str, Callable[[_Liveness, list[str]], tuple[StagePlan, list[str]]]] = {
    "pixel": _pixel_liveness,
    "domain": _domain_liveness,
    "hull": _hull_liveness,
    "vertex": _vertex_liveness,
}


def _stage(index: ProgramIndex, flow: Dataflow) -> StagePlan:
    pruner = FunctionPruner(flow)
    engine = {key for key in flow.analyzed
              if (owner := index.owner.get(key)) is None or owner.origin != "user"}
    pruned = pruner.prune(flow.analyzed.values(), fixed=engine)
    plan = StagePlan(flow=flow, kept_statements=set(pruner.kept_statements))
    trees = []
    for decl_id, copy in pruned.items():
        item = index.owner.get(decl_id)
        if item is not None and item.decl is flow.analyzed[decl_id]:
            plan.view[id(item)] = copy
        trees.append(copy)
        plan.kept |= {id(n) for n in ast.walk(copy)}
    models = [flow.model_of(d) for d in flow.analyzed.values()]
    fields = used_fields(trees, models)
    fixed = _layout_structs(index, list(flow.analyzed.values()), models)
    for item in index.items:
        decl = item.decl
        if isinstance(decl, ast.StructDecl) and item.origin == "user" and \
                decl.name not in fixed and not decl.methods:
            plan.view[id(item)] = struct_with_fields(decl, fields.get(decl.name, set()))
    return plan


def _layout_structs(index: ProgramIndex, trees: list[ast.Node],
                    models: list[SemanticModel]) -> set[str]:
    """Structs whose fields must all stay: initialised by position, or laid out in memory."""
    fixed: set[str] = set()
    for item in index.items:
        decl = item.decl
        if isinstance(decl, ast.VarDecl | ast.BufferDecl | ast.ShaderConstantBlock):
            fixed |= {n.name for n in ast.walk(decl) if isinstance(n, ast.TypeSpec)}
    for tree in trees:
        for node in ast.walk(tree):
            if isinstance(node, ast.Declarator) and isinstance(node.init, ast.InitList):
                for model in models:
                    sym = model.symbols.get(id(node))
                    if sym is not None:
                        t = sym.type
                        while isinstance(t, T.ArrayType):
                            t = t.element
                        if isinstance(t, T.StructType):
                            fixed.add(t.name)
                        break
    return fixed
