"""The reflection JSON of a variant: everything an engine needs to bind it without the shader.

Its shape is fixed by `schemas/reflection.schema.json` (tests validate every
generated file against it).  Lists are in a deterministic order (declaration
order, then register), every key is always present, so files diff cleanly.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shadergen.codegen.interface import Field, Interface
from shadergen.codegen.sampler_states import sampler_state
from shadergen.codegen.stages import BY_NAME as STAGE_TABLE
from shadergen.codegen.stages import DRAW_STAGES, pipeline_order
from shadergen.frontend.literals import int_value
from shadergen.semantics.registers import REGISTER_RANGES

if TYPE_CHECKING:
    from shadergen.codegen.mesh_types import MeshType
    from shadergen.codegen.passes import PassSpec
    from shadergen.codegen.program import StageProgram, SurfaceView
    from shadergen.semantics.tessellation import TessSettings

SCHEMA_ID = "shadergen-reflection/1"
SCHEMA_PATH = Path(__file__).parent / "schemas" / "reflection.schema.json"


def schema() -> dict[str, Any]:
    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


def _attribute(f: Field) -> dict[str, Any]:
    return {"name": f.name, "semantic": f.semantic, "type": f.type_name, "format": f.format,
            "location": f.location, "rate": "instance" if f.per_instance else "vertex"}


def _interpolant(f: Field) -> dict[str, Any]:
    return {"name": f.name, "semantic": f.semantic, "type": f.type_name,
            "location": f.location, "interpolation": f.interpolation or "linear"}


def reflected_stages(stage_names: Sequence[str]) -> list[str]:
    """The keys of `stages`: every draw stage of the table (null where the variant has
    none) and any other stage the variant has, in pipeline order."""
    return [s.name for s in pipeline_order([*(s.name for s in DRAW_STAGES), *stage_names])]


def _stage_entry(surface: str, stage: StageProgram | None,
                 tess: TessSettings | None = None) -> dict[str, Any] | None:
    if stage is None:
        return None
    entry = {"file": f"{surface}/{stage.filename}", "entry": "main",
             "profile": STAGE_TABLE[stage.stage].profile, "program": stage.program_hash}
    if stage.stage == "hull" and tess is not None:
        settings = tess.to_json()
        entry |= {k: settings[k] for k in ("domain", "partitioning", "output_topology",
                                           "control_points", "max_factor", "factor_steps")}
    elif stage.stage == "domain" and tess is not None:
        entry |= {"domain": "tri", "control_points": tess.to_json()["control_points"],
                  "phong": tess.phong}
    elif stage.stage == "geometry":
        entry |= _geometry_settings(stage.text)
    return entry


_PRIMITIVES = ("point", "line", "triangle", "lineadj", "triangleadj")
_STREAMS = {"PointStream": "point_list", "LineStream": "line_strip",
            "TriangleStream": "triangle_strip"}


def _geometry_settings(text: str) -> dict[str, Any]:
    """A geometry shader's topology as its `main` declares it (the pass's template wrote
    it): `[maxvertexcount(n)]`, the input primitive, the output stream's strip type."""
    from shadergen.frontend import ast
    from shadergen.frontend.parse import parse

    main = next(d for d in parse(text).decls
                if isinstance(d, ast.FunctionDecl) and d.name == "main" and d.body is not None)
    count = next((a.args[0] for a in main.attributes
                  if a.name.lower() == "maxvertexcount" and a.args), None)
    inputs = [m for p in main.params for m in p.modifiers if m in _PRIMITIVES]
    streams = [_STREAMS[p.type.name] for p in main.params if p.type.name in _STREAMS]
    return {"input_topology": inputs[0] if inputs else None,
            "output_topology": streams[0] if streams else None,
            "max_vertices": int_value(count.text)
            if isinstance(count, ast.Literal) and count.kind == "int" else None}


def build_reflection(program: SurfaceView, spec: PassSpec, mesh: MeshType,
                     interface: Interface, stages: list[StageProgram],
                     omitted: str | None, stage_names: Sequence[str] | None = None,
                     tess: TessSettings | None = None) -> dict[str, Any]:
    """`stage_names`: the variant's stages (the pass's, plus hull and domain when the
    surface tessellates); `tess` its tessellation settings."""
    cbuffers: dict[str, dict[str, Any]] = {}
    resources: dict[str, dict[str, Any]] = {}
    read = set().union(*(s.globals_read for s in stages))
    for stage in stages:
        for item in stage.selection.items:
            lowered = program.lowering.lowered(item)
            if lowered.layout is not None:
                layout = lowered.layout
                entry = cbuffers.setdefault(layout.name, {
                    "name": layout.name, "register": layout.register,
                    "slot": int(layout.register[1:]), "size": layout.packed.size,
                    "registers": layout.packed.registers, "stages": [],
                    "members": [{
                        "name": m.name, "type": str(m.type), "offset": m.offset, "size": m.size,
                        "row_major": m.row_major, "array_stride": m.array_stride,
                        "used": m.name in read,
                    } for m in layout.packed.members],
                })
                entry["stages"].append(stage.stage)
                continue
            for binding in lowered.bindings:
                entry = resources.setdefault(binding.name, {
                    "name": binding.name, "kind": binding.kind, "type": binding.type,
                    "register": binding.register, "slot": binding.slot, "stages": []})
                entry["stages"].append(stage.stage)
    bound = {r["name"] for r in resources.values()}
    params = []
    for param in program.params:  # where each lives is fixed per surface; used as bound here
        entry = param.to_json()
        binding = program.lowering.surface_binding(param.name)
        entry["offset"] = program.lowering.material_offset(param.name)
        entry["register"] = binding.register if binding is not None else None
        entry["used"] = param.name in bound if binding is not None else param.name in read
        params.append(entry)

    by_stage = {s.stage: s for s in stages}

    def by_slot(entries: list[dict[str, Any]]) -> list[dict[str, Any]]:
        return sorted(entries, key=lambda e: (e["slot"], e["name"]))

    return {
        "schema": SCHEMA_ID,
        "variant": {
            "key": f"{program.name}/{spec.name}.{mesh.name}", "surface": program.name,
            "source": program.path, "pass": spec.name, "mesh": mesh.name,
            "defines": dict(sorted(program.defines.items())),
            **({"keywords": list(program.checked.combination)}
               if program.checked.keywords.sets else {}),
        },
        "stages": {name: _stage_entry(program.name, by_stage.get(name), tess)
                   for name in reflected_stages(stage_names or spec.stages)},
        "pixel_shader_omitted": omitted,
        "vertex_attributes": [_attribute(f) for f in interface.attributes],
        "interpolants": [_interpolant(f) for f in interface.interpolants[1:]],
        "render_targets": [t.to_json() for t in spec.targets],
        "constant_buffers": by_slot(list(cbuffers.values())),
        "textures": by_slot([r for r in resources.values() if r["kind"] == "texture"]),
        "samplers": by_slot([{**r, "state": program.sampler_states.get(r["name"])
                              or sampler_state(r["name"])}
                             for r in resources.values() if r["kind"] == "sampler"]),
        "uavs": by_slot([r for r in resources.values() if r["kind"] == "uav"]),
        "material_parameters": params,
        "render_state": program.render_state.to_json(),
        "register_ranges": {owner: {c: list(r) for c, r in ranges.items()}
                            for owner, ranges in REGISTER_RANGES.items()},
    }
