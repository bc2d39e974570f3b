"""The GLSL backend: the same selection and interface as the HLSL, translated.

Everything the HLSL stage prints from the tree is printed by `GlslPrinter`
instead; the frames are `frame/<suffix>.glsl.j2` and `mesh/<name>.glsl.j2`, and a
pass's pixel template serves both languages (it extends the context's `frame`).
cbuffers become std140 blocks of `vec4` registers with the HLSL layout; each
(texture, sampler) pair the code uses becomes a combined sampler.  The
reflection's `glsl` section lists both, so a renderer binds the GLSL without
reading it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from shadergen.codegen.backend import Backend, StageRequest
from shadergen.codegen.emit import render
from shadergen.codegen.glsl.plain import (
    IMAGE_DIMENSIONS,
    PlainGlslPrinter,
    PlainResource,
    image_declaration,
    typedef_aliases,
)
from shadergen.codegen.glsl.printer import (
    FILTERS,
    CBufferMember,
    GlslError,
    GlslPrinter,
    helper_source,
    sampler_type,
)
from shadergen.codegen.program import StageProgram, SurfaceView
from shadergen.codegen.reflection import reflected_stages
from shadergen.codegen.stages import Stage
from shadergen.codegen.targets import TARGETS
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.symbols import Symbol
from shadergen.tools.validate import ValidationResult, validate_glsl

if TYPE_CHECKING:
    from shadergen.codegen.interface import Interface



def block_array(cbuffer: str) -> str:
    return f"cb_{cbuffer}"


class GlslBackend(Backend):
    target = TARGETS["glsl"]

    def stage(self, surface: SurfaceView, request: StageRequest,
              context: Mapping[str, Any]) -> StageProgram:
        template = request.templates.get(self.name)
        if template is None:
            raise GlslError(f"the pass's own {request.stage.name} template has no GLSL form "
                            f"(add '{request.stage.suffix}.glsl.j2' beside it)")
        used = surface.globals_read(request.selection, request.plan) | request.template_reads
        members: dict[str, CBufferMember] = {}
        blocks: dict[str, dict[str, Any]] = {}
        textures: dict[str, T.Type] = {}
        images: dict[str, dict[str, Any]] = {}  # RW textures a pass offers (voxelize)
        image_types: dict[str, T.ResourceType] = {}
        comparison: set[str] = set()  # comparison samplers: their pairs are shadow samplers
        models: dict[int, Any] = {}
        printed_as: dict[int, ast.FunctionDecl] = {}
        printed: dict[str, list[ast.Node]] = {"engine": [], "user": [], "lighting": []}
        for item in request.selection.items:
            lowered = surface.lowering.lowered(item)
            decl = request.plan.view.get(id(item)) or lowered.decl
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
                    if isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType) \
                            and symbol.type.kind in IMAGE_DIMENSIONS:
                        images[declarator.name] = image_declaration(
                            declarator.name, symbol.type, _register(lowered, declarator.name),
                            declarator)
                        image_types[declarator.name] = symbol.type
                    elif isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType):
                        textures[declarator.name] = symbol.type
                    elif isinstance(symbol, Symbol) and isinstance(symbol.type, T.SamplerType) \
                            and symbol.type.kind == "SamplerComparisonState":
                        comparison.add(declarator.name)
                continue
            models[id(decl)] = item.model
            if isinstance(decl, ast.FunctionDecl):
                printed_as[id(item.decl)] = printed_as[id(lowered.decl)] = decl
            printed[item.origin.split(":")[0]].append(decl)
        pairs: dict[str, dict[str, Any]] = {}

        def combined(texture: str, sampler: str | None, shadow: bool = False) -> str:
            name = f"{texture}_{sampler or 'texel'}"
            if texture not in textures:
                raise GlslError(f"'{texture}' is not a texture this stage binds")
            shadow = "Shadow" if sampler in comparison or shadow else ""
            pairs.setdefault(name, {"name": name, "texture": texture, "sampler": sampler,
                                    "type": sampler_type(textures[texture]) + shadow})
            return name

        struct_fields = _struct_fields(printed, models, context["interface"],
                                       request.stage.name)
        model_of = lambda node: models.get(id(node), surface.checked.model)  # noqa: E731
        structs = [d for decls in printed.values() for d in decls
                   if isinstance(d, ast.StructDecl)]
        typedefs = [d for decls in printed.values() for d in decls
                    if isinstance(d, ast.TypedefDecl)]
        if images or typedefs or any(s.methods for s in structs):
            # image loads, stores and atomics, typedefs spelled out where used, member
            # functions: the plain-HLSL printer's rules (without the source's comments,
            # which the HLSL of a surface does not keep either)
            try:
                aliases = typedef_aliases(typedefs)
            except GlslError as error:
                raise error.located(typedefs[0]) from None
            printer: GlslPrinter = PlainGlslPrinter(
                model_of, members, struct_fields, combined,
                {n: PlainResource(n, "image", t) for n, t in image_types.items()}, {},
                *aliases)
            printer.printed_as = printed_as
            printer.stage_name = request.stage.name  # what the stage may call (a LOD query)
            printer.keep_comments = False
            printer.register_structs(structs)
        else:
            printer = GlslPrinter(model_of, members, struct_fields, combined, printed_as)
        printed = {origin: [d for d in decls if not isinstance(d, ast.TypedefDecl)]
                   for origin, decls in printed.items()}
        texts = {origin: "\n\n".join("\n".join(_declaration(printer, d)) for d in decls)
                 for origin, decls in printed.items()}

        def cbuffer_read(name: str, index: str | None = None) -> str:
            member = members.get(name)
            if member is None:
                raise GlslError(f"the template reads '{name}', which no cbuffer of this stage has")
            return printer.read_text(member, index)

        context = {
            **context, "stage": request.stage.name, "language": "glsl",
            "frame": request.stage.frame("glsl"),
            "defines": dict(sorted(surface.defines.items())),
            "engine_declarations": texts["engine"], "user_declarations": texts["user"],
            "lighting_declarations": texts["lighting"], "cbuffer_read": cbuffer_read,
        }
        filename = self.filename(request)
        text = render(template, {
            **context, "helpers": helper_source(printer.helpers),
            "uniform_blocks": sorted(blocks.values(), key=lambda b: b["binding"]),
            "combined_samplers": [pairs[name] for name in sorted(pairs)],
            "images": [images[name] for name in sorted(images)],
        }, filename, surface.template_dirs, FILTERS)
        return StageProgram(filename, request.stage.name, text, request.selection, used,
                            language="glsl", bindings={"samplers": pairs, "blocks": blocks,
                                                       "images": images})

    def reflection_section(self, surface: SurfaceView, programs: list[StageProgram],
                           stage_names: Sequence[str]) -> dict[str, Any]:
        """`glsl`: each stage's file, and the uniform blocks and combined samplers to bind."""
        samplers: dict[str, dict[str, Any]] = {}
        blocks: dict[str, dict[str, Any]] = {}
        images: dict[str, dict[str, Any]] = {}
        for program in programs:
            assert program.bindings is not None
            for name, entry in program.bindings.get("images", {}).items():
                images.setdefault(name, {**entry, "stages": []})["stages"].append(program.stage)
            for name, entry in program.bindings["samplers"].items():
                samplers.setdefault(name, {**entry, "stages": []})["stages"].append(program.stage)
            for name, entry in program.bindings["blocks"].items():
                blocks.setdefault(name, {**entry, "stages": []})["stages"].append(program.stage)
        files = {p.stage: p.filename for p in programs}
        return {
            **{name: ({"file": f"{surface.name}/{files[name]}"} if name in files else None)
               for name in reflected_stages(stage_names)},
            "uniform_blocks": [blocks[k] for k in sorted(blocks)],
            "combined_samplers": [samplers[k] for k in sorted(samplers)],
            **({"images": [images[k] for k in sorted(images)]} if images else {}),
        }

    def validate(self, path: Path, stage: Stage) -> ValidationResult:
        return validate_glsl(path, stage.glslang)


def _declaration(printer: GlslPrinter, decl: ast.Node) -> list[str]:
    """One user or engine declaration as GLSL (a struct's member functions after it); a
    construct GLSL cannot express is the user's error, located at it."""
    try:
        lines = printer.decl(decl, 0)
        if isinstance(decl, ast.StructDecl) and decl.methods:
            assert isinstance(printer, PlainGlslPrinter)
            lines += ["", *printer.member_functions(decl, 0)]
        return lines
    except GlslError as error:
        raise error.located(decl) from None


def _register(lowered: Any, name: str) -> str:
    """The `u` register lowering gave the RW texture `name`."""
    return next(b.register for b in lowered.bindings if b.name == name)


def _struct_fields(printed: dict[str, list[ast.Node]], models: dict[int, Any],
                   interface: Interface, stage: str) -> dict[str, list[T.Type]]:
    fields: dict[str, list[T.Type]] = {
        "VTX_FUNC_INPUT": [f.type for f in interface.vertex_input_fields(stage)],
        "TESS_FUNC_INPUT": [f.type for f in interface.tess_inputs],
        "TESS_FUNC_OUTPUT": [f.type for f in interface.tess_outputs],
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
