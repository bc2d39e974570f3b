"""`shadergen explain`: what pruning removed from a variant, and the chain that keeps the rest.

For each stage: the vertex attributes, interpolants, surface outputs, cbuffer
members, textures, samplers, static globals, structs and functions of the
unpruned program, each kept (with the dependency chain from the liveness
analysis, ending at what the pass consumes) or removed; then every removed
statement with its source line.  A tessellated variant's vertex stage explains each
attribute by the hull or domain stage that reads it, its hull stage the control
point's fields (what tessFunc reads, what is passed on to the domain stage) and its
domain stage the inputs vtxFunc reads.
"""

from __future__ import annotations

from typing import Any

from shadergen.analysis.dataflow import Dataflow
from shadergen.analysis.selection import Item
from shadergen.codegen.generator import SurfaceProgram
from shadergen.codegen.program import StageProgram, Variant
from shadergen.frontend import ast
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics.surface import SURFACE_OUTPUTS, VERTEX_INPUTS
from shadergen.semantics.symbols import Symbol

ARROW = " \u2190 "


def _chain(flow: Dataflow | None, key: object) -> list[str]:
    return flow.chain(key) if flow is not None else []


def _param_key(flow: Dataflow | None, decl: ast.FunctionDecl, field: str,
               index: int = 0) -> object:
    if flow is None:
        return None
    sym = flow.model_of(decl).symbols.get(id(decl.params[index]))
    return ("loc", id(sym), (field,)) if sym is not None else None


def _corner_chain(flow: Dataflow | None, tess: ast.FunctionDecl, field: str) -> list[str]:
    """Why tessFunc needs a corner's field: the first of v0, v1, v2 whose chain is known."""
    for index in range(len(tess.params)):
        chain = _chain(flow, _param_key(flow, tess, field, index))
        if chain:
            return chain
    return ["tessFunc reads it"]


def explain_variant(program: SurfaceProgram, variant: Variant) -> dict[str, Any]:
    """The explanation as data (the `--json` form)."""
    assert variant.plan is not None and variant.unpruned is not None
    plan = variant.plan
    reflection = variant.reflection
    vertex_root = program.function_item("vtxFunc")
    surface_root = program.function_item("sufFunc")
    tess_root = program.function_item("tessFunc") if "hull" in plan.stages else None
    interface = variant.interface
    stages = []
    programs = variant.programs("hlsl")
    for stage_name, whole in variant.unpruned.items():
        stage = programs.get(stage_name)
        stage_plan = plan.stages.get(stage_name)
        flow = stage_plan.flow if stage_plan is not None else None
        items: list[dict[str, Any]] = []

        def entry(kind: str, name: str, kept: bool, why: list[str] | str,
                  items: list[dict[str, Any]] = items) -> None:
            items.append({"kind": kind, "name": name, "kept": kept,
                          "why": why if isinstance(why, list) else [why]})

        if stage is None:
            stages.append({"stage": stage_name, "file": None,
                           "omitted": variant.omitted_pixel_reason, "items": [],
                           "removed_statements": []})
            continue
        if tess_root is not None and stage_name in ("vertex", "hull"):
            _explain_control_points(stage_name, variant, plan, tess_root.decl, vertex_root.decl,
                                    entry)
        elif stage_name in ("vertex", "domain"):
            kept_attributes = ({f.name for f in interface.domain_inputs}
                               if stage_name == "domain" else
                               {a["name"] for a in reflection["vertex_attributes"]})
            read = program.fields_read(whole, "VTX_FUNC_INPUT")
            kind = "domain input" if stage_name == "domain" else "vertex attribute"
            for name in VERTEX_INPUTS:
                if name in kept_attributes:
                    entry(kind, name, True,
                          _chain(flow, _param_key(flow, vertex_root.decl, name)) or
                          ["the vertex frame reads it for a derived input (README "
                           "\"Derived inputs\")"])
                elif name in read:
                    entry(kind, name, False,
                          f"vtxFunc reads input.{name} only for what the pass does not use")
            for attribute in reflection["vertex_attributes"] if stage_name == "vertex" else []:
                if attribute["name"] not in VERTEX_INPUTS:
                    entry("vertex attribute", attribute["name"], True,
                          f"read by the '{variant.mesh}' mesh template")
        else:
            kept_interpolants = {i["name"] for i in reflection["interpolants"]}
            for name in program.vertex_outputs():
                if name == "position":
                    continue
                if name in kept_interpolants:
                    entry("interpolant", name, True,
                          _chain(flow, _param_key(flow, surface_root.decl, name)) or
                          ["vtxFunc's kept code reads it back"])
                else:
                    entry("interpolant", name, False,
                          "no live pixel code reads it; vtxFunc stops writing it")
            for name in [i["name"] for i in reflection["interpolants"]
                         if i["name"] not in program.vertex_outputs()]:
                entry("interpolant", name, True, [
                    "derived input: the vertex frame writes it",
                    *(_chain(flow, _param_key(flow, surface_root.decl, name)) or
                      ["the pixel frame computes the derived inputs read from it"])])
            written = program.fields_read(whole, "SUF_FUNC_OUTPUT")
            for name in SURFACE_OUTPUTS:
                if name in plan.surface_demand:
                    reason = (f"{variant.pass_name}: the lighting function reads input.{name}"
                              if name in plan.light_demand else
                              f"pass '{variant.pass_name}' consumes {name}")
                    entry("surface output", name, True, reason)
                elif name in written:
                    entry("surface output", name, False,
                          f"pass '{variant.pass_name}' does not consume it")
        _declarations(program, whole, stage, flow, entry)
        stages.append({"stage": stage_name, "file": stage.filename, "omitted": None,
                       "items": items,
                       "removed_statements": _removed_statements(program, whole, stage_plan)})
    return {"variant": reflection["variant"]["key"], "source": program.path,
            "pass": variant.pass_name, "mesh": variant.mesh, "stages": stages}


def _explain_control_points(stage_name: str, variant: Variant, plan, tess: ast.FunctionDecl,
                            vertex: ast.FunctionDecl, entry) -> None:
    """The fields a tessellated variant's vertex stage writes and its hull stage passes on."""
    interface = variant.interface
    hull_flow = plan.stages["hull"].flow
    domain_flow = plan.stages["domain"].flow
    read_by_hull = {f.name for f in interface.tess_inputs}
    read_by_domain = {f.name for f in interface.domain_points}

    def why(name: str) -> list[str]:
        if name.startswith("instanceWorld"):
            return [f"the '{variant.mesh}' mesh type's per-instance matrices, derived in the "
                    "stage that reads them"]
        if name in read_by_domain:
            return _chain(domain_flow, _param_key(domain_flow, vertex, name)) or \
                [f"the domain stage reads input.{name} (Phong smoothing)"]
        return _corner_chain(hull_flow, tess, name)

    if stage_name == "vertex":
        for attribute in variant.reflection["vertex_attributes"]:
            name = attribute["name"]
            entry("vertex attribute", name, True,
                  why(name) if name in VERTEX_INPUTS or name.startswith("instanceWorld")
                  else f"read by the '{variant.mesh}' mesh template")
        return
    for field in interface.control_points:
        if field.name in read_by_hull:
            entry("corner field", field.name, True, _corner_chain(hull_flow, tess, field.name))
        if field.name in read_by_domain:
            entry("control point", field.name, True, ["passed on to the domain stage", *why(
                field.name)])
        else:
            entry("control point", field.name, False,
                  "the domain stage does not read it; the hull stage does not pass it on")


def _declarations(program: SurfaceProgram, whole, stage: StageProgram,
                  flow: Dataflow | None, entry) -> None:
    kept_items = {id(i) for i in stage.selection.items}
    for item in whole.items:
        kind = _kind(item)
        if kind is None:
            continue
        if kind == "constant buffer":
            for member in item.decl.members:
                for declarator in member.declarators:
                    name = declarator.name
                    if name in stage.globals_read:
                        entry("constant", name, True, _global_chain(flow, item, declarator) or
                              ["read by the pass or mesh template"])
                    else:
                        entry("constant", name, False, "no live code reads it")
            continue
        name = ", ".join(item.names)
        if id(item) not in kept_items:
            entry(kind, name, False, "no live code uses it")
        elif kind == "function":
            entry(kind, name, True, _chain(flow, ("return", id(item.decl))) or
                  ["called by the pass frame"])
        elif kind in ("texture", "sampler", "static", "uniform"):
            declarator = item.decl.declarators[0]
            entry(kind, name, True, _global_chain(flow, item, declarator) or
                  ["read by the pass or mesh template"])
        else:
            entry(kind, name, True, "a kept declaration uses it")


def _global_chain(flow: Dataflow | None, item: Item, declarator: ast.Declarator) -> list[str]:
    sym = item.model.symbols.get(id(declarator))
    return _chain(flow, ("loc", id(sym), ())) if isinstance(sym, Symbol) else []


def _kind(item: Item) -> str | None:
    decl = item.decl
    if isinstance(decl, ast.FunctionDecl):
        return "function" if item.origin != "user" or decl.name not in ("vtxFunc", "sufFunc") \
            else None
    if isinstance(decl, ast.BufferDecl | ast.ShaderConstantBlock):
        return "constant buffer"
    if isinstance(decl, ast.StructDecl):
        return "struct"
    if isinstance(decl, ast.VarDecl):
        if "static" in decl.modifiers:
            return "static"
        type_name = decl.type.name
        return "sampler" if type_name.startswith("Sampler") else "texture"
    return None


def _removed_statements(program: SurfaceProgram, whole, plan) -> list[dict[str, Any]]:
    printer = HlslPrinter()
    removed = []
    for item in whole.items:
        decl = item.decl
        if not isinstance(decl, ast.FunctionDecl) or decl.body is None or item.origin == "engine":
            continue
        if id(item) not in plan.view:
            continue  # the whole function is gone (listed with the declarations) or unpruned
        stack = list(decl.body.stmts)
        while stack:
            stmt = stack.pop(0)
            if id(stmt) in plan.kept_statements:
                stack[:0] = [c for c in stmt.children() if isinstance(c, ast.Stmt)]
                if isinstance(stmt, ast.Switch):
                    stack[:0] = [s for case in stmt.cases for s in case.body]
                continue
            if isinstance(stmt, ast.Block | ast.EmptyStmt):
                stack[:0] = list(stmt.stmts) if isinstance(stmt, ast.Block) else []
                continue
            where = stmt.span.begin if stmt.span is not None else None
            removed.append({
                "function": decl.name,
                "line": where.reported_line if where is not None else None,
                "file": where.path if where is not None else None,
                "text": printer.print(stmt).strip().splitlines()[0],
            })
    return removed


def render_explanation(data: dict[str, Any]) -> str:
    lines = [f"{data['source']}: pass '{data['pass']}', mesh '{data['mesh']}'"]
    for stage in data["stages"]:
        lines.append("")
        if stage["file"] is None:
            lines.append(f"{stage['stage']} shader: none ({stage['omitted']})")
            continue
        lines.append(f"{stage['stage']} shader ({stage['file']})")
        for item in stage["items"]:
            state = "kept   " if item["kept"] else "removed"
            why = ARROW.join(item["why"]) if item["kept"] else "; ".join(item["why"])
            sep = ARROW if item["kept"] else ": "
            lines.append(f"  {state} {item['kind']} {item['name']}{sep}{why}")
        if stage["removed_statements"]:
            lines.append("  removed statements:")
            for stmt in stage["removed_statements"]:
                lines.append(f"    {stmt['file']}:{stmt['line']}  ({stmt['function']})  "
                             f"{stmt['text']}")
    return "\n".join(lines) + "\n"
