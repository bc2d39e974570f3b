"""Plain HLSL programs to GLSL: the entry point's interface, resources, and the stage's shape.

`translate_program(checked, stage, entry)` takes a type-checked HLSL file (any SM5
file, not a surface) and returns the pruned HLSL and its GLSL 450 translation:

- everything the entry does not reach is left out (`analysis.selection.select`);
  registers and cbuffer offsets are made explicit (`codegen.lowering`), so the
  pruned HLSL, its SPIR-V and the GLSL bind the same resources;
- the entry function is printed as an ordinary GLSL function (renamed
  `<entry>_hlsl` when it is called `main`); the template
  `translate/<suffix>.glsl.j2` holds the GLSL `main()` that reads system values
  and stage inputs into its parameters, calls it, and writes its outputs;
- stage inputs and outputs that are not system values are `layout(location = i)`
  variables, numbered in the order the entry declares them (as glslang numbers
  them), named `in_<SEMANTIC>` / `out_<SEMANTIC>`;
- cbuffers are std140 blocks of `vec4` registers at binding = their `b` slot (the
  surface target's rule); each (texture, sampler) pair is one combined sampler at
  the next texture unit; RW textures are images at binding = their `u` slot;
  buffers are std430 storage blocks numbered in register order (t before u).

`bindings` in the result says all of that per resource (the reflection a
renderer binds from).  A construct the translator cannot express raises
`CompileError` located at it; nothing is half-translated.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from shadergen.analysis.selection import Item, ProgramIndex, select
from shadergen.codegen.emit import render
from shadergen.codegen.glsl.backend import FILTERS
from shadergen.codegen.glsl.buffer_layout import LayoutMismatch, check_element, structured_size
from shadergen.codegen.glsl.plain import (
    BUFFER_KINDS,
    BYTE_KINDS,
    IMAGE_DIMENSIONS,
    PlainGlslPrinter,
    PlainResource,
)
from shadergen.codegen.glsl.printer import (
    CBufferMember,
    GlslError,
    glsl_type,
    helper_source,
    sampler_type,
)
from shadergen.codegen.lowering import Lowering
from shadergen.codegen.stages import Stage
from shadergen.codegen.stages import stage as stage_row
from shadergen.frontend import ast
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics import types as T
from shadergen.semantics.check import CheckedUnit
from shadergen.semantics.symbols import Symbol
from shadergen.util.diagnostics import CompileError, Diagnostic

TARGETS = ("glsl", "spirv", "hlsl")
SUPPORTED_STAGES = ("vertex", "pixel", "compute")

# System values: semantic -> (GLSL built-in, its GLSL type), per stage and direction.
_INPUT_BUILTINS: dict[str, dict[str, tuple[str, str]]] = {
    "compute": {"SV_DISPATCHTHREADID": ("gl_GlobalInvocationID", "uvec3"),
                "SV_GROUPID": ("gl_WorkGroupID", "uvec3"),
                "SV_GROUPTHREADID": ("gl_LocalInvocationID", "uvec3"),
                "SV_GROUPINDEX": ("gl_LocalInvocationIndex", "uint")},
    "pixel": {"SV_POSITION": ("gl_FragCoord", "vec4"), "SV_ISFRONTFACE": ("gl_FrontFacing", "bool"),
              "SV_PRIMITIVEID": ("gl_PrimitiveID", "int"), "SV_SAMPLEINDEX": ("gl_SampleID", "int"),
              "SV_COVERAGE": ("gl_SampleMaskIn[0]", "int")},
    "vertex": {"SV_VERTEXID": ("gl_VertexID", "int"), "SV_INSTANCEID": ("gl_InstanceID", "int")},
}
_OUTPUT_BUILTINS: dict[str, dict[str, tuple[str, str]]] = {
    "pixel": {"SV_DEPTH": ("gl_FragDepth", "float"), "SV_COVERAGE": ("gl_SampleMask[0]", "int")},
    "vertex": {"SV_POSITION": ("gl_Position", "vec4")},
}
_IMAGE_FORMATS = {("float", 1): "r32f", ("float", 2): "rg32f", ("float", 4): "rgba32f",
                  ("int", 1): "r32i", ("int", 2): "rg32i", ("int", 4): "rgba32i",
                  ("uint", 1): "r32ui", ("uint", 2): "rg32ui", ("uint", 4): "rgba32ui"}
_IMAGE_TYPES = {"RWTexture1D": "image1D", "RWTexture1DArray": "image1DArray",
                "RWTexture2D": "image2D", "RWTexture2DArray": "image2DArray",
                "RWTexture3D": "image3D"}
_INTERPOLATION = {"nointerpolation": "flat", "noperspective": "noperspective",
                  "centroid": "centroid", "sample": "sample"}


@dataclass
class Translation:
    """One entry point translated: the text of the target asked for, the pruned HLSL,
    the GLSL (when the target is glsl), and the bindings a renderer needs."""

    target: str
    stage: str
    entry: str
    text: str
    hlsl: str
    glsl: str | None
    bindings: dict[str, Any]
    spirv: bytes | None = None
    files: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)


@dataclass
class Program:
    """What translation found: the selection, lowering and the entry item."""

    checked: CheckedUnit
    stage: Stage
    entry: ast.FunctionDecl
    index: ProgramIndex
    items: list[Item]
    lowering: Lowering


def locate(error: GlslError, fallback: ast.Node) -> CompileError:
    node = error.node if error.node is not None and error.node.span is not None else fallback
    return CompileError(Diagnostic.error(f"cannot translate to GLSL: {error}", node.span))


def find_program(checked: CheckedUnit, stage: str, entry: str) -> Program:
    """The entry function and everything it reaches; CompileError when there is none."""
    row = stage_row(stage)
    index = ProgramIndex()
    index.add_unit(checked.unit, "user", checked.model)
    found = [i for i in index.named(entry) if i.is_function and i.decl.body is not None]
    if not found:
        where = checked.unit.decls[0].span if checked.unit.decls else None
        raise CompileError(Diagnostic.error(f"no function '{entry}' with a body to use as the "
                                            f"{row.name} shader's entry point", where))
    decl = found[0].decl
    assert isinstance(decl, ast.FunctionDecl)
    if row.name not in SUPPORTED_STAGES:
        raise CompileError(Diagnostic.error(
            f"cannot translate to GLSL: {row.name} shaders are not translated yet "
            f"(supported: {', '.join(SUPPORTED_STAGES)})", decl.span))
    selection = select(index, [found[0]])
    return Program(checked, row, decl, index, selection.items, Lowering(index))


def pruned_hlsl(program: Program) -> str:
    """The self-contained HLSL of the entry: reached declarations, explicit registers."""
    printer = HlslPrinter()
    chunks = ["\n".join(printer.decl(program.lowering.lowered(item).decl, 0))
              for item in program.items]
    return "\n\n".join(chunks) + "\n"


def translate_program(checked: CheckedUnit, stage: str, entry: str) -> tuple[str, str, dict]:
    """(pruned HLSL, GLSL, bindings) of one entry point of a checked HLSL file."""
    program = find_program(checked, stage, entry)
    hlsl = pruned_hlsl(program)
    try:
        glsl, bindings = _Assembler(program).run()
    except GlslError as error:
        raise locate(error, program.entry) from None
    return hlsl, glsl, bindings


class _Assembler:
    """Collects one program's resources and interface and renders its GLSL."""

    def __init__(self, program: Program) -> None:
        self.program = program
        self.model = program.checked.model
        self.members: dict[str, CBufferMember] = {}
        self.blocks: list[dict[str, Any]] = []
        self.cbuffers: list[dict[str, Any]] = []
        self.textures: dict[str, tuple[T.ResourceType, str]] = {}  # name -> (type, register)
        self.samplers: dict[str, str] = {}
        self.resources: dict[str, PlainResource] = {}
        self.images: list[dict[str, Any]] = []
        self.buffers: list[dict[str, Any]] = []
        self.pairs: dict[str, dict[str, Any]] = {}
        self.printed: list[ast.Node] = []

    def run(self) -> tuple[str, dict[str, Any]]:
        for item in self.program.items:
            self._collect(item)
        self._number_buffers()
        entry = self.program.entry
        glsl_entry = f"{entry.name}_hlsl" if entry.name == "main" else entry.name
        printer = PlainGlslPrinter(lambda node: self.model, self.members, {}, self._combined,
                                   self.resources, {entry.name: glsl_entry})
        types = ["\n".join(printer.decl(d, 0)) for d in self.printed
                 if isinstance(d, ast.StructDecl)]
        declarations = ["\n".join(printer.decl(d, 0)) for d in self.printed
                        if not isinstance(d, ast.StructDecl)]
        interface = _Interface(self.program, printer, glsl_entry).build()
        for unit, pair in enumerate(sorted(self.pairs.values(), key=lambda p: p["name"])):
            pair["unit"] = unit
        row = self.program.stage
        context = {
            "stage": row.name, "helpers": helper_source(printer.helpers),
            "uniform_blocks": self.blocks,
            "combined_samplers": sorted(self.pairs.values(), key=lambda p: p["name"]),
            "images": self.images, "buffers": self.buffers,
            "types": "\n\n".join(types), "declarations": "\n\n".join(declarations),
            **interface,
        }
        text = render(f"translate/{row.suffix}.glsl.j2", context, f"{entry.name}.glsl",
                      filters=FILTERS)
        bindings = {
            "stage": row.name, "entry": entry.name, "glsl_entry": glsl_entry,
            "constant_buffers": self.cbuffers,
            "textures": [{"name": n, "type": str(t), "register": r, "slot": int(r[1:])}
                         for n, (t, r) in self.textures.items()],
            "samplers": [{"name": n, "register": r, "slot": int(r[1:])}
                         for n, r in self.samplers.items()],
            "combined_samplers": context["combined_samplers"],
            "images": self.images, "storage_buffers": self.buffers,
            "inputs": interface["inputs"], "outputs": interface["outputs"],
            "numthreads": interface.get("numthreads"),
        }
        return text, bindings

    # ------------------------------------------------------------ resources

    def _collect(self, item: Item) -> None:
        lowered = self.program.lowering.lowered(item)
        if lowered.layout is not None:
            layout = lowered.layout
            array = f"cb_{layout.name}"
            for member in layout.packed.members:
                if isinstance(member.type, T.StructType) or isinstance(
                        member.type, T.ArrayType) and isinstance(member.type.element,
                                                                 T.StructType):
                    raise GlslError(f"cbuffer member '{member.name}' of struct type",
                                    item.decl)
                self.members[member.name] = CBufferMember(array, member)
            slot = int(layout.register[1:])
            self.blocks.append({"name": f"{layout.name}_block", "array": array,
                                "binding": slot, "registers": layout.packed.registers})
            self.cbuffers.append({
                "name": layout.name, "register": layout.register, "slot": slot,
                "binding": slot, "size": layout.packed.size,
                "registers": layout.packed.registers,
                "members": [{"name": m.name, "type": str(m.type), "offset": m.offset,
                             "size": m.size, "row_major": m.row_major,
                             "array_stride": m.array_stride} for m in layout.packed.members]})
            return
        decl = item.decl
        if isinstance(decl, ast.VarDecl) and lowered.bindings:
            registers = {b.name: b.register for b in lowered.bindings}
            for declarator in decl.declarators:
                symbol = item.model.symbols.get(id(declarator))
                if isinstance(symbol, Symbol) and declarator.name in registers:
                    self._resource(declarator, symbol.type, registers[declarator.name])
            return
        if isinstance(decl, ast.TypedefDecl):
            raise GlslError("a typedef (GLSL has none)", decl)
        if isinstance(decl, ast.BufferDecl):
            raise GlslError(f"'{decl.kind} {decl.name}'", decl)
        if isinstance(decl, ast.StructDecl) and not decl.fields:
            raise GlslError(f"the empty struct '{decl.name}' (GLSL has none)", decl)
        self.printed.append(decl)

    def _resource(self, declarator: ast.Declarator, t: T.Type, register: str) -> None:
        name = declarator.name
        if declarator.array_dims or isinstance(t, T.ArrayType):
            raise GlslError(f"the resource array '{name}'", declarator)
        if isinstance(t, T.SamplerType):
            self.samplers[name] = register
            return
        assert isinstance(t, T.ResourceType)
        if t.kind in IMAGE_DIMENSIONS:
            element = t.element or T.VectorType(T.FLOAT, 4)
            scalar = T.scalar_of(element)
            size = element.size if isinstance(element, T.VectorType) else 1
            fmt = _IMAGE_FORMATS.get((scalar.kind if scalar else "", size))
            if fmt is None:
                raise GlslError(f"'{t}' (no GLSL image format holds '{element}')", declarator)
            prefix = {"int": "i", "uint": "u"}.get(scalar.kind if scalar else "", "")
            self.resources[name] = PlainResource(name, "image", t)
            self.images.append({"name": name, "type": prefix + _IMAGE_TYPES[t.kind],
                                "hlsl_type": str(t), "format": fmt, "register": register,
                                "binding": int(register[1:]), "coherent": True})
            return
        if t.kind in BUFFER_KINDS or t.kind in BYTE_KINDS:
            element = t.element if t.kind not in BYTE_KINDS else T.UINT
            assert element is not None
            try:
                check_element(element)
            except LayoutMismatch as error:
                raise GlslError(f"'{t} {name}': {error}", declarator) from None
            self.resources[name] = PlainResource(name, "bytes" if t.kind in BYTE_KINDS
                                                 else "buffer", t)
            self.buffers.append({"name": name, "block": f"{name}_buffer",
                                 "element": glsl_type(element), "hlsl_type": str(t),
                                 "stride": structured_size(element), "register": register,
                                 "readonly": not t.kind.startswith("RW")})
            return
        try:
            sampler_type(t)
        except GlslError:
            raise GlslError(f"'{t} {name}'", declarator) from None
        self.textures[name] = (t, register)

    def _number_buffers(self) -> None:
        self.buffers.sort(key=lambda b: (b["register"][0] != "t", int(b["register"][1:])))
        for binding, buffer in enumerate(self.buffers):
            buffer["binding"] = binding

    def _combined(self, texture: str, sampler: str | None, shadow: bool = False) -> str:
        if texture not in self.textures:
            raise GlslError(f"'{texture}' is not a texture")
        t = self.textures[texture][0]
        name = f"{texture}_{sampler or 'texel'}"
        kind = sampler_type(t) + ("Shadow" if shadow else "")
        existing = self.pairs.get(name)
        if existing is not None and existing["type"] != kind:
            raise GlslError(f"'{texture}' sampled with '{sampler}' both as a shadow and a "
                            "plain texture")
        self.pairs.setdefault(name, {"name": name, "texture": texture, "sampler": sampler,
                                     "type": kind, "shadow": shadow})
        return name


class _Interface:
    """The entry's parameters and result as GLSL built-ins and location variables."""

    def __init__(self, program: Program, printer: PlainGlslPrinter, glsl_entry: str) -> None:
        self.program = program
        self.printer = printer
        self.stage = program.stage.name
        self.glsl_entry = glsl_entry
        self.inputs: list[dict[str, Any]] = []
        self.outputs: list[dict[str, Any]] = []
        self.locals: list[dict[str, Any]] = []
        self.writes: list[dict[str, str]] = []

    def build(self) -> dict[str, Any]:
        entry = self.program.entry
        model = self.program.checked.model
        args = []
        for param in entry.params:
            symbol = model.symbols.get(id(param))
            if not isinstance(symbol, Symbol):
                raise GlslError(f"untyped parameter '{param.name}'", param)
            name = f"p_{param.name}"
            is_out = "out" in param.modifiers or "inout" in param.modifiers
            if "inout" in param.modifiers:
                raise GlslError(f"the inout entry parameter '{param.name}'", param)
            local = {"type": glsl_type(symbol.type), "name": name, "reads": []}
            self.locals.append(local)
            if is_out:
                self._outputs(symbol.type, name, "", _semantic(param.qualifiers), param)
            else:
                local["reads"] = self._inputs(symbol.type, "", _semantic(param.qualifiers),
                                              param.modifiers, param)
            args.append(name)
        result = None
        result_type = getattr(model.symbols.get(id(entry)), "result", None)
        if result_type is not None and not isinstance(result_type, T.VoidType):
            result = {"type": glsl_type(result_type), "name": "result"}
            self._outputs(result_type, "result", "", _semantic(entry.qualifiers), entry)
        return {"inputs": self.inputs, "outputs": self.outputs, "locals": self.locals,
                "call": {"function": self.glsl_entry, "args": args, "result": result},
                "writes": self.writes, **self._attributes()}

    def _fields(self, t: T.StructType, node: ast.Node) -> list[tuple[str, T.Type, str | None,
                                                                     list[str], ast.Node]]:
        item = self.program.index.types.get(t.name)
        if item is None or not isinstance(item.decl, ast.StructDecl):
            raise GlslError(f"struct '{t.name}' is not declared here", node)
        fields = []
        types = dict(t.fields)
        for member in item.decl.fields:
            for declarator in member.declarators:
                fields.append((declarator.name, types[declarator.name],
                               _semantic(declarator.qualifiers), member.modifiers, declarator))
        return fields

    def _inputs(self, t: T.Type, path: str, semantic: str | None, modifiers: list[str],
                node: ast.Node) -> list[dict[str, str]]:
        if isinstance(t, T.StructType) and semantic is None:
            reads = []
            for name, field_type, field_semantic, field_modifiers, field_node in \
                    self._fields(t, node):
                reads += self._inputs(field_type, f"{path}.{self.printer.name(name)}",
                                      field_semantic, field_modifiers, field_node)
            return reads
        if semantic is None:
            raise GlslError("an entry input without a semantic", node)
        builtin = _INPUT_BUILTINS.get(self.stage, {}).get(semantic.upper())
        target = glsl_type(t)
        if builtin is not None:
            return [{"path": path, "value": _converted(builtin[0], builtin[1], t)}]
        if semantic.upper().startswith("SV_") and self.stage != "vertex":
            # a vertex shader's inputs are all attributes, whatever their semantic
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader input",
                            node)
        if self.stage == "compute":
            raise GlslError(f"the compute shader input '{semantic}' (not a system value)", node)
        variable = f"in_{semantic}"
        self.inputs.append({"name": variable, "semantic": semantic, "type": target,
                            "hlsl_type": str(t), "location": len(self.inputs),
                            "interpolation": _interpolation(modifiers, t)
                            if self.stage == "pixel" else ""})
        return [{"path": path, "value": variable}]

    def _outputs(self, t: T.Type, value: str, path: str, semantic: str | None,
                 node: ast.Node) -> None:
        if isinstance(t, T.StructType) and semantic is None:
            for name, field_type, field_semantic, modifiers, field_node in self._fields(t, node):
                self._output_field(field_type, value, f"{path}.{self.printer.name(name)}",
                                   field_semantic, modifiers, field_node)
            return
        self._output_field(t, value, path, semantic, [], node)

    def _output_field(self, t: T.Type, value: str, path: str, semantic: str | None,
                      modifiers: list[str], node: ast.Node) -> None:
        if semantic is None:
            raise GlslError("an entry output without a semantic", node)
        upper = semantic.upper()
        builtin = _OUTPUT_BUILTINS.get(self.stage, {}).get(upper)
        source = value + path
        if builtin is not None:
            self.writes.append({"target": builtin[0],
                                "value": _converted(source, glsl_type(t), _parse(builtin[1]))})
            return
        if self.stage == "pixel" and upper.startswith("SV_TARGET"):
            index = int(upper[len("SV_TARGET"):] or 0)
            variable = f"out_Target{index}"
            self.outputs.append({"name": variable, "semantic": semantic, "type": glsl_type(t),
                                 "hlsl_type": str(t), "location": index, "interpolation": ""})
            self.writes.append({"target": variable, "value": source})
            return
        if upper.startswith("SV_") or self.stage != "vertex":
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader output",
                            node)
        variable = f"out_{semantic}"
        self.outputs.append({"name": variable, "semantic": semantic, "type": glsl_type(t),
                             "hlsl_type": str(t), "location": len(self.outputs),
                             "interpolation": _interpolation(modifiers, t)})
        self.writes.append({"target": variable, "value": source})

    def _attributes(self) -> dict[str, Any]:
        entry = self.program.entry
        found: dict[str, Any] = {}
        for attribute in entry.attributes:
            if attribute.name.lower() == "numthreads":
                values = [_constant(a, self.program.checked, attribute)
                          for a in attribute.args or []]
                if len(values) != 3:
                    raise GlslError("[numthreads] without three sizes", attribute)
                found["numthreads"] = values
            elif attribute.name.lower() == "earlydepthstencil":
                found["early_depth"] = True
        if self.stage == "compute" and "numthreads" not in found:
            raise GlslError("a compute shader without [numthreads]", entry)
        return found


def _semantic(qualifiers: Sequence[ast.Node]) -> str | None:
    for qualifier in qualifiers:
        if isinstance(qualifier, ast.Semantic):
            return qualifier.name
    return None


def _interpolation(modifiers: Sequence[str], t: T.Type) -> str:
    scalar = T.scalar_of(t)
    if scalar is not None and scalar.kind in ("int", "uint", "bool"):
        return "flat"
    return " ".join(_INTERPOLATION[m] for m in modifiers if m in _INTERPOLATION)


_GLSL_TYPES = {"uvec3": T.VectorType(T.UINT, 3), "uint": T.UINT, "int": T.INT,
               "vec4": T.VectorType(T.FLOAT, 4), "bool": T.BOOL, "float": T.FLOAT}


def _parse(glsl: str) -> T.Type:
    return _GLSL_TYPES[glsl]


def _converted(value: str, source_glsl: str | T.Type, target: T.Type) -> str:
    """`value` (of GLSL type `source_glsl`) as the GLSL type of `target`: narrowed, cast."""
    source = _parse(source_glsl) if isinstance(source_glsl, str) else source_glsl
    target_text = glsl_type(target)
    source_size = source.size if isinstance(source, T.VectorType) else 1
    target_size = target.size if isinstance(target, T.VectorType) else 1
    if target_size > source_size:
        raise GlslError(f"a '{target}' read from a {source_size}-component system value")
    if target_size < source_size:
        value = f"{value}.{'xyzw'[:target_size]}"
    same = glsl_type(source) if target_size == source_size else None
    return value if same == target_text else f"{target_text}({value})"


def _constant(expr: ast.Expr, checked: CheckedUnit, node: ast.Node) -> int:
    """An attribute argument's integer value (a literal, possibly negated)."""
    if isinstance(expr, ast.Literal) and expr.kind == "int":
        return int(expr.text.rstrip("uUlL"), 0)
    raise GlslError("an attribute argument that is not an integer literal", node)
