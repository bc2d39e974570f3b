"""The reflection JSON of a variant: everything an engine needs to bind it without the shader.

Its shape is fixed by `schemas/reflection.schema.json` (tests validate every
generated file against it).  Lists are in a deterministic order (declaration
order, then register), every key is always present, so files diff cleanly.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shadergen.codegen.interface import Field, Interface
from shadergen.codegen.sampler_states import sampler_state
from shadergen.codegen.stages import BY_NAME as STAGE_TABLE
from shadergen.semantics.registers import REGISTER_RANGES

if TYPE_CHECKING:
    from shadergen.codegen.mesh_types import MeshType
    from shadergen.codegen.passes import PassSpec
    from shadergen.codegen.program import StageProgram, SurfaceView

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


def _stage_entry(surface: str, stage: StageProgram | None) -> dict[str, Any] | None:
    if stage is None:
        return None
    return {"file": f"{surface}/{stage.filename}", "entry": "main",
            "profile": STAGE_TABLE[stage.stage].profile, "program": stage.program_hash}


def build_reflection(program: SurfaceView, spec: PassSpec, mesh: MeshType,
                     interface: Interface, stages: list[StageProgram],
                     omitted: str | None) -> dict[str, Any]:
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
        "stages": {name: _stage_entry(program.name, by_stage.get(name)) for name in spec.stages},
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
