"""What each stage of a variant keeps: liveness across stages, then pruned copies.

The pixel stage is analyzed first, backwards from what the pass consumes (its
render targets through the lighting function's `color`, the manifest's surface
outputs, and side effects); the interpolants its `sufFunc` needs become the
demand on `vtxFunc`'s result, whose live inputs are the vertex attributes.  The
plan holds, per stage, pruned copies of the functions and structs (a *view*
for `selection.select`) and the ids of every node the kept code contains, from
which struct synthesis reads the surface fields still in use.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from shadergen.analysis.dataflow import Dataflow, Path
from shadergen.analysis.prune import FunctionPruner, struct_with_fields, used_fields
from shadergen.analysis.selection import Item, ProgramIndex
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.surface import LIGHT_INPUTS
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
    vertex: StagePlan
    pixel: StagePlan
    warnings: list = field(default_factory=list)  # Diagnostics found by the analysis
    surface_demand: tuple[str, ...] = ()   # SUF_FUNC_OUTPUT fields the pass consumes
    light_demand: tuple[str, ...] = ()     # LIGHT_FUNC_INPUT fields the lighting reads
    interpolant_demand: tuple[str, ...] = ()  # SUF_FUNC_INPUT fields the pixel stage reads


def _names(paths: Iterable[Path], every: Iterable[str]) -> list[str]:
    """First path components; the whole struct (`()`) means every field."""
    paths = list(paths)
    if () in paths:
        return list(every)
    ordered = list(every)
    wanted = {p[0] for p in paths}
    return [n for n in ordered if n in wanted]


def plan_pruned(index: ProgramIndex, model_of: Callable[[ast.FunctionDecl], SemanticModel],
                pass_name: str, surface_outputs: tuple[str, ...], light: Item | None,
                surface: Item, vertex: Item, vertex_outputs: dict[str, T.Type],
                has_pixel: bool, written: set[str]) -> Plan:
    """`written`: the SUF_FUNC_OUTPUT fields the surface writes anywhere; the frame takes
    the documented default for the others, so sufFunc is not asked for them."""
    pixel_flow, vertex_flow = Dataflow(model_of), Dataflow(model_of)
    surface_demand: list[str] = []
    light_demand: list[str] = []
    interpolants: list[str] = []
    if has_pixel:
        if light is not None:
            live = pixel_flow.entry(light.decl, frozenset({("color",)}),
                                    f"pass '{pass_name}' writes {light.decl.name}(...).color")
            light_demand = _names(pixel_flow.param_demand(light.decl, live), LIGHT_INPUTS)
        wanted = [f for f in [*surface_outputs, *(f for f in light_demand if f != "pxPos"
                                                   and f not in surface_outputs)]
                  if f in written]
        surface_demand = wanted
        reason = (f"pass '{pass_name}' consumes {', '.join(wanted)}" if wanted else
                  f"pass '{pass_name}' runs sufFunc for its side effects")
        light_name = light.decl.name if light is not None else ""
        per_field = {(f,): (f"pass '{pass_name}' consumes {f}" if f in surface_outputs else
                            f"{light_name} reads input.{f}") for f in wanted}
        live = pixel_flow.entry(surface.decl, frozenset((f,) for f in wanted), reason, per_field)
        for f in wanted:  # a field's chain ends at its consumer: the pass, or the lighting
            pixel_flow.reasons[("demand", id(surface.decl), (f,))].parent = (
                ("entry", id(light.decl)) if light is not None and f not in surface_outputs
                else None)
        interpolants = [n for n in _names(pixel_flow.param_demand(surface.decl, live),
                                          vertex_outputs) if n != "position"]
    reason = "the rasterizer needs position" + (
        f"; the pixel shader reads {', '.join(interpolants)}" if interpolants else "")
    per_field = {("position",): "the rasterizer needs position",
                 **{(n,): f"the pixel shader reads input.{n}" for n in interpolants}}
    vertex_flow.entry(vertex.decl, frozenset({("position",), *((n,) for n in interpolants)}),
                      reason, per_field)
    for path in per_field:
        vertex_flow.reasons[("demand", id(vertex.decl), path)].parent = None
    warnings = [Diagnostic.warning(
        f"'{name}' may be read before it is written in '{function}' (its value is undefined "
        "on some path)", node.span if node is not None else None)
        for flow in (pixel_flow, vertex_flow) for name, node, function in
        flow.uninitialized_reads()]
    return Plan(_stage(index, vertex_flow), _stage(index, pixel_flow) if has_pixel
                else StagePlan(), warnings, tuple(surface_demand), tuple(light_demand),
                tuple(interpolants))


def _stage(index: ProgramIndex, flow: Dataflow) -> StagePlan:
    pruner = FunctionPruner(flow)
    pruned = pruner.prune(flow.analyzed.values())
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
