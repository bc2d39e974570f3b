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

import contextlib
import dataclasses
import functools
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from shadergen.analysis.selection import Item, ProgramIndex, select
from shadergen.codegen.emit import render
from shadergen.codegen.glsl.buffer_layout import (
    LayoutMismatch,
    check_element,
    packed_words,
    std430_words,
    structured_size,
)
from shadergen.codegen.glsl.plain import (
    BUFFER_KINDS,
    BYTE_KINDS,
    COUNTER_METHODS,
    IMAGE_DIMENSIONS,
    PlainGlslPrinter,
    PlainResource,
    image_declaration,
    packed_load,
    packed_member_stores,
    packed_stores,
    typedef_aliases,
)
from shadergen.codegen.glsl.printer import (
    FILTERS,
    PATCH_KINDS,
    CBufferMember,
    GlslError,
    GlslPrinter,
    degenerate,
    glsl_type,
    helper_source,
    sampler_type,
)
from shadergen.codegen.glsl.resource_members import holds_resources, is_resource
from shadergen.codegen.glsl.specialize import Specializations
from shadergen.codegen.layout import PackedMember, pack_cbuffer
from shadergen.codegen.lowering import Lowering
from shadergen.codegen.stages import Stage
from shadergen.codegen.stages import stage as stage_row
from shadergen.frontend import ast
from shadergen.frontend.literals import int_value
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics import types as T
from shadergen.semantics.check import CheckedUnit
from shadergen.semantics.symbols import Symbol
from shadergen.util.diagnostics import CompileError, Diagnostic

TARGETS = ("glsl", "spirv", "hlsl")
SUPPORTED_STAGES = ("vertex", "hull", "domain", "geometry", "pixel", "compute")

# SV_ClipDistance<i> / SV_CullDistance<i>: one gl_ClipDistance / gl_CullDistance array per
# direction, semantic index i at the sum of the sizes of the lower indices (glslang's order).
_DISTANCE = re.compile(r"SV_(CLIP|CULL)DISTANCE(\d*)", re.IGNORECASE)
# System values: semantic -> (GLSL built-in, its GLSL type), per stage and direction.
_INPUT_BUILTINS: dict[str, dict[str, tuple[str, str]]] = {
    "compute": {"SV_DISPATCHTHREADID": ("gl_GlobalInvocationID", "uvec3"),
                "SV_GROUPID": ("gl_WorkGroupID", "uvec3"),
                "SV_GROUPTHREADID": ("gl_LocalInvocationID", "uvec3"),
                "SV_GROUPINDEX": ("gl_LocalInvocationIndex", "uint")},
    "pixel": {"SV_POSITION": ("gl_FragCoord", "vec4"), "SV_ISFRONTFACE": ("gl_FrontFacing", "bool"),
              "SV_RENDERTARGETARRAYINDEX": ("gl_Layer", "int"),
              "SV_VIEWPORTARRAYINDEX": ("gl_ViewportIndex", "int"),
              "SV_PRIMITIVEID": ("gl_PrimitiveID", "int"), "SV_SAMPLEINDEX": ("gl_SampleID", "int"),
              "SV_COVERAGE": ("gl_SampleMaskIn[0]", "int")},
    "vertex": {"SV_VERTEXID": ("gl_VertexID", "int"), "SV_INSTANCEID": ("gl_InstanceID", "int")},
    "geometry": {"SV_PRIMITIVEID": ("gl_PrimitiveIDIn", "int"),
                 "SV_GSINSTANCEID": ("gl_InvocationID", "int")},
    "hull": {"SV_OUTPUTCONTROLPOINTID": ("gl_InvocationID", "int"),
             "SV_PRIMITIVEID": ("gl_PrimitiveID", "int")},
    "domain": {"SV_DOMAINLOCATION": ("gl_TessCoord", "vec3"),
               "SV_PRIMITIVEID": ("gl_PrimitiveID", "int")},
}
# Layer and viewport from a vertex or domain shader: GL_ARB_shader_viewport_layer_array.
_LAYER = {"SV_RENDERTARGETARRAYINDEX": ("gl_Layer", "int"),
          "SV_VIEWPORTARRAYINDEX": ("gl_ViewportIndex", "int")}
_LAYER_EXTENSION = "GL_ARB_shader_viewport_layer_array"
# System values a vertex, geometry or domain shader may pass on as ordinary outputs (and
# SV_Target<n>, which means nothing before the pixel stage: glslang places it like the others).
_PASSED_ON = frozenset({"SV_INSTANCEID", "SV_VERTEXID", "SV_PRIMITIVEID"})
_DOMAINS = {"tri": "triangles", "quad": "quads", "isoline": "isolines"}
_SPACING = {"integer": "equal_spacing", "pow2": "equal_spacing",
            "fractional_even": "fractional_even_spacing",
            "fractional_odd": "fractional_odd_spacing"}
_WINDING = {"triangle_cw": "cw", "triangle_ccw": "ccw", "point": "point_mode", "line": ""}
# Per-vertex inputs of a geometry shader's input array: gl_in[i].<member>.
_VERTEX_ARRAY_BUILTINS = {"SV_POSITION": ("gl_Position", "vec4")}
# Conservative depth outputs: gl_FragDepth redeclared with the promise D3D's semantic makes
_DEPTH_LAYOUTS = {"SV_DEPTHGREATEREQUAL": "depth_greater", "SV_DEPTHLESSEQUAL": "depth_less"}
# `[[vk::builtin("PointSize")]]` on an output (glslang's PointSize built-in): gl_PointSize,
# whatever its semantic (a bare PSIZE is an ordinary output, as glslang makes it)
_POINT_SIZE = ("gl_PointSize", "float")
_OUTPUT_BUILTINS: dict[str, dict[str, tuple[str, str]]] = {
    "pixel": {"SV_DEPTH": ("gl_FragDepth", "float"), "SV_COVERAGE": ("gl_SampleMask[0]", "int"),
              "SV_DEPTHGREATEREQUAL": ("gl_FragDepth", "float"),
              "SV_DEPTHLESSEQUAL": ("gl_FragDepth", "float")},
    "vertex": {"SV_POSITION": ("gl_Position", "vec4"), **_LAYER},
    "domain": {"SV_POSITION": ("gl_Position", "vec4"), **_LAYER},
    "geometry": {"SV_POSITION": ("gl_Position", "vec4"),
                 "SV_RENDERTARGETARRAYINDEX": ("gl_Layer", "int"),
                 "SV_VIEWPORTARRAYINDEX": ("gl_ViewportIndex", "int"),
                 "SV_PRIMITIVEID": ("gl_PrimitiveID", "int")},
}
_PRIMITIVES = {"point": "points", "line": "lines", "triangle": "triangles",
               "lineadj": "lines_adjacency", "triangleadj": "triangles_adjacency"}
_STREAMS = {"PointStream": "points", "LineStream": "line_strip",
            "TriangleStream": "triangle_strip"}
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
    pruned: Callable[[], str] = field(repr=False)  # the pruned HLSL, printed when asked
    glsl: str | None = None
    bindings: dict[str, Any] = field(default_factory=dict)
    spirv: bytes | None = None
    files: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def hlsl(self) -> str:
        """The pruned, self-contained HLSL (printed on first use: the GLSL target has no
        need of it)."""
        return self.pruned()


@dataclass
class Program:
    """What translation found: the selection, lowering and the entry item."""

    checked: CheckedUnit
    stage: Stage
    entry: ast.FunctionDecl
    index: ProgramIndex
    items: list[Item]
    lowering: Lowering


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
    roots = [found[0]]
    if row.name == "hull":
        constant = _string_attribute(decl, "patchconstantfunc")
        if constant is None:
            raise CompileError(Diagnostic.error(
                "cannot translate to GLSL: a hull shader without [patchconstantfunc]",
                decl.span))
        functions = [i for i in index.named(constant) if i.is_function]
        if not functions:
            raise CompileError(Diagnostic.error(
                f"no patch-constant function '{constant}'", decl.span))
        roots.append(functions[0])
    for attribute in decl.attributes:  # [numthreads(GROUP, ...)]: the constants it names
        for node in ast.walk(attribute):
            if isinstance(node, ast.Identifier):
                roots += [i for i in index.named(node.name) if not i.is_function]
    selection = select(index, roots)
    return Program(checked, row, decl, index, selection.items, Lowering(index))


def pruned_hlsl(program: Program) -> str:
    """The self-contained HLSL of the entry: reached declarations, explicit registers."""
    printer = HlslPrinter()
    chunks = ["\n".join(printer.decl(program.lowering.lowered(item).decl, 0))
              for item in program.items]
    return "\n\n".join(chunks) + "\n"


def translate_program(checked: CheckedUnit, stage: str, entry: str
                      ) -> tuple[Callable[[], str], str, dict]:
    """(pruned HLSL, GLSL, bindings) of one entry point of a checked HLSL file; the pruned
    HLSL is a function that prints it on its first call (only the hlsl and spirv targets
    read it)."""
    program = find_program(checked, stage, entry)
    try:
        glsl, bindings = _Assembler(program).run()
    except GlslError as error:
        raise error.located(program.entry) from None
    return functools.cache(lambda: pruned_hlsl(program)), glsl, bindings


class _Assembler:
    """Collects one program's resources and interface and renders its GLSL."""

    def __init__(self, program: Program) -> None:
        self.program = program
        self.model = program.checked.model
        self.members: dict[str, CBufferMember] = {}
        self.blocks: list[dict[str, Any]] = []
        self.cbuffers: list[dict[str, Any]] = []
        self.textures: dict[str, tuple[T.ResourceType, str]] = {}  # name -> (type, register)
        self.texture_arrays: dict[str, int] = {}  # a texture array's name -> its size
        self.samplers: dict[str, str] = {}
        self.resources: dict[str, PlainResource] = {}
        self.images: list[dict[str, Any]] = []
        self.buffers: list[dict[str, Any]] = []
        self._packed_elements: dict[str, T.Type] = {}  # a repacked buffer -> its element type
        self.pairs: dict[str, dict[str, Any]] = {}
        self.printed: list[ast.Node] = []
        self.globals: list[tuple[str, T.Type, bool]] = []
        self.typedefs: list[ast.TypedefDecl] = []  # spelled out where used (GLSL has none)
        self.counted: set[str] | None = None
        self.specializations = Specializations(lambda node: self.model)
        # whether the program has structs with resource members (most have none)
        self.resource_structs = self.specializations.members.holders(self.model)

    def run(self) -> tuple[str, dict[str, Any]]:
        items = self.program.items
        self.specializations.scan([i.decl for i in items if isinstance(i.decl, ast.FunctionDecl)],
                                  [m for i in items if isinstance(i.decl, ast.StructDecl)
                                   for m in i.decl.methods])
        for item in self.program.items:
            self._collect(item)
        self._globals_block()
        self._separate_block_bindings()
        self._number_buffers()
        entry = self.program.entry
        glsl_entry = f"{entry.name}_hlsl" if entry.name == "main" else entry.name
        printer = PlainGlslPrinter(lambda node: self.model, self.members, {}, self._combined,
                                   self.resources, {entry.name: glsl_entry},
                                   *typedef_aliases(self.typedefs))
        printer.specializations = self.specializations
        printer.resource_structs = self.resource_structs
        printer.stage_name = self.program.stage.name
        structs = [d for d in self.printed if isinstance(d, ast.StructDecl)]
        printer.register_structs(structs)
        interface = _Interface(self.program, printer, glsl_entry).build()
        types = ["\n".join(printer.decl(d, 0)) for d in structs]
        # member functions where their struct is declared, among the functions and globals
        declarations = ["\n".join(printer.member_functions(d, 0) if isinstance(
            d, ast.StructDecl) else printer.decl(d, 0)) for d in self.printed
            if not isinstance(d, ast.StructDecl) or d.methods]
        unit = 0
        for pair in sorted(self.pairs.values(), key=lambda p: p["name"]):
            pair["unit"] = unit  # an array's elements at the units after it
            unit += pair.get("count", 1)
        row = self.program.stage
        context = {
            "stage": row.name, "helpers": helper_source(printer.helpers),
            "uniform_blocks": self.blocks,
            "combined_samplers": sorted(self.pairs.values(), key=lambda p: p["name"]),
            "images": self.images, "buffers": self.buffers,
            "member_stores": self._member_stores(printer.packed_members),
            "types": "\n\n".join(types), "declarations": "\n\n".join(declarations),
            **interface, "extensions": sorted({*interface["extensions"], *printer.extensions}),
        }
        text = render(f"translate/{row.suffix}.glsl.j2", context, f"{entry.name}.glsl",
                      filters=FILTERS)
        bindings = {
            "stage": row.name, "entry": entry.name, "glsl_entry": glsl_entry,
            "constant_buffers": self.cbuffers,
            "textures": [entry for n, (t, r) in self.textures.items()
                         for entry in self._texture_bindings(n, t, r)],
            "samplers": [{"name": n, "register": r, "slot": int(r[1:])}
                         for n, r in self.samplers.items()],
            "combined_samplers": context["combined_samplers"],
            "images": self.images, "storage_buffers": self.buffers,
            "inputs": interface["inputs"], "outputs": interface["outputs"],
            "numthreads": interface.get("numthreads"),
            "input_primitive": interface.get("input_primitive"),
            "output_primitive": interface.get("output_primitive"),
            "maxvertexcount": interface.get("maxvertexcount"),
            "instance": interface.get("instance"),
            "control_points": interface.get("control_points"),
            "tessellation": interface.get("tessellation"),
            "extensions": context["extensions"],
        }
        return text, bindings

    def _member_stores(self, written: dict[str, dict[tuple[tuple[str, ...], str | None], str]]
                       ) -> dict[str, list[dict[str, Any]]]:
        """Per repacked buffer, the store helper of each field (or components of one) the
        printed code writes on its own (`nodes[i].depth = z`, `p[i].pos.xy = v`), printed
        beside the buffer's whole-element ones."""
        return {buffer: [{"name": helper, **packed_member_stores(
            self._packed_elements[buffer], path, swizzle, GlslPrinter.name(buffer),
            GlslPrinter.name, self._row_major)} for (path, swizzle), helper in paths.items()]
            for buffer, paths in written.items()}

    # ------------------------------------------------------------ resources

    def _collect(self, item: Item) -> None:
        if isinstance(item.decl, ast.BufferDecl) and self.resource_structs:
            for member in item.decl.members:
                self._no_resource_structs(item, member, f"cbuffer '{item.decl.name}' member")
        lowered = self.program.lowering.lowered(item)
        if lowered.layout is not None:
            layout = lowered.layout
            array = f"cb_{layout.name}"
            for member in layout.packed.members:
                self.members[member.name] = CBufferMember(array, member)
            slot = int(layout.register[1:])
            self.blocks.append({"name": f"{layout.name}_block", "array": array,
                                "binding": slot, "registers": layout.packed.registers})
            self.cbuffers.append({
                "name": layout.name, "register": layout.register, "slot": slot,
                "binding": slot, "size": layout.packed.size,
                "registers": layout.packed.registers,
                "members": [leaf for m in layout.packed.members for leaf in _leaves(m)]})
            return
        decl = item.decl
        if isinstance(decl, ast.VarDecl) and self.resource_structs:
            self._no_resource_structs(item, decl)
        if isinstance(decl, ast.VarDecl) and lowered.bindings:
            registers = {b.name: b.register for b in lowered.bindings}
            for declarator in decl.declarators:
                symbol = item.model.symbols.get(id(declarator))
                if isinstance(symbol, Symbol) and declarator.name in registers:
                    self._resource(declarator, symbol.type, registers[declarator.name])
            return
        if isinstance(decl, ast.TypedefDecl):
            self.typedefs.append(decl)
            return
        if isinstance(decl, ast.BufferDecl):
            raise GlslError(f"'{decl.kind} {decl.name}'", decl)
        if isinstance(decl, ast.VarDecl) and not {"static", "const", "groupshared"} & set(
                decl.modifiers):
            self._global_constants(item, decl)  # HLSL's $Globals cbuffer
            return
        if isinstance(decl, ast.StructDecl):
            self._struct_fields(decl)
        self.printed.append(decl)

    def _struct_fields(self, decl: ast.StructDecl) -> None:
        """GLSL structs hold no opaque types: a resource member is the global it is bound
        to (`codegen/glsl/resource_members.py`), an array of them or of such structs is
        refused; nor do they hold unsized arrays."""
        struct = self.model.structs.get(decl.name)
        for name, t in struct.fields if struct is not None else ():
            element = t.element if isinstance(t, T.ArrayType) else t
            if self.resource_structs:
                self._resource_member(decl, name, t, element)
            if isinstance(t, T.ArrayType) and t.size is None:
                raise GlslError(f"the unsized array member '{name}' of struct '{decl.name}'",
                                decl)

    def _resource_member(self, decl: ast.StructDecl, name: str, t: T.Type,
                         element: T.Type) -> None:
        """Textures and samplers are members (the globals they are bound to); arrays of
        them, other resources and member functions of such structs are refused by name."""
        if isinstance(t, T.ArrayType) and (is_resource(element) or holds_resources(element)):
            raise GlslError(f"the array member '{name}' of struct '{decl.name}' holding "
                            "resources", decl)
        if isinstance(element, T.ResourceType) and not element.kind.startswith("Texture"):
            raise GlslError(f"the member '{name}' of struct '{decl.name}' of type "
                            f"'{element}' (only textures and samplers are translated as "
                            "struct members; glslang cannot assign the others)", decl)
        if decl.methods and (is_resource(t) or holds_resources(t)):
            raise GlslError(f"the member functions of struct '{decl.name}', which has "
                            "resource members", decl)

    def _no_resource_structs(self, item: Item, decl: ast.VarDecl, what: str = "global") -> None:
        """A global (or cbuffer member) of a struct with resource members has no global to
        bind them to (glslang makes a variable of each; the members of a local or parameter
        are bound by its assignments and calls): refused by name."""
        for declarator in decl.declarators:
            symbol = item.model.symbols.get(id(declarator))
            if isinstance(symbol, Symbol) and holds_resources(symbol.type):
                element = symbol.type
                while isinstance(element, T.ArrayType):
                    element = element.element
                raise GlslError(f"the {what} '{declarator.name}' of struct '{element}' with "
                                "resource members", declarator)

    def _global_constants(self, item: Item, decl: ast.VarDecl) -> None:
        for declarator in decl.declarators:
            symbol = item.model.symbols.get(id(declarator))
            if not isinstance(symbol, Symbol):
                raise GlslError(f"untyped global '{declarator.name}'", declarator)
            self.globals.append((declarator.name, symbol.type, "row_major" in decl.modifiers))

    def _globals_block(self) -> None:
        """Globals that are neither static nor const are constants D3D puts in a `$Globals`
        cbuffer (packed like one); here a register block at the first free b slot."""
        if not self.globals:
            return
        try:
            packed = pack_cbuffer(self.globals)
        except ValueError as error:
            raise GlslError(f"the global constants: {error}") from None
        taken = {cb["slot"] for cb in self.cbuffers}
        slot = next(i for i in range(len(taken) + 1) if i not in taken)
        array = "cb_Globals"
        for member in packed.members:
            self.members[member.name] = CBufferMember(array, member)
        self.blocks.append({"name": "Globals_block", "array": array, "binding": slot,
                            "registers": packed.registers})
        self.cbuffers.append({
            "name": "$Globals", "register": f"b{slot}", "slot": slot, "binding": slot,
            "size": packed.size, "registers": packed.registers,
            "members": [leaf for m in packed.members for leaf in _leaves(m)]})

    def _separate_block_bindings(self) -> None:
        """A binding of its own for each cbuffer: two at one register of different spaces
        (`register(b0, space1)`) would share a GL binding point, since OpenGL has no
        descriptor sets. Each later one moves to the first binding no cbuffer has."""
        slots = {cbuffer["slot"] for cbuffer in self.cbuffers}
        taken: set[int] = set()
        for block, cbuffer in zip(self.blocks, self.cbuffers, strict=True):
            if cbuffer["binding"] in taken:
                free = next(b for b in range(len(slots) + len(taken) + 1)
                            if b not in taken and b not in slots)
                block["binding"] = cbuffer["binding"] = free
            taken.add(cbuffer["binding"])

    def _resource(self, declarator: ast.Declarator, t: T.Type, register: str) -> None:
        name = declarator.name
        if isinstance(t, T.ArrayType):
            t = self._texture_array(declarator, t)
        if isinstance(t, T.SamplerType):
            self.samplers[name] = register
            return
        assert isinstance(t, T.ResourceType)
        if t.kind in IMAGE_DIMENSIONS:
            self.images.append(image_declaration(name, t, register, declarator))
            self.resources[name] = PlainResource(name, "image", t)
            return
        if t.kind in BUFFER_KINDS or t.kind in BYTE_KINDS:
            element = T.UINT if t.kind in BYTE_KINDS else _buffer_element(t, declarator)
            kind = "bytes" if t.kind in BYTE_KINDS else "buffer"
            if any(degenerate(part) for part in _parts(element)):
                raise GlslError(f"'{t} {name}': a one-row or one-column matrix in a buffer "
                                "element", declarator)
            try:
                check_element(element)
            except LayoutMismatch as error:
                try:  # std430 cannot hold D3D's layout: words at D3D's offsets
                    packed_words(element)
                except LayoutMismatch as reason:
                    raise GlslError(f"'{t} {name}': {error}, and its elements cannot be "
                                    f"repacked as words: {reason}", declarator) from None
                kind = "packed"
                if isinstance(element, T.MatrixType | T.StructType) and self._pack_pragma():
                    raise GlslError(f"'{t} {name}': {error}, and '#pragma pack_matrix' "
                                    "leaves the order of its matrices unknown here",
                                    declarator) from None
            self.resources[name] = PlainResource(name, kind, t)
            buffer = {"name": name, "block": f"{name}_buffer", "element": glsl_type(element),
                      "hlsl_type": str(t), "stride": structured_size(element),
                      "register": register,
                      "readonly": not t.kind.startswith(("RW", "Append", "Consume"))}
            if kind == "packed":
                words = GlslPrinter.name(name)
                buffer["packed"] = {
                    "words": structured_size(element) // 4,
                    "load": packed_load(element, words, 0, GlslPrinter.name, self._row_major),
                    "stores": packed_stores(element, words, 0, "value", GlslPrinter.name,
                                            self._row_major)}
                self._packed_elements[name] = element
                with contextlib.suppress(LayoutMismatch):  # (then the oracle cannot read it)
                    stride, words = std430_words(element)
                    buffer["std430"] = {"stride": stride, "words": words}
            self.buffers.append(buffer)
            if t.kind.startswith(("Append", "Consume")) or name in self._counted():
                self.buffers.append({  # the hidden counter, named as glslang names it
                    "name": f"{name}_count", "block": f"{name}_count_buffer",
                    "element": "uint", "hlsl_type": "uint", "stride": 4,
                    "register": register, "readonly": False, "counter_of": name,
                    "counter": f"{GlslPrinter.name(name)}_counter"})
            return
        try:
            sampler_type(t)
        except GlslError:
            raise GlslError(f"'{t} {name}'", declarator) from None
        self.textures[name] = (t, register)

    def _texture_array(self, declarator: ast.Declarator, t: T.ArrayType) -> T.ResourceType:
        """A sized one-dimensional array of sampled textures: its element type (each pair
        with a sampler is a GLSL array of combined samplers, which GLSL 4.50 indexes with
        dynamically uniform expressions, as D3D does without NonUniformResourceIndex)."""
        name = declarator.name
        element = t.element
        if t.size is None:
            raise GlslError(f"the unbounded resource array '{name}' (GLSL's arrays of "
                            "samplers, images and buffers have a size)", declarator)
        if not (isinstance(element, T.ResourceType) and element.kind.startswith("Texture")):
            raise GlslError(f"the resource array '{name}' (only arrays of sampled "
                            "textures are translated)", declarator)
        self.texture_arrays[name] = t.size
        return element

    def _texture_bindings(self, name: str, t: T.ResourceType, register: str
                          ) -> list[dict[str, Any]]:
        """A texture's bindings entry; an array's one per element (`t[1]`), at consecutive
        slots, as D3D binds them."""
        slot = int(register[1:])
        if name not in self.texture_arrays:
            return [{"name": name, "type": str(t), "register": register, "slot": slot}]
        return [{"name": f"{name}[{i}]", "array": name, "index": i, "type": str(t),
                 "register": f"{register[0]}{slot + i}", "slot": slot + i}
                for i in range(self.texture_arrays[name])]

    def _counted(self) -> set[str]:
        """Buffers whose counter the program uses (IncrementCounter, DecrementCounter)."""
        if self.counted is None:
            self.counted = set()
            for item in self.program.items:
                for node in ast.walk(item.decl):
                    if isinstance(node, ast.MethodCall) and node.method in COUNTER_METHODS \
                            and isinstance(node.object, ast.Identifier):
                        name = node.object.name  # a buffer parameter: the globals passed
                        passed = self.specializations.globals_for(item.decl, name) if \
                            isinstance(item.decl, ast.FunctionDecl) else set()
                        self.counted |= passed or {name}
        return self.counted

    def _pack_pragma(self) -> bool:
        return any(isinstance(d, ast.Pragma) and "pack_matrix" in d.text
                   for d in self.program.checked.unit.decls)

    def _row_major(self, struct: str, field_name: str) -> bool:
        """Whether a struct's matrix field is declared row_major (HLSL's default: column)."""
        item = self.program.index.types.get(struct)
        if item is None or not isinstance(item.decl, ast.StructDecl):
            return False
        return any("row_major" in member.modifiers for member in item.decl.fields
                   if any(d.name == field_name for d in member.declarators))

    def _number_buffers(self) -> None:
        self.buffers.sort(key=lambda b: (b["register"][0] != "t", int(b["register"][1:]),
                                         "counter_of" in b))
        for binding, buffer in enumerate(self.buffers):
            buffer["binding"] = binding

    def _combined(self, texture: str, sampler: str | None, shadow: bool = False) -> str:
        if texture not in self.textures:
            raise GlslError(f"'{texture}' is not a texture")
        t = self.textures[texture][0]
        name = f"{texture}_{sampler or 'texel'}"
        kind = sampler_type(t) + ("Shadow" if shadow else "")
        if shadow and kind.startswith(("isampler", "usampler")):
            raise GlslError(f"a comparison with the integer texture '{texture}' (GLSL's "
                            "shadow samplers are float)")
        existing = self.pairs.get(name)
        if existing is not None and existing["type"] != kind:
            raise GlslError(f"'{texture}' sampled with '{sampler}' both as a shadow and a "
                            "plain texture")
        pair = self.pairs.setdefault(name, {"name": name, "texture": texture,
                                            "sampler": sampler, "type": kind,
                                            "shadow": shadow})
        if texture in self.texture_arrays:
            pair["count"] = self.texture_arrays[texture]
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
        self.emits: list[dict[str, Any]] = []
        self.vulkan_locations: dict[int, int] = {}
        self.point_sizes: set[int] = set()  # outputs marked [[vk::builtin("PointSize")]]
        self.split_offset = 0  # the element of a split array field being declared
        self.extensions: set[str] = set()
        self.distances: dict[str, dict[tuple[str, int], int]] = {"in": {}, "out": {}}
        self.depth_layout: dict[str, str] = {}  # the conservative depth layout, if any
        # id(struct type) -> (the type, its fields as `_fields` gives them)
        self.fields: dict[int, tuple[T.StructType, list[tuple[str, T.Type, str | None,
                                                             list[str], ast.Node]]]] = {}

    def build(self) -> dict[str, Any]:
        entry = self.program.entry
        model = self.program.checked.model
        args = []
        layout: dict[str, Any] = {}
        self._distance_layout()
        for param in entry.params:
            symbol = model.symbols.get(id(param))
            if not isinstance(symbol, Symbol):
                raise GlslError(f"untyped parameter '{param.name}'", param)
            self._vulkan_location(param.attributes, param)
            name = f"p_{param.name}"
            if isinstance(symbol.type, T.ResourceType) and symbol.type.kind in _STREAMS:
                self._stream(param, symbol.type, layout)
                continue
            if isinstance(symbol.type, T.ResourceType) and symbol.type.kind in PATCH_KINDS:
                self.locals.append(self._patch(param, symbol.type, name))
                args.append(name)
                continue
            primitive = [m for m in param.modifiers if m in _PRIMITIVES]
            if self.stage == "geometry" and primitive:
                if not isinstance(symbol.type, T.ArrayType) or not symbol.type.size:
                    raise GlslError(f"the geometry input '{param.name}' is not a sized array",
                                    param)
                layout["input_primitive"] = _PRIMITIVES[primitive[0]]
                element = symbol.type.element
                reads = []
                for index in range(symbol.type.size):
                    reads += self._inputs(element, f"[{index}]", _semantic(param.qualifiers),
                                          param.modifiers, param, index)
                inner = _local_type(element)
                self.locals.append({"type": inner["type"], "name": name,
                                    "dims": f"[{symbol.type.size}]{inner['dims']}",
                                    "reads": reads})
                args.append(name)
                continue
            is_out = "out" in param.modifiers or "inout" in param.modifiers
            if "inout" in param.modifiers:
                raise GlslError(f"the inout entry parameter '{param.name}'", param)
            local = {**_local_type(symbol.type), "name": name, "reads": []}
            self.locals.append(local)
            if is_out:
                self._outputs(symbol.type, name, "", _semantic(param.qualifiers), param)
            else:
                local["reads"] = self._unread_or_inputs(entry, param, symbol.type)
            args.append(name)
        result = None
        result_type = getattr(model.symbols.get(id(entry)), "result", None)
        if result_type is not None and not isinstance(result_type, T.VoidType):
            result = {"type": glsl_type(result_type), "name": "result"}
            self._outputs(result_type, "result", "", _semantic(entry.qualifiers), entry)
        if self.stage == "hull":
            layout.update(self._patch_constants())
        self._number_patch_inputs()
        if self.stage == "geometry" and "input_primitive" not in layout:
            raise GlslError("a geometry shader without a point/line/triangle input array",
                            entry)
        if self.stage == "geometry" and "output_primitive" not in layout:
            raise GlslError("a geometry shader without an output stream", entry)
        return {"inputs": self.inputs, "outputs": self.outputs, "locals": self.locals,
                "call": {"function": self.glsl_entry, "args": args, "result": result},
                "writes": self.writes, "emits": self.emits,
                "extensions": sorted(self.extensions), **layout, **self._attributes(),
                **self.depth_layout}

    def _patch(self, param: ast.Param, t: T.ResourceType, name: str) -> dict[str, Any]:
        """An InputPatch / OutputPatch parameter: an array local filled per control point
        (a hull shader's OutputPatch from its own outputs)."""
        if t.element is None or not t.samples:
            raise GlslError(f"the patch '{param.name}' without a type and size", param)
        reads = []
        for index in range(t.samples):
            if self.stage == "hull" and t.kind == "OutputPatch":
                reads += self._own_outputs(t.element, f"[{index}]", index, param)
            else:
                reads += self._inputs(t.element, f"[{index}]", None, [], param, index)
        return {"type": glsl_type(t.element), "name": name, "dims": f"[{t.samples}]",
                "reads": reads}

    def _own_outputs(self, t: T.Type, path: str, index: int,
                     node: ast.Node) -> list[dict[str, str]]:
        if not isinstance(t, T.StructType):
            raise GlslError("an OutputPatch of a type that is not a struct", node)
        reads = []
        for name, _, semantic, _, field_node in self._fields(t, node):
            if semantic is None:
                raise GlslError("an OutputPatch field without a semantic", field_node)
            value = f"gl_out[{index}].gl_Position" if semantic.upper() == "SV_POSITION" \
                else f"out_{semantic}[{index}]"
            reads.append({"path": f"{path}.{self.printer.name(name)}", "value": value})
        return reads

    def _patch_constants(self) -> dict[str, Any]:
        """The hull's patch-constant function: called by invocation 0 after a barrier, its
        result written to the tessellation levels and `patch out` variables."""
        entry = self.program.entry
        function_name = _string_attribute(entry, "patchconstantfunc")
        function = next(i.decl for i in self.program.index.named(function_name or "")
                        if i.is_function)
        model = self.program.checked.model
        locals_, writes = self.locals, self.writes
        self.locals, self.writes = [], []
        args = []
        for param in function.params:
            symbol = model.symbols.get(id(param))
            if not isinstance(symbol, Symbol):
                raise GlslError(f"untyped parameter '{param.name}'", param)
            name = f"pc_{param.name}"
            if isinstance(symbol.type, T.ResourceType) and symbol.type.kind in PATCH_KINDS:
                self.locals.append(self._patch(param, symbol.type, name))
            elif "out" in param.modifiers:  # an output of the patch-constant phase
                self.locals.append({**_local_type(symbol.type), "name": name, "reads": []})
                self._patch_output(symbol.type, name, _semantic(param.qualifiers), param)
            else:
                self.locals.append({**_local_type(symbol.type), "name": name,
                                    "reads": self._unread_or_inputs(function, param,
                                                                    symbol.type)})
            args.append(name)
        result_type = getattr(model.symbols.get(id(function)), "result", None)
        if isinstance(result_type, T.StructType):
            for name, field_type, semantic, _, field_node in self._fields(result_type,
                                                                          function):
                self._patch_output(field_type, f"constants.{self.printer.name(name)}",
                                   semantic, field_node)
        elif not isinstance(result_type, T.VoidType):
            raise GlslError("a patch-constant function that returns neither a struct nor "
                            "void", function)
        found = {"patch_locals": self.locals, "patch_writes": self.writes,
                 "patch_call": {"function": self.printer.name(function.name), "args": args,
                                "type": glsl_type(result_type)}}
        self.locals, self.writes = locals_, writes
        points = [a for a in entry.attributes if a.name.lower() == "outputcontrolpoints"]
        if not points or not points[0].args:
            raise GlslError("a hull shader without [outputcontrolpoints]", entry)
        found["control_points"] = _constant(points[0].args[0], self.program.checked, points[0])
        return found

    def _patch_output(self, t: T.Type, value: str, semantic: str | None,
                      node: ast.Node) -> None:
        upper = (semantic or "").upper()
        if upper in ("SV_TESSFACTOR", "SV_INSIDETESSFACTOR"):
            levels = "gl_TessLevelOuter" if upper == "SV_TESSFACTOR" else "gl_TessLevelInner"
            size = t.size if isinstance(t, T.ArrayType) else \
                t.size if isinstance(t, T.VectorType) else 1
            if size == 1 and not isinstance(t, T.ArrayType):
                self.writes.append({"target": f"{levels}[0]", "value": value})
            for index in range(size if size > 1 or isinstance(t, T.ArrayType) else 0):
                self.writes.append({"target": f"{levels}[{index}]",
                                    "value": f"{value}[{index}]"})
            return
        if semantic is None or upper.startswith("SV_"):
            raise GlslError(f"the patch constant '{semantic}'", node)
        variable = f"patch_{semantic}"
        variable = self._variable(self.outputs, variable, semantic, t, node, "patch")
        self.writes.append({"target": variable, "value": value})

    def _number_patch_inputs(self) -> None:
        """A domain shader's `patch in` variables follow its per-vertex inputs (glslang's
        numbering, matched by the hull shader's outputs)."""
        if self.stage != "domain" or self.vulkan_locations:
            return
        per_vertex = [v for v in self.inputs if v["interpolation"] != "patch"]
        patch = [v for v in self.inputs if v["interpolation"] == "patch"]
        location = 0
        for v in per_vertex + patch:
            v["location"] = location
            location += v["slots"]

    def _stream(self, param: ast.Param, t: T.ResourceType, layout: dict[str, Any]) -> None:
        """A geometry shader's output stream: its vertex's outputs, written by an emit
        function the template declares, which `Append` calls."""
        if self.stage != "geometry":
            raise GlslError(f"a stream parameter in a {self.stage} shader", param)
        if self.emits:
            raise GlslError("a geometry shader with more than one stream", param)
        if t.element is None:
            raise GlslError("a stream without a vertex type", param)
        layout["output_primitive"] = _STREAMS[t.kind]
        function = f"shadergen_emit_{param.name}"
        self.printer.stream = function
        writes, self.writes = self.writes, []
        self._outputs(t.element, "vertex", "", None, param)
        self.emits.append({"function": function, "type": glsl_type(t.element),
                           "writes": self.writes})
        self.writes = writes

    def _fields(self, t: T.StructType, node: ast.Node) -> list[tuple[str, T.Type, str | None,
                                                                     list[str], ast.Node]]:
        """(name, type, semantic, modifiers, declarator) of each field of `t`, worked out
        once per struct (the distance layout, inputs and outputs each ask)."""
        found = self.fields.get(id(t))  # by identity: hashing a struct type hashes its fields
        if found is None or found[0] is not t:
            found = self.fields[id(t)] = (t, self._declared_fields(t, node))
        return found[1]

    def _declared_fields(self, t: T.StructType, node: ast.Node
                         ) -> list[tuple[str, T.Type, str | None, list[str], ast.Node]]:
        item = self.program.index.types.get(t.name)
        if item is None or not isinstance(item.decl, ast.StructDecl):
            raise GlslError(f"struct '{t.name}' is not declared here", node)
        fields = []
        types = dict(t.fields)
        for member in item.decl.fields:
            for declarator in member.declarators:
                fields.append((declarator.name, types[declarator.name],
                               _semantic(declarator.qualifiers), member.modifiers, declarator))
                self._vulkan_location(member.attributes, declarator)
        return fields

    def _vulkan_location(self, attributes: list[ast.Attribute], node: ast.Node) -> None:
        """`[[vk::location(n)]]` on a field or parameter places its variable at n (as
        glslang does); others are numbered in declaration order.  `[[vk::builtin(
        "PointSize")]]` makes it gl_PointSize."""
        for attribute in attributes:
            if attribute.name == "vk::location" and attribute.args:
                self.vulkan_locations[id(node)] = _constant(attribute.args[0],
                                                            self.program.checked, attribute)
            if attribute.name == "vk::builtin" and attribute.args and isinstance(
                    attribute.args[0], ast.Literal) and attribute.args[0].text == '"PointSize"':
                self.point_sizes.add(id(node))

    def _location(self, node: ast.Node, default: int) -> int:
        if id(node) in self.vulkan_locations:
            return self.vulkan_locations[id(node)] + self.split_offset
        return default

    def _variable(self, into: list[dict[str, Any]], name: str, semantic: str, t: T.Type,
                  node: ast.Node, interpolation: str, array: str = "",
                  location: int | None = None) -> str:
        """Declare an interface variable after those `into` holds and return its name
        (`_2`, ... when a semantic repeats): an array-typed one is a GLSL array taking a
        location per element, a matrix one per HLSL row (glslang's numbering)."""
        taken = {v["name"] for v in into}
        if name in taken:
            name = next(f"{name}_{n}" for n in range(2, len(taken) + 3)
                        if f"{name}_{n}" not in taken)
        element, dims = t, ""
        while isinstance(element, T.ArrayType):
            dims += f"[{element.size}]"
            element = element.element
        following = max((v["location"] + v["slots"] for v in into), default=0)
        at = location if location is not None else self._location(node, following)
        _no_overlap(into, semantic, at, _slots(t), node)
        into.append({"name": name, "semantic": semantic, "type": glsl_type(element),
                     "hlsl_type": str(t), "interpolation": interpolation, "location": at,
                     "slots": _slots(t), "array": array + dims})
        return name

    def _inputs(self, t: T.Type, path: str, semantic: str | None, modifiers: list[str],
                node: ast.Node, vertex: int | None = None) -> list[dict[str, str]]:
        """Reads filling the parameter (at `path`); `vertex`: element of a geometry
        shader's input array, whose inputs are arrays."""
        if isinstance(t, T.StructType) and semantic is None:
            reads = []
            for name, field_type, field_semantic, field_modifiers, field_node in \
                    self._fields(t, node):
                reads += self._inputs(field_type, f"{path}.{self.printer.name(name)}",
                                      field_semantic, field_modifiers, field_node, vertex)
            return reads
        if semantic is None:
            semantic = self._unnamed(node, "input")
        _whole_struct(t, semantic, node)
        split = _split_array(t, path, semantic)
        if split and not (self.stage == "domain" and vertex is None):
            reads = []
            for index, (element, element_path, element_semantic) in enumerate(split):
                self.split_offset = index * _slots(element)  # after a [[vk::location]]
                reads += self._inputs(element, element_path, element_semantic, modifiers,
                                      node, vertex)
            self.split_offset = 0
            return reads
        if self.stage == "domain" and vertex is None:
            found = self._domain_input(t, semantic, node)
            if found is not None:
                return [{"path": path, "value": found}]
        distance = self._distance_read(t, semantic, vertex)
        if distance is not None:
            return [{"path": path, "value": distance}]
        builtin = _INPUT_BUILTINS.get(self.stage, {}).get(semantic.upper())
        if vertex is not None:
            builtin = _VERTEX_ARRAY_BUILTINS.get(semantic.upper())
            if builtin is not None:
                builtin = (f"gl_in[{vertex}].{builtin[0]}", builtin[1])
        if builtin is not None:
            return [{"path": path, "value": _converted(builtin[0], builtin[1], t)}]
        if vertex is not None:
            variable = f"in_{semantic}"
            if all(v["name"] != variable for v in self.inputs):
                variable = self._variable(self.inputs, variable, semantic, t, node, "",
                                          array="[]")
            return [{"path": path, "value": f"{variable}[{vertex}]"}]
        if semantic.upper().startswith("SV_") and self.stage != "vertex":
            # a vertex shader's inputs are all attributes, whatever their semantic
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader input",
                            node)
        if self.stage == "compute":
            raise GlslError(f"the compute shader input '{semantic}' (not a system value)", node)
        variable = f"in_{semantic}"
        interpolation = _interpolation(modifiers, t) if self.stage == "pixel" else ""
        variable = self._variable(self.inputs, variable, semantic, t, node, interpolation)
        return [{"path": path, "value": variable}]

    def _distance_layout(self) -> None:
        """Where each clip and cull distance semantic starts in its GLSL array, per
        direction: the sizes of the lower semantic indices summed (as glslang packs them)."""
        entry = self.program.entry
        model = self.program.checked.model
        sizes: dict[str, dict[tuple[str, int], int]] = {"in": {}, "out": {}}

        def walk(t: T.Type, semantic: str | None, node: ast.Node, way: str) -> None:
            if isinstance(t, T.StructType) and semantic is None:
                for _, field_type, field_semantic, _, field_node in self._fields(t, node):
                    walk(field_type, field_semantic, field_node, way)
                return
            match = _DISTANCE.fullmatch(semantic or "")
            if match is not None:
                key = (match.group(1).upper(), int(match.group(2) or 0))
                sizes[way][key] = max(sizes[way].get(key, 0), _distance_size(t))

        for param in entry.params:
            t = getattr(model.symbols.get(id(param)), "type", None)
            if isinstance(t, T.ResourceType) and t.element is not None:
                way = "out" if t.kind in _STREAMS or (
                    self.stage == "hull" and t.kind == "OutputPatch") else "in"
                walk(t.element, None, param, way)
            elif isinstance(t, T.ArrayType) and self.stage == "geometry" and \
                    any(m in _PRIMITIVES for m in param.modifiers):
                walk(t.element, _semantic(param.qualifiers), param, "in")
            elif t is not None:
                way = "out" if "out" in param.modifiers or "inout" in param.modifiers else "in"
                walk(t, _semantic(param.qualifiers), param, way)
        result = getattr(model.symbols.get(id(entry)), "result", None)
        if result is not None:
            walk(result, _semantic(entry.qualifiers), entry, "out")
        self.distances = {way: {key: sum(size for (kind, index), size in found.items()
                                         if kind == key[0] and index < key[1])
                                for key in found} for way, found in sizes.items()}

    def _distance_read(self, t: T.Type, semantic: str, vertex: int | None) -> str | None:
        """The value of a clip/cull distance input from its built-in array."""
        match = _DISTANCE.fullmatch(semantic)
        if match is None:
            return None
        key = (match.group(1).upper(), int(match.group(2) or 0))
        if self.stage not in ("pixel", "geometry", "hull", "domain") or \
                key not in self.distances["in"]:
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader input")
        base = f"gl_{match.group(1).capitalize()}Distance"
        if vertex is not None:
            base = f"gl_in[{vertex}].{base}"
        offset = self.distances["in"][key]
        items = [f"{base}[{offset + i}]" for i in range(_distance_size(t))]
        return _distance_value(t, items)

    def _distance_writes(self, t: T.Type, source: str, semantic: str) -> bool:
        """Write a clip/cull distance output into its built-in array; False if it is none."""
        match = _DISTANCE.fullmatch(semantic)
        if match is None:
            return False
        key = (match.group(1).upper(), int(match.group(2) or 0))
        if self.stage not in ("vertex", "geometry", "hull", "domain"):
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader output")
        base = f"gl_{match.group(1).capitalize()}Distance"
        if self.stage == "hull":
            base = f"gl_out[gl_InvocationID].{base}"
        offset = self.distances["out"][key]
        for i, part in enumerate(_distance_parts(t, source)):
            self.writes.append({"target": f"{base}[{offset + i}]",
                                "value": _converted(part, T.scalar_of(t) or T.FLOAT,
                                                    T.FLOAT)})
        return True

    def _unread_or_inputs(self, function: ast.FunctionDecl, param: ast.Param,
                          t: T.Type) -> list[dict[str, str]]:
        """The reads filling an input parameter; a parameter the function never reads needs
        none, so one GLSL has no input for (glslang's tests declare such) is no error."""
        inputs, outputs, extensions = list(self.inputs), list(self.outputs), set(self.extensions)
        try:
            return self._inputs(t, "", _semantic(param.qualifiers), param.modifiers, param)
        except GlslError:
            if any(isinstance(node, ast.Identifier) and node.name == param.name
                   for node in ast.walk(function.body)):
                raise
            self.inputs, self.outputs, self.extensions = inputs, outputs, extensions
            return []

    def _unnamed(self, node: ast.Node, direction: str) -> str:
        """An entry input or output without a semantic: glslang gives it the next location
        like any other, so here it is named after its parameter or field (the result:
        glslang's `entryPointOutput`).  (D3D's compilers
        refuse these; in a compute shader nothing could supply one.)"""
        name = "entryPointOutput" if node is self.program.entry else getattr(node, "name", None)
        if self.stage == "compute" or not isinstance(name, str):
            raise GlslError(f"an entry {direction} without a semantic", node)
        return name

    def _domain_input(self, t: T.Type, semantic: str, node: ast.Node) -> str | None:
        """A domain shader's patch constant: tessellation levels or a `patch in`."""
        upper = semantic.upper()
        if upper in ("SV_TESSFACTOR", "SV_INSIDETESSFACTOR"):
            levels = "gl_TessLevelOuter" if upper == "SV_TESSFACTOR" else "gl_TessLevelInner"
            if isinstance(t, T.ArrayType):
                items = ", ".join(f"{levels}[{i}]" for i in range(t.size or 0))
                return f"float[{t.size}]({items})"
            if isinstance(t, T.VectorType):
                items = ", ".join(f"{levels}[{i}]" for i in range(t.size))
                return f"vec{t.size}({items})"
            return f"{levels}[0]"
        if upper.startswith("SV_"):
            return None
        variable = f"patch_{semantic}"
        variable = self._variable(self.inputs, variable, semantic, t, node, "patch")
        return variable

    def _outputs(self, t: T.Type, value: str, path: str, semantic: str | None,
                 node: ast.Node, modifiers: Sequence[str] = ()) -> None:
        if isinstance(t, T.StructType) and semantic is None:  # nested structs too
            for name, field_type, field_semantic, field_modifiers, field_node in \
                    self._fields(t, node):
                self._outputs(field_type, value, f"{path}.{self.printer.name(name)}",
                              field_semantic, field_node, field_modifiers)
            return
        self._output_field(t, value, path, semantic, list(modifiers), node)

    def _output_field(self, t: T.Type, value: str, path: str, semantic: str | None,
                      modifiers: list[str], node: ast.Node) -> None:
        unnamed = semantic is None  # a pixel shader's too: glslang's next location
        if semantic is None:
            semantic = self._unnamed(node, "output")
        _whole_struct(t, semantic, node)
        split = _split_array(t, path, semantic)
        if split:
            for index, (element, element_path, element_semantic) in enumerate(split):
                self.split_offset = index * _slots(element)
                self._output_field(element, value, element_path, element_semantic, modifiers,
                                   node)
            self.split_offset = 0
            return
        upper = semantic.upper()
        builtin = _OUTPUT_BUILTINS.get(self.stage, {}).get(upper)
        if id(node) in self.point_sizes and self.stage in ("vertex", "domain", "geometry"):
            builtin = _POINT_SIZE
        source = value + path
        if self._distance_writes(t, source, semantic):
            return
        if self.stage == "hull":
            if upper == "SV_POSITION":
                self.writes.append({"target": "gl_out[gl_InvocationID].gl_Position",
                                    "value": source})
                return
            if upper.startswith("SV_"):
                raise GlslError(f"the system value '{semantic}' as a hull shader output", node)
            variable = f"out_{semantic}"
            variable = self._variable(self.outputs, variable, semantic, t, node, "",
                                      array="[]")
            self.writes.append({"target": f"{variable}[gl_InvocationID]", "value": source})
            return
        if builtin is not None and upper in _LAYER and self.stage != "geometry":
            self.extensions.add(_LAYER_EXTENSION)
        if builtin is not None and upper in _DEPTH_LAYOUTS and self.stage == "pixel":
            self.depth_layout["depth_layout"] = _DEPTH_LAYOUTS[upper]
        if builtin is not None:
            self.writes.append({"target": builtin[0],
                                "value": _converted(source, glsl_type(t), _parse(builtin[1]))})
            return
        legacy = re.fullmatch(r"COLOR(\d?)", upper)  # D3D9's pixel outputs, as fxc reads them
        if self.stage == "pixel" and (upper.startswith("SV_TARGET") or legacy):
            if T.scalar_of(t) is not None and T.scalar_of(t).name == "double":
                raise GlslError(f"the double output '{semantic}' of a pixel shader (a render "
                                "target holds float, int or uint values)", node)
            index = int(legacy.group(1) or 0) if legacy else int(upper[len("SV_TARGET"):] or 0)
            variable = f"out_Target{index}"
            variable = self._variable(self.outputs, variable, semantic, t, node, "", location=index)
            self.writes.append({"target": variable, "value": source})
            return
        system_value = upper.startswith("SV_") and upper not in _PASSED_ON and \
            not upper.startswith("SV_TARGET")  # SV_Target<n>: an ordinary output here
        ordinary = self.stage in ("vertex", "geometry", "domain") or (
            unnamed and self.stage == "pixel")  # a pixel output without a semantic
        if system_value or not ordinary:
            raise GlslError(f"the system value '{semantic}' as a {self.stage} shader output",
                            node)
        variable = f"out_{semantic}"
        variable = self._variable(self.outputs, variable, semantic, t, node,
                                  _interpolation(modifiers, t))
        self.writes.append({"target": variable, "value": source})

    def _domain_layout(self) -> dict[str, Any]:
        """`layout(<domain>, <spacing>, <winding>) in;`: the domain from the entry, spacing and
        winding from the file's hull shader (GLSL declares them in the evaluation stage)."""
        entry = self.program.entry
        domain = _string_attribute(entry, "domain")
        if domain not in _DOMAINS:
            raise GlslError(f"a domain shader with [domain(\"{domain}\")]", entry)
        parts = [_DOMAINS[domain]]
        hull = _hull_of(self.program)
        if hull is not None:
            partitioning = _string_attribute(hull, "partitioning")
            topology = _string_attribute(hull, "outputtopology")
            if partitioning is not None:
                if partitioning not in _SPACING:
                    raise GlslError(f"[partitioning(\"{partitioning}\")]", hull)
                parts.append(_SPACING[partitioning])
            if topology is not None:
                if topology not in _WINDING:
                    raise GlslError(f"[outputtopology(\"{topology}\")]", hull)
                parts.append(_WINDING[topology])
        return {"tessellation": ", ".join(p for p in parts if p)}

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
            elif attribute.name.lower() in ("maxvertexcount", "instance"):
                values = [_constant(a, self.program.checked, attribute)
                          for a in attribute.args or []]
                if len(values) != 1:
                    raise GlslError(f"[{attribute.name}] without one count", attribute)
                found[attribute.name.lower()] = values[0]
        if self.stage == "domain":
            found.update(self._domain_layout())
        if self.stage == "geometry" and "maxvertexcount" not in found:
            raise GlslError("a geometry shader without [maxvertexcount]", entry)
        if self.stage == "compute" and "numthreads" not in found:
            raise GlslError("a compute shader without [numthreads]", entry)
        return found


def _parts(t: T.Type) -> list[T.Type]:
    """`t` and every type inside it (array elements, struct fields)."""
    if isinstance(t, T.ArrayType):
        return [t, *_parts(t.element)]
    if isinstance(t, T.StructType):
        return [t, *(p for _, f in t.fields for p in _parts(f))]
    return [t]


def _whole_struct(t: T.Type, semantic: str, node: ast.Node) -> None:
    """A semantic on a struct-typed input or output (glslang places the struct at one
    location and its fields after it, ignoring their own semantics; GLSL has no struct
    inputs of a vertex shader nor outputs of a pixel shader): refused by name."""
    while isinstance(t, T.ArrayType):
        t = t.element
    if isinstance(t, T.StructType):
        raise GlslError(f"the semantic '{semantic}' on a whole struct ('{t.name}')", node)


def _split_array(t: T.Type, path: str, semantic: str) -> list[tuple[T.Type, str, str]]:
    """An array-typed struct field is one variable per element, as glslang splits it (so
    that stages link with glslang's): (element type, its path, its semantic), the semantic
    index counting on from the field's (D3D's `TEXCOORD1` array: TEXCOORD1, TEXCOORD2, ...).
    Parameters keep their arrays (glslang does too)."""
    if not isinstance(t, T.ArrayType) or "." not in path or semantic.upper().startswith("SV_"):
        return []
    match = re.fullmatch(r"(.*?)(\d*)", semantic)
    assert match is not None
    base, first = match.group(1), int(match.group(2) or 0)
    return [(t.element, f"{path}[{i}]", f"{base}{first + i}") for i in range(t.size or 0)]


def _distance_size(t: T.Type) -> int:
    """How many distances a clip/cull semantic's value holds."""
    if isinstance(t, T.ArrayType):
        return (t.size or 1) * _distance_size(t.element)
    return t.size if isinstance(t, T.VectorType) else 1


def _distance_value(t: T.Type, items: list[str]) -> str:
    """A value of type `t` made of the float distances `items` (in order)."""
    if isinstance(t, T.ArrayType):
        step = _distance_size(t.element)
        parts = [_distance_value(t.element, items[i * step:(i + 1) * step])
                 for i in range(t.size or 0)]
        return f"{_local_type(t)['type']}{_local_type(t)['dims']}({', '.join(parts)})"
    if isinstance(t, T.VectorType) and t.size > 1:
        return _converted(f"vec{t.size}({', '.join(items)})", T.VectorType(T.FLOAT, t.size), t)
    return _converted(items[0], T.FLOAT, t)


def _distance_parts(t: T.Type, value: str) -> list[str]:
    """The float components of a distance value, in order."""
    if isinstance(t, T.ArrayType):
        return [part for i in range(t.size or 0)
                for part in _distance_parts(t.element, f"{value}[{i}]")]
    if isinstance(t, T.VectorType) and t.size > 1:
        return [f"{value}.{'xyzw'[i]}" for i in range(t.size)]
    return [value]


def _local_type(t: T.Type) -> dict[str, str]:
    """A local of `main()` holding a parameter: its GLSL type and array dimensions."""
    dims = ""
    while isinstance(t, T.ArrayType):
        dims += f"[{t.size}]"
        t = t.element
    return {"type": glsl_type(t), "dims": dims}


def _slots(t: T.Type) -> int:
    """How many locations an interface variable of type `t` takes: a vector of three or
    four doubles takes two (GLSL's rule, and glslang's numbering of HLSL's)."""
    if isinstance(t, T.ArrayType):
        return (t.size or 1) * _slots(t.element)
    if degenerate(t):
        raise GlslError(f"a stage input or output of type '{t}'")
    scalar = T.scalar_of(t)
    wide = scalar is not None and scalar.name == "double"
    if isinstance(t, T.MatrixType):  # a GLSL column per HLSL row
        return t.rows * (2 if wide and t.cols > 2 else 1)
    return 2 if wide and isinstance(t, T.VectorType) and t.size > 2 else 1


def _hull_of(program: Program) -> ast.FunctionDecl | None:
    """The file's hull shader (a function with [patchconstantfunc]), if it has one."""
    for item in program.index.items:
        if item.is_function and _string_attribute(item.decl, "patchconstantfunc"):
            return item.decl
    return None


def _leaves(member: PackedMember) -> list[dict[str, Any]]:
    """A cbuffer member for the reflection; a struct (or array of structs) as its numeric
    leaves, named by path (`light.color`, `lights[1].color`) at their own offsets."""
    t = member.type
    if isinstance(t, T.StructType):
        inner = pack_cbuffer([(n, f, member.row_major) for n, f in t.fields]).members
        return [leaf for field in inner for leaf in _leaves(dataclasses.replace(
            field, name=f"{member.name}.{field.name}", offset=member.offset + field.offset))]
    if isinstance(t, T.ArrayType) and isinstance(t.element, T.StructType):
        stride = member.array_stride or 16
        element = dataclasses.replace(member, type=t.element, array_stride=None)
        return [leaf for i in range(t.size or 0) for leaf in _leaves(dataclasses.replace(
            element, name=f"{member.name}[{i}]", offset=member.offset + i * stride))]
    return [{"name": member.name, "type": str(t), "offset": member.offset,
             "size": member.size, "row_major": member.row_major,
             "array_stride": member.array_stride}]


def _no_overlap(into: list[dict[str, Any]], semantic: str, at: int, slots: int,
                node: ast.Node) -> None:
    """GLSL refuses two variables at one location (an output without a semantic placed
    before an `SV_Target0`, a `vk::location` an earlier variable took): a located error."""
    for other in into:
        if at < other["location"] + other["slots"] and other["location"] < at + slots:
            raise GlslError(f"'{semantic}' at location {at}, which '{other['semantic']}' "
                            "takes too", node)


def _string_attribute(decl: ast.FunctionDecl, name: str) -> str | None:
    """The string argument of `[name("value")]` on `decl`, if it has one."""
    for attribute in decl.attributes:
        if attribute.name.lower() == name and attribute.args and \
                isinstance(attribute.args[0], ast.Literal) and attribute.args[0].kind == "string":
            return attribute.args[0].text.strip('"')
    return None


def _semantic(qualifiers: Sequence[ast.Node]) -> str | None:
    for qualifier in qualifiers:
        if isinstance(qualifier, ast.Semantic):
            return qualifier.name
    return None


def _interpolation(modifiers: Sequence[str], t: T.Type) -> str:
    scalar = T.scalar_of(t)
    if scalar is not None and (scalar.kind in ("int", "uint", "bool")
                               or scalar.name == "double"):  # GLSL interpolates neither
        return "flat"
    return " ".join(_INTERPOLATION[m] for m in modifiers if m in _INTERPOLATION)


_GLSL_TYPES = {"uvec3": T.VectorType(T.UINT, 3), "uint": T.UINT, "int": T.INT,
               "vec3": T.VectorType(T.FLOAT, 3),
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


_FOLD = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
         "/": lambda a, b: int(a / b), "<<": lambda a, b: a << b, ">>": lambda a, b: a >> b,
         "%": lambda a, b: a % b}


def _constant(expr: ast.Expr, checked: CheckedUnit, node: ast.Node) -> int:
    """An attribute argument's integer value: a literal, a `static const` integer global,
    or integer arithmetic of those."""
    if isinstance(expr, ast.Literal) and expr.kind == "int":
        return int_value(expr.text)
    if isinstance(expr, ast.Convert):
        return _constant(expr.operand, checked, node)
    if isinstance(expr, ast.Unary) and expr.op in "-+":
        value = _constant(expr.operand, checked, node)
        return -value if expr.op == "-" else value
    if isinstance(expr, ast.Binary) and expr.op in _FOLD:
        return _FOLD[expr.op](_constant(expr.left, checked, node),
                              _constant(expr.right, checked, node))
    if isinstance(expr, ast.Identifier):
        for decl in checked.unit.decls:
            if isinstance(decl, ast.VarDecl) and "const" in decl.modifiers:
                for declarator in decl.declarators:
                    if declarator.name == expr.name and isinstance(declarator.init, ast.Expr):
                        return _constant(declarator.init, checked, node)
    raise GlslError("an attribute argument that is not an integer constant", node)


def _buffer_element(t: T.ResourceType, declarator: ast.Declarator) -> T.Type:
    """A buffer's element type: a typed `Buffer` or `RWBuffer` written without one holds
    `float4`, as in D3D; a structured buffer always names its element."""
    if t.element is not None:
        return t.element
    if t.kind in ("Buffer", "RWBuffer"):
        return T.VectorType(T.FLOAT, 4)
    raise GlslError(f"the buffer '{declarator.name}' without an element type", declarator)
