"""The GLSL stages of a variant: the same selection and interface as its HLSL, translated.

Everything the HLSL stage prints from the tree is printed by `GlslPrinter`
instead; the frames are `frame/vs.glsl.j2` / `frame/ps.glsl.j2` and
`mesh/<name>.glsl.j2`, and a pass's pixel template serves both languages (it
extends the context's `frame`).  cbuffers become std140 blocks of `vec4`
registers with the HLSL layout; each (texture, sampler) pair the code uses
becomes a combined sampler.  The reflection's `glsl` section lists both, so a
renderer binds the GLSL without reading it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from shadergen.analysis.selection import Selection
from shadergen.codegen.emit import render
from shadergen.codegen.glsl.printer import (
    CBufferMember,
    GlslError,
    GlslPrinter,
    helper_source,
    sampler_type,
)
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.symbols import Symbol

if TYPE_CHECKING:
    from shadergen.analysis.stage_plan import Plan, StagePlan
    from shadergen.codegen.interface import Interface
    from shadergen.codegen.mesh_types import MeshType
    from shadergen.codegen.passes import PassSpec
    from shadergen.codegen.program import StageProgram, SurfaceView


def block_array(cbuffer: str) -> str:
    return f"cb_{cbuffer}"


def glsl_stages(program: SurfaceView, spec: PassSpec, mesh: MeshType,
                context: dict[str, Any], vs: Selection, ps: Selection | None, plan: Plan,
                trim: bool, vertex_reads: set[str], pixel_reads: set[str],
                interface: Interface) -> tuple[list[StageProgram], dict[str, Any]]:
    stem = f"{spec.name}.{mesh.name}"
    vertex_template = "frame/vs.glsl.j2"
    if spec.vertex_template != "frame/vs.hlsl.j2":
        raise GlslError(f"pass '{spec.name}' has its own vertex template, with no GLSL form")
    stages = [_stage(program, f"{stem}.vs.glsl", "vertex", vertex_template, vs, plan.vertex,
                     context, vertex_reads, interface)]
    if ps is not None:
        stages.append(_stage(program, f"{stem}.ps.glsl", "pixel", spec.pixel_template, ps,
                             plan.pixel, context, pixel_reads, interface))
    samplers: dict[str, dict[str, Any]] = {}
    blocks: dict[str, dict[str, Any]] = {}
    for stage in stages:
        for name, entry in stage.glsl["samplers"].items():
            samplers.setdefault(name, {**entry, "stages": []})["stages"].append(stage.stage)
        for name, entry in stage.glsl["blocks"].items():
            blocks.setdefault(name, {**entry, "stages": []})["stages"].append(stage.stage)
    reflection = {
        "vertex": {"file": f"{program.name}/{stages[0].filename}"},
        "pixel": {"file": f"{program.name}/{stages[1].filename}"} if len(stages) > 1 else None,
        "uniform_blocks": [blocks[k] for k in sorted(blocks)],
        "combined_samplers": [samplers[k] for k in sorted(samplers)],
    }
    return stages, reflection


def _stage(program: SurfaceView, filename: str, stage: str, template: str,
           selection: Selection, plan: StagePlan, context: dict[str, Any],
           template_reads: set[str], interface: Interface) -> StageProgram:
    from shadergen.codegen.program import StageProgram

    used = program.globals_read(selection, plan) | template_reads
    members: dict[str, CBufferMember] = {}
    blocks: dict[str, dict[str, Any]] = {}
    textures: dict[str, T.Type] = {}
    models: dict[int, Any] = {}
    printed: dict[str, list[ast.Node]] = {"engine": [], "user": [], "lighting": []}
    for item in selection.items:
        lowered = program.lowering.lowered(item)
        decl = plan.view.get(id(item)) or lowered.decl
        if lowered.layout is not None:
            layout = lowered.layout
            for member in layout.packed.members:
                members[member.name] = CBufferMember(block_array(layout.name), member)
            blocks[layout.name] = {"name": f"{layout.name}_block",
                                   "array": block_array(layout.name),
                                   "binding": int(layout.register[1:]),
                                   "registers": layout.packed.registers}
            continue
        if isinstance(item.decl, ast.VarDecl) and lowered.bindings:
            for declarator in item.decl.declarators:
                symbol = item.model.symbols.get(id(declarator))
                if isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType):
                    textures[declarator.name] = symbol.type
            continue
        models[id(decl)] = item.model
        printed[item.origin.split(":")[0]].append(decl)
    pairs: dict[str, dict[str, Any]] = {}

    def combined(texture: str, sampler: str | None) -> str:
        name = f"{texture}_{sampler or 'texel'}"
        if texture not in textures:
            raise GlslError(f"'{texture}' is not a texture this stage binds")
        pairs.setdefault(name, {"name": name, "texture": texture, "sampler": sampler,
                                "type": sampler_type(textures[texture])})
        return name

    struct_fields = _struct_fields(printed, models, interface)
    printer = GlslPrinter(lambda node: models.get(id(node), program.checked.model), members,
                          struct_fields, combined)
    texts = {origin: "\n\n".join("\n".join(printer.decl(d, 0)) for d in decls)
             for origin, decls in printed.items()}

    def cbuffer_read(name: str, index: str | None = None) -> str:
        member = members.get(name)
        if member is None:
            raise GlslError(f"the template reads '{name}', which no cbuffer of this stage has")
        return printer.read_text(member, index)

    context = {
        **context, "stage": stage, "language": "glsl", "frame": "frame/ps.glsl.j2",
        "defines": dict(sorted(program.defines.items())),
        "engine_declarations": texts["engine"], "user_declarations": texts["user"],
        "lighting_declarations": texts["lighting"], "cbuffer_read": cbuffer_read,
    }
    text = render(template, {
        **context, "helpers": helper_source(printer.helpers),
        "uniform_blocks": sorted(blocks.values(), key=lambda b: b["binding"]),
        "combined_samplers": [pairs[name] for name in sorted(pairs)],
    }, filename, program.template_dirs)
    return StageProgram(filename, stage, text, selection, used,
                        {"samplers": pairs, "blocks": blocks})


def _struct_fields(printed: dict[str, list[ast.Node]], models: dict[int, Any],
                   interface: Interface) -> dict[str, list[T.Type]]:
    fields: dict[str, list[T.Type]] = {
        "VTX_FUNC_INPUT": [f.type for f in interface.vertex_inputs],
        "VTX_FUNC_OUTPUT": [f.type for f in interface.interpolants],
        "SUF_FUNC_INPUT": [f.type for f in interface.interpolants],
        "SUF_FUNC_OUTPUT": [f.type for f in interface.surface_outputs],
        "LIGHT_FUNC_INPUT": [f.type for f in interface.light_inputs],
        "LIGHT_FUNC_OUTPUT": [f.type for f in interface.light_outputs],
    }
    for types in fields.values():
        if not types:
            types.append(T.INT)  # the placeholder member frame/structs.glsl.j2 declares
    for decls in printed.values():
        for decl in decls:
            if isinstance(decl, ast.StructDecl):
                model = models.get(id(decl))
                full = model.structs.get(decl.name) if model is not None else None
                if full is not None:
                    kept = {d.name for m in decl.fields for d in m.declarators}
                    fields[decl.name] = [t for n, t in full.fields if n in kept]
    return fields
