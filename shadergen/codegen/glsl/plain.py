"""The GLSL printer for plain HLSL programs: `GlslPrinter` plus resources surfaces never have.

What this adds (README "Translating plain HLSL" states it for users):

- RW textures are GLSL images: `t[c]` reads `imageLoad(t, ivec(c))` narrowed to the
  element type, `t[c] = v` (a statement) is `imageStore(t, ivec(c), v widened to 4)`.
- Structured and typed buffers are std430 storage blocks holding one array named
  after the HLSL buffer, so `b[i]` and `b[i].field` keep their text; byte-address
  buffers are `uint` arrays indexed by `address >> 2`.
- `Interlocked*` are `atomic*` on shared variables and buffer elements and
  `imageAtomic*` on image elements; the barrier intrinsics are their GLSL pairs.
- `SampleCmp`/`SampleCmpLevelZero`/`GatherCmp` sample a shadow sampler; `Gather`,
  `GatherRed..Alpha` are `textureGather` with the component.
- `groupshared` is `shared`; the entry function is renamed when it is called `main`.

Anything else is a `GlslError` naming the construct, located at its node.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from shadergen.codegen.glsl.buffer_layout import structured_size
from shadergen.codegen.glsl.member_functions import MemberFunctions
from shadergen.codegen.glsl.printer import (
    PATCH_KINDS,
    CBufferMember,
    GlslError,
    GlslPrinter,
    VaryingOffset,
    fresh_name,
    glsl_type,
    sampler_type,
)
from shadergen.codegen.glsl.resource_members import data_part, holds_resources, is_resource
from shadergen.codegen.glsl.specialize import Specializations, is_global_only
from shadergen.codegen.glsl.texture_alias import is_local_texture, texture_aliases
from shadergen.codegen.glsl.unroll import counted
from shadergen.frontend import ast
from shadergen.frontend.c_printer import ASSIGN, POSTFIX
from shadergen.frontend.comments import (
    Anchors,
    Comment,
    leading,
    trailing,
)
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol
from shadergen.util.source import Location, SourceMap, Span

IMAGE_DIMENSIONS = {"RWTexture1D": 1, "RWTexture1DArray": 2, "RWTexture2D": 2,
                    "RWTexture2DArray": 3, "RWTexture3D": 3}
BUFFER_KINDS = frozenset({"StructuredBuffer", "RWStructuredBuffer", "Buffer", "RWBuffer",
                          "AppendStructuredBuffer", "ConsumeStructuredBuffer"})
# Methods of a structured buffer that use its hidden counter (a uint in a buffer of its own).
COUNTER_METHODS = frozenset({"IncrementCounter", "DecrementCounter", "Append", "Consume"})
BYTE_KINDS = frozenset({"ByteAddressBuffer", "RWByteAddressBuffer"})
STREAM_KINDS = frozenset({"PointStream", "LineStream", "TriangleStream"})
_ATOMICS = {"Add": "Add", "And": "And", "Or": "Or", "Xor": "Xor", "Min": "Min", "Max": "Max",
            "Exchange": "Exchange"}
_BARRIERS = {
    "GroupMemoryBarrier": ["memoryBarrierShared"],
    "GroupMemoryBarrierWithGroupSync": ["memoryBarrierShared", "barrier"],
    "DeviceMemoryBarrier": ["memoryBarrierBuffer", "memoryBarrierImage"],
    "DeviceMemoryBarrierWithGroupSync": ["memoryBarrierBuffer", "memoryBarrierImage",
                                         "barrier"],
    "AllMemoryBarrier": ["memoryBarrier"],
    "AllMemoryBarrierWithGroupSync": ["memoryBarrier", "barrier"],
}
# Symbol kinds whose identifiers print as their names (no cbuffer, field or buffer rule)
_PLAIN_NAMES = frozenset({"local", "param"})
_GATHER = {"Gather": None, "GatherRed": 0, "GatherGreen": 1, "GatherBlue": 2,
           "GatherAlpha": 3}
# A shadow lookup's coordinate with the reference: sampler1DShadow's is a vec3 (y unused)
_SHADOW_POINTS = {"Texture1D": "vec3({0}, 0.0, {1})", "Texture1DArray": "vec3({0}, {1})",
                  "Texture2D": "vec3({0}, {1})", "Texture2DArray": "vec4({0}, {1})",
                  "TextureCube": "vec4({0}, {1})"}
_COMPARE_METHODS = ("SampleCmp", "SampleCmpLevelZero", "GatherCmp", "GatherCmpRed")
# CalculateLevelOfDetail[Unclamped] -> the component of GLSL's textureQueryLod
_LOD = {"CalculateLevelOfDetail": "x", "CalculateLevelOfDetailUnclamped": "y"}


# HLSL names an image's element type, D3D's view its format; GLSL needs the format in the
# shader: 32-bit channels, and a 3-component element (R11G11B10 or RGB32 views) as rgba32f.
IMAGE_FORMATS = {("float", 1): "r32f", ("float", 2): "rg32f", ("float", 3): "rgba32f",
                 ("float", 4): "rgba32f",
                 ("int", 1): "r32i", ("int", 2): "rg32i", ("int", 4): "rgba32i",
                 ("uint", 1): "r32ui", ("uint", 2): "rg32ui", ("uint", 4): "rgba32ui"}
IMAGE_TYPES = {"RWTexture1D": "image1D", "RWTexture1DArray": "image1DArray",
               "RWTexture2D": "image2D", "RWTexture2DArray": "image2DArray",
               "RWTexture3D": "image3D"}


def image_declaration(name: str, t: T.ResourceType, register: str,
                      where: ast.Node | None = None) -> dict:
    """How the RW texture `name` at `register` (`u<n>`) is declared and bound in GLSL."""
    element = t.element or T.VectorType(T.FLOAT, 4)
    scalar = T.scalar_of(element)
    size = element.size if isinstance(element, T.VectorType) else 1
    fmt = IMAGE_FORMATS.get((scalar.kind if scalar else "", size))
    if fmt is None:
        raise GlslError(f"'{t}' (no GLSL image format holds '{element}')", where)
    prefix = {"int": "i", "uint": "u"}.get(scalar.kind if scalar else "", "")
    return {"name": name, "type": prefix + IMAGE_TYPES[t.kind], "hlsl_type": str(t),
            "format": fmt, "components": size, "register": register,
            "binding": int(register[1:]), "coherent": True}


@dataclass(frozen=True)
class PlainResource:
    """A resource global the program uses: how it is declared in GLSL."""

    name: str
    kind: str  # "image", "buffer", "bytes", "packed" (elements std430 cannot hold: words)
    type: T.ResourceType


RowMajor = Callable[[str, str], bool]  # (struct, field) -> declared row_major


def _matrix_word(t: T.MatrixType, row: int, column: int, row_major: bool) -> int:
    """Where element (row, column) of an HLSL matrix lies, in words from its start:
    column_major (HLSL's default) stores columns one after another."""
    return row * t.cols + column if row_major else column * t.rows + row


def packed_load(t: T.Type, words: str, offset: int, name: Callable[[str], str],
                row_major: RowMajor, is_row_major: bool = False) -> str:
    """A GLSL expression of type `t` read from the uint array `words` at word `w + offset`
    (D3D's tight structured-buffer layout)."""
    if isinstance(t, T.StructType):
        parts, at = [], offset
        for field_name, field in t.fields:
            parts.append(packed_load(field, words, at, name, row_major,
                                     row_major(t.name, field_name)))
            at += structured_size(field) // 4
        return f"{t.name}({', '.join(parts)})"
    if isinstance(t, T.ArrayType):
        step = structured_size(t.element) // 4
        items = ", ".join(packed_load(t.element, words, offset + i * step, name, row_major,
                                      is_row_major) for i in range(t.size or 0))
        return f"{glsl_type(t.element)}[{t.size}]({items})"
    if isinstance(t, T.MatrixType):  # GLSL column r holds HLSL row r
        items = ", ".join(
            packed_load(t.scalar, words, offset + _matrix_word(t, r, c, is_row_major), name,
                        row_major) for r in range(t.rows) for c in range(t.cols))
        return f"{glsl_type(t)}({items})"
    if isinstance(t, T.VectorType) and t.size > 1:
        items = ", ".join(packed_load(t.scalar, words, offset + i, name, row_major)
                          for i in range(t.size))
        return f"{glsl_type(t)}({items})"
    word = f"{words}[w + {offset}u]" if offset else f"{words}[w]"
    kind = (T.scalar_of(t) or T.FLOAT).kind
    return {"float": f"uintBitsToFloat({word})", "int": f"int({word})",
            "bool": f"({word} != 0u)"}.get(kind, word)


def packed_stores(t: T.Type, words: str, offset: int, value: str,
                  name: Callable[[str], str], row_major: RowMajor,
                  is_row_major: bool = False) -> list[str]:
    """Assignments writing `value` (of type `t`) to `words` at word `w + offset`."""
    if isinstance(t, T.StructType):
        stores, at = [], offset
        for field_name, field in t.fields:
            stores += packed_stores(field, words, at, f"{value}.{name(field_name)}", name,
                                    row_major, row_major(t.name, field_name))
            at += structured_size(field) // 4
        return stores
    if isinstance(t, T.ArrayType):
        step = structured_size(t.element) // 4
        return [store for i in range(t.size or 0) for store in packed_stores(
            t.element, words, offset + i * step, f"{value}[{i}]", name, row_major,
            is_row_major)]
    if isinstance(t, T.MatrixType):
        return [store for r in range(t.rows) for c in range(t.cols)
                for store in packed_stores(
                    t.scalar, words, offset + _matrix_word(t, r, c, is_row_major),
                    f"{value}[{r}][{c}]", name, row_major)]
    if isinstance(t, T.VectorType) and t.size > 1:
        return [store for i in range(t.size) for store in packed_stores(
            t.scalar, words, offset + i, f"{value}.{'xyzw'[i]}", name, row_major)]
    word = f"{words}[w + {offset}u]" if offset else f"{words}[w]"
    kind = (T.scalar_of(t) or T.FLOAT).kind
    converted = {"float": f"floatBitsToUint({value})", "int": f"uint({value})",
                 "bool": f"uint({value})"}.get(kind, value)
    return [f"{word} = {converted}"]


def packed_member_stores(t: T.Type, path: tuple[str, ...], swizzle: str | None, words: str,
                         name: Callable[[str], str], row_major: RowMajor) -> dict[str, Any]:
    """The store helper of the field `path` (`("light", "range")`) of a repacked element of
    type `t`, or of the components `swizzle` (`"xz"`) of that vector field: the type of
    what it stores and its `packed_stores` at the field's word offset."""
    offset, is_row_major = 0, False
    for field_name in path:
        assert isinstance(t, T.StructType)
        for candidate, field in t.fields:
            if candidate == field_name:
                break
            offset += structured_size(field) // 4
        is_row_major = row_major(t.name, field_name)
        t = field
    if swizzle is None:
        return {"type": glsl_type(t),
                "stores": packed_stores(t, words, offset, "value", name, row_major,
                                        is_row_major)}
    scalar = T.scalar_of(t)
    assert scalar is not None
    stores = []
    for index, component in enumerate(swizzle):
        value = f"value.{'xyzw'[index]}" if len(swizzle) > 1 else "value"
        stores += packed_stores(scalar, words, offset + _COMPONENTS[component], value, name,
                                row_major)
    stored = T.vector_type(scalar, len(swizzle)) if len(swizzle) > 1 else scalar
    return {"type": glsl_type(stored), "stores": stores}


_COMPONENTS = {c: i for names in ("xyzw", "rgba") for i, c in enumerate(names)}


def typedef_aliases(decls: list[ast.TypedefDecl]) -> tuple[dict[str, ast.TypeSpec],
                                                           dict[str, list[ast.Expr | None]]]:
    """What each typedef name stands for, and an array typedef's dimensions: GLSL has no
    typedef, so the printer spells them out where the names are used."""
    types: dict[str, ast.TypeSpec] = {}
    dims: dict[str, list[ast.Expr | None]] = {}
    for decl in decls:
        if decl.modifiers:
            raise GlslError("a typedef with modifiers", decl)
        for declarator in decl.declarators:
            types[declarator.name] = decl.type
            if declarator.array_dims:
                dims[declarator.name] = declarator.array_dims
    return types, dims


class PlainGlslPrinter(MemberFunctions):
    """Prints a plain HLSL program's declarations, with images, buffers and atomics."""

    def __init__(self, model_of: Callable[[ast.Node], SemanticModel],
                 cbuffer_members: Mapping[str, CBufferMember],
                 struct_fields: Mapping[str, list[T.Type]],
                 combined: Callable[..., str], resources: Mapping[str, PlainResource],
                 renames: Mapping[str, str],
                 typedefs: Mapping[str, ast.TypeSpec] | None = None,
                 typedef_dims: Mapping[str, list[ast.Expr | None]] | None = None) -> None:
        super().__init__(model_of, cbuffer_members, struct_fields, combined)
        self.resources = resources
        self.renames = renames
        self._names: dict[str, str] = {}  # a name -> its GLSL spelling
        self.typedefs = dict(typedefs or {})
        self._type_names: dict[str, str] = {}  # a TypeSpec without arguments -> its GLSL
        self.typedef_dims = dict(typedef_dims or {})
        self.owners = {}
        self.keep_comments = True  # the surface backend's output, like its HLSL, has none
        self._commented: set[tuple[str, int]] = set()  # (file, line) of comments printed
        self._anchors: dict[int, tuple[SourceMap, Anchors]] = {}  # by id(source map)
        self.specializations = Specializations(model_of)
        self._binding: dict[str, str] = {}  # buffer parameter -> the global of this copy
        # declarators respelled with an array typedef's dimensions -> (respelled, original)
        self._spelled: dict[int, tuple[ast.Declarator, ast.Declarator]] = {}
        self.stream: str | None = None  # the geometry shader's emit function, if any
        # (id(function body), texture parameter, sampler) pairs the function compares with
        self._shadows: set[tuple[int, str, str]] = set()
        self.stage_name: str | None = None  # the stage (`stages.py` names): what it may call
        # local textures: id(declarator) -> the global texture expression it stands for
        self._aliases: dict[int, ast.Expr] = {}
        self.extensions: set[str] = set()  # the GLSL extensions the printed code needs
        self._function: ast.FunctionDecl | None = None  # the function being printed
        self.resource_structs = False  # whether the program has structs with resource members
        # the fields written one by one in each repacked buffer's elements: buffer -> the
        # GLSL name of the store helper of each (field path, swizzle) (`packed_member_stores`)
        self.packed_members: dict[str, dict[tuple[tuple[str, ...], str | None], str]] = {}

    def name(self, name: str) -> str:  # type: ignore[override]
        """The GLSL spelling of a name (kept per printer: names repeat)."""
        spelled = self._names.get(name)
        if spelled is None:
            spelled = self._names[name] = self.renames.get(name) or GlslPrinter.name(name)
        return spelled

    def type_spec(self, node: ast.TypeSpec) -> str:
        """The GLSL type; one without template arguments is spelled once per name (its
        spelling depends on the name and the program's typedefs only)."""
        if not node.args and node.name in self._type_names:
            return self._type_names[node.name]
        aliased, dims = self._aliased(node)
        if dims:  # GLSL spells array dimensions after the name, not in the type
            raise GlslError(f"the array typedef '{node.name}' outside a declaration", node)
        text = super().type_spec(aliased)
        if not node.args:
            self._type_names[node.name] = text
        return text

    def _aliased(self, node: ast.TypeSpec) -> tuple[ast.TypeSpec, list[ast.Expr | None]]:
        """The type a typedef name stands for, and the array dimensions its typedefs add
        (`typedef float3 row[4]; typedef row grid[2];`: grid is float3 [2][4])."""
        seen, dims = set(), []
        while not node.args and node.name in self.typedefs and node.name not in seen:
            seen.add(node.name)
            dims += self.typedef_dims.get(node.name, [])
            node = self.typedefs[node.name]
        return node, dims

    def _symbol_of(self, node: ast.Node) -> Symbol | None:
        found = self._spelled.get(id(node))
        return super()._symbol_of(found[1] if found and found[0] is node else node)

    def _member(self, node: ast.Identifier) -> CBufferMember | None:
        """cbuffer members, and the globals D3D keeps in `$Globals` (only those are in
        `members` under a global's name)."""
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if isinstance(symbol, Symbol) and symbol.kind in ("uniform", "global"):
            return self.members.get(symbol.name)
        return None

    # ------------------------------------------------------------ declarations

    def decl(self, node: ast.Node, depth: int) -> list[str]:
        self._model = self.model_of(node)  # a global's initializer is typed too
        printed = node
        if isinstance(node, ast.StructDecl) and node.methods:  # printed after it, as functions
            printed = dataclasses.replace(node, methods=[])
        if self.resource_structs and isinstance(node, ast.StructDecl):
            printed = self._data_members(printed)  # resource members are no GLSL fields
        return self.commented(node, depth, super().decl, printed, depth)

    def _initializer(self, declarator: ast.Declarator, init) -> str:
        """An initializer list of a struct with resource members: its data members' items
        (the others bind, `resource_members.py`); `S(0)` for its placeholder member when it
        holds resources only."""
        if self.resource_structs and isinstance(init, ast.InitList):
            symbol = self._symbol_of(declarator)
            if symbol is not None and holds_resources(symbol.type) and \
                    isinstance(symbol.type, T.StructType):
                data = data_part(symbol.type, init)
                if not data.type.fields:
                    return f"{self.name(data.type.name)}(0)"
                return self._init_list(data.type, data.init)
        return super()._initializer(declarator, init)

    def _data_members(self, node: ast.StructDecl) -> ast.StructDecl:
        """The struct without its resource members (`resource_members.py`: each use reads
        the global it is bound to)."""
        struct = self._model.structs.get(node.name) if self._model is not None else None
        if struct is None or not any(is_resource(t) for _, t in struct.fields):
            return node
        fields = []
        for member in node.fields:
            kept = [d for d in member.declarators if not is_resource(struct.field(d.name))]
            if kept:
                fields.append(dataclasses.replace(member, declarators=kept)
                              if len(kept) != len(member.declarators) else member)
        return dataclasses.replace(node, fields=fields)

    def commented(self, node: ast.Node, depth: int, produce: Callable[..., list[str]],
                  *args: Any) -> list[str]:
        """The lines `produce(*args)` prints for `node`, with the source's comments: those
        on lines of their own directly above it, and the one after the code of its first
        line (after the printed line for a one-line node, above it otherwise).  Each
        comment is printed once, by the outermost node that has it.  (The arguments, not a
        closure: this wraps every statement and declaration.)"""
        span = node.span
        if span is None or not self.keep_comments or not self._anchored(span):
            return produce(*args)  # no comment directly above it, none after its first line
        begin = span.begin
        assert begin is not None  # an anchored span has a map
        pad = self.indent * depth
        head = [pad + text for comment in leading(begin) if self._claim(begin, comment)
                for text in comment.lines]
        after = trailing(begin)
        one_line = after is not None and span.end_line == begin.line
        if after is not None and not one_line and self._claim(begin, after):
            head.append(pad + after.lines[0])
        lines = produce(*args)
        if after is not None and one_line and lines and self._claim(begin, after):
            lines = [*lines[:-1], f"{lines[-1]}  {after.lines[0]}"]
        return head + lines

    def _anchored(self, span: Span) -> bool:
        """Whether `span` starts where a comment may belong to it (`Anchors`, kept per
        printer by the map's identity): most nodes have none, and this spares them
        resolving their location."""
        source_map = span.source_map
        if source_map is None:
            return False
        known = self._anchors.get(id(source_map))
        if known is None or known[0] is not source_map:
            known = self._anchors[id(source_map)] = (source_map, Anchors(source_map))
        return span.start in known[1]

    def _claim(self, where: Location, comment: Comment) -> bool:
        key = (where.file.path, comment.first)
        if key in self._commented:
            return False
        self._commented.add(key)
        return True

    def _var_lines(self, node: ast.VarDecl, depth: int, top: bool) -> list[str]:
        if depth == 0 and not top:  # a for loop's initializer: inside its parentheses
            return self._declared_lines(node, depth, top)
        return self.commented(node, depth, self._declared_lines, node, depth, top)

    def _declared_lines(self, node: ast.VarDecl, depth: int, top: bool) -> list[str]:
        if not top and self._model is not None and is_local_texture(node, self._model):
            self._aliases.update(texture_aliases(node, self._body, self._model))
            return []  # no GLSL declaration: its uses read the texture it stands for
        aliased, dims = self._aliased(node.type)
        if dims:  # `foo_t v[4];` with `typedef S foo_t[2]`: `S v[4][2];`
            declarators = []
            for declarator in node.declarators:
                spelled = dataclasses.replace(declarator,
                                              array_dims=[*declarator.array_dims, *dims])
                self._spelled[id(spelled)] = (spelled, declarator)
                declarators.append(spelled)
            node = dataclasses.replace(node, type=aliased, declarators=declarators)
        lines = super()._var_lines(node, depth, top)
        if "groupshared" in node.modifiers:
            pad = self.indent * depth
            lines = [pad + "shared " + line[len(pad):] for line in lines]
        return lines

    def function(self, node: ast.FunctionDecl, depth: int) -> list[str]:
        """Stream parameters (of the entry or of functions it passes its stream to) are the
        GLSL stage's outputs, not parameters; a function with buffer parameters is one
        copy per set of buffers it is called with (`specialize.py`)."""
        kept = self._without_streams(node)
        self._function = node
        if len(kept.params) != len(node.params) and self.stream is None:
            raise GlslError("a stream parameter outside a geometry shader", node)
        if self.resource_structs:  # every local of such a struct bound, or refused
            self.specializations.members.of(node.body, node)
        if not self.specializations.specialized(kept):
            return super().function(kept, depth)
        buffers = self.specializations.buffer_params(kept)
        lines: list[str] = []
        params = [p for p in kept.params if p.name not in buffers]
        for key in self.specializations.bindings.get(id(node), []):
            self._binding = dict(key)
            name = self.specializations.name(node, key, self.name(node.name))
            lines += ([""] if lines else []) + super().function(
                dataclasses.replace(kept, name=name, params=params), depth)
        self._binding = {}
        return lines

    def member_functions(self, struct: ast.StructDecl, depth: int) -> list[str]:
        """A member function with buffer, sampler or resource-struct parameters is refused:
        its copies per global (`specialize.py`) are keyed by the method, not by the
        function it is printed as."""
        for method in struct.methods:
            if self.specializations.specialized(method):
                raise GlslError(f"the member function '{struct.name}::{method.name}' with a "
                                "buffer, sampler or resource-struct parameter", method)
        return super().member_functions(struct, depth)

    def _is_stream(self, t: T.Type | None) -> bool:
        return isinstance(t, T.ResourceType) and t.kind in STREAM_KINDS

    def _without_streams(self, node: ast.FunctionDecl) -> ast.FunctionDecl:
        model = self.model_of(node)
        params = [p for p in node.params if not self._is_stream(
            getattr(model.symbols.get(id(p)), "type", None))]
        return node if len(params) == len(node.params) else dataclasses.replace(
            node, params=params)

    def _user_args(self, callee: ast.FunctionDecl, args: list[ast.Expr],
                   samplers: Mapping[str, str] | None = None) -> str:
        """A stream, buffer or sampler argument is left out, as its parameter is; a texture
        argument is combined with the global each sampler parameter is given."""
        kept = self._without_streams(callee)
        if kept is not callee:
            args = [a for a in args if not self._is_stream(self._type(a))]
        buffers = self.specializations.buffer_params(kept)
        if buffers:
            samplers = self._sampler_arguments(kept, args)
            pairs = [(p, a) for p, a in zip(kept.params, args, strict=False)
                     if p.name not in buffers]
            kept = dataclasses.replace(kept, params=[p for p in kept.params
                                                     if p.name not in buffers])
            args = [a for _, a in pairs]
        return super()._user_args(kept, args, samplers)

    def _sampler_arguments(self, callee: ast.FunctionDecl, args: list[ast.Expr]
                           ) -> dict[str, str]:
        """The global each sampler parameter of `callee` is given by this call (a sampler
        parameter of this copy passed on: the global it stands for).  A texture parameter
        of this function passed on beside one is refused: its combined samplers are named
        after the callee's parameter, which its own callers do not know."""
        model = self.model_of(callee)
        samplers = {}
        for param, arg in zip(callee.params, args, strict=False):
            t = getattr(model.symbols.get(id(param)), "type", None)
            if isinstance(t, T.SamplerType) and isinstance(arg, ast.Identifier):
                samplers[param.name] = self._binding.get(arg.name, arg.name)
        if samplers and any(isinstance(a, ast.Identifier) and a.name in self._textures
                            for a in args):
            raise GlslError(f"a texture parameter passed on to '{callee.name}', which takes "
                            "a sampler parameter")
        return samplers

    def _combined(self, texture: str, sampler: str | None) -> str:
        """A global texture sampled with a sampler parameter: with the global this copy of
        the function is given for it."""
        if sampler is not None and texture not in self._textures and sampler in self._binding:
            sampler = self._binding[sampler]
        return super()._combined(texture, sampler)

    def _specialized_call(self, node: ast.Expr) -> str | None:
        """A call of a function with buffer parameters: the copy for its buffers."""
        if not isinstance(node, ast.Call):
            return None
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if not isinstance(symbol, FunctionSymbol) or \
                not self.specializations.specialized(symbol.decl):
            return None
        key = self.specializations.key(symbol.decl, node.args, self._binding, self._model,
                                       self._caller())
        name = self.specializations.name(symbol.decl, key, self.name(symbol.decl.name))
        return f"{name}({self._user_args(symbol.decl, node.args)})"

    def _texture_params(self, decl: ast.FunctionDecl) -> dict[str, list[str]]:
        """Also the samplers of the functions a texture parameter is passed on to, and
        which pairs compare (`_shadows`, a shadow sampler parameter)."""
        found = super()._texture_params(decl)
        if found and decl.body is not None:
            self._passed_on(decl, decl.body, found)
        return found

    def _passed_on(self, decl: ast.FunctionDecl, body: ast.Block,
                   found: dict[str, list[str]]) -> None:
        model = self.model_of(decl)
        for node in ast.walk(body):
            if isinstance(node, ast.MethodCall) and node.method in _COMPARE_METHODS and \
                    isinstance(node.object, ast.Identifier) and node.object.name in found \
                    and node.args and self._sampler_name(node.args[0], decl) is not None:
                self._shadows.add((id(body), node.object.name,
                                   self._sampler_name(node.args[0], decl)))
            callee = model.symbols.get(id(node)) if isinstance(node, ast.Call) else None
            if not isinstance(callee, FunctionSymbol) or callee.decl.body is None:
                continue
            inner = self.texture_params(callee.decl)
            for param, arg in zip(callee.decl.params, node.args, strict=False):
                if not (isinstance(arg, ast.Identifier) and arg.name in found and
                        param.name in inner):
                    continue
                for sampler in inner[param.name] or ["texel"]:
                    if sampler not in found[arg.name]:
                        found[arg.name].append(sampler)
                    if (id(callee.decl.body), param.name, sampler) in self._shadows:
                        self._shadows.add((id(body), arg.name, sampler))

    def _shadow_param(self, decl: ast.FunctionDecl, param: str, sampler: str) -> bool:
        return decl.body is not None and (id(decl.body), param, sampler) in self._shadows

    def _sampler_name(self, sampler: ast.Expr, decl: ast.FunctionDecl) -> str | None:
        """A sampler member of a local struct is the global bound to it; one of a
        parameter's struct varies with the function's copies, which a texture parameter's
        combined samplers cannot."""
        if sampler.__class__ is not ast.Member:
            return super()._sampler_name(sampler, decl)
        members = self.specializations.members
        root = sampler
        while isinstance(root, ast.Member):
            root = root.object
        symbol = self.model_of(decl).symbols.get(id(root))
        if isinstance(symbol, Symbol) and symbol.kind == "param":
            raise GlslError("a texture parameter sampled with a sampler member of a "
                            "parameter's struct", sampler)
        found = members.resolve(sampler, decl.body, decl, {})
        return found.name if found is not None else None

    def _caller(self) -> ast.FunctionDecl:
        """The function being printed (whose locals a call's struct arguments are)."""
        if self._function is None or self._function.body is not self._body:
            raise GlslError("a call binding resource members outside a function")
        return self._function

    def _resolved(self, node: ast.Expr) -> ast.Expr:
        """A resource member (`m.tex`) as the global it stands for (`resource_members.py`);
        anything else as it is."""
        if not self.resource_structs or node.__class__ is not ast.Member or \
                self._function is None:
            return node
        found = self.specializations.members.resolve(node, self._body, self._function,
                                                     self._binding)
        if isinstance(found, ast.Identifier) and (found.name in self._textures or
                                                  found.name in self._binding):
            # the combined samplers go by name: the parameter's would be read for the global
            raise GlslError(f"a resource member bound to the global '{found.name}', which a "
                            "parameter of this function is named like", node)
        return found if found is not None else node

    def _binding_only(self, node: ast.Assign) -> bool:
        """`local.tex = g;`: binds the member, and prints nothing."""
        if not is_resource(self._type(node.target)) or self._function is None:
            return False
        bindings = self.specializations.members.of(self._body, self._function)
        return id(node) in bindings.binding_only

    def param(self, node: ast.Param) -> str:
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        t = symbol.type if isinstance(symbol, Symbol) else None
        shadows = {s for s in self._textures.get(node.name, [])
                   if (id(self._body), node.name, s) in self._shadows}
        if shadows and isinstance(t, T.ResourceType):  # compared with: shadow samplers
            return ", ".join(f"{sampler_type(t)}{'Shadow' if s in shadows else ''} "
                             f"{node.name}_{s}" for s in self._textures[node.name])
        if isinstance(t, T.ResourceType) and t.kind in PATCH_KINDS:
            assert t.element is not None
            return f"{glsl_type(t.element)} {self.name(node.name)}[{t.samples}]"
        aliased, dims = self._aliased(node.type)
        if dims:
            node = dataclasses.replace(node, type=aliased, array_dims=[*node.array_dims, *dims])
        return super().param(node)

    # ------------------------------------------------------------ statements

    # Loops that may unroll, declarations whose comments are the statement's, and the
    # statements resources, barriers and repacked buffers need (`commented` around each).
    STMT_RULES = {ast.For: "_loop", ast.DeclStmt: "_plain_decl_stmt",
                  ast.ExprStmt: "_plain_expr_stmt"}

    def stmt(self, node: ast.Stmt, depth: int) -> list[str]:
        try:
            return self.commented(node, depth, super().stmt, node, depth)
        except GlslError as error:
            if error.node is None:  # (a type with no GLSL form): at the innermost statement
                error.node = node
            raise

    def _plain_decl_stmt(self, node: ast.DeclStmt, depth: int) -> list[str]:
        if _same_start(node, node.decl):
            # the comments around its declaration are the statement's: `stmt` prints them
            return self._declared_lines(node.decl, depth, top=False)
        return self._glsl_decl_stmt(node, depth)

    def _loop(self, node: ast.For, depth: int) -> list[str]:
        """A for loop; one whose texel offsets follow its counter is unrolled (`unroll.py`):
        each copy of the body in a block of its own, the counter a `const` there."""
        claimed, helpers = set(self._commented), set(self.helpers)
        try:
            return self._glsl_for(node, depth)
        except VaryingOffset as error:
            loop = counted(node, self._model)
            if loop is None or error.name != loop.name:
                raise
        self._commented, self.helpers = claimed, helpers  # printed again below
        pad, inner = self.indent * depth, self.indent * (depth + 1)
        suffix = "u" if loop.type == "uint" else ""
        lines = [pad + "{"]
        self.constants.add(loop.name)
        try:
            for value in loop.values:
                lines += [inner + "{", f"{inner}{self.indent}const {loop.type} "
                          f"{self.name(loop.name)} = {value}{suffix};"]
                if isinstance(node.body, ast.Block):  # its statements, in the copy's block
                    lines += self.block(node.body, depth + 1)[1:]
                else:
                    lines += [*self.stmt(node.body, depth + 2), inner + "}"]
        finally:
            self.constants.discard(loop.name)
        return lines + [pad + "}"]

    def _plain_expr_stmt(self, node: ast.ExprStmt, depth: int) -> list[str]:
        expr = node.expr
        if self._names_a_resource(expr):  # `t1;`: nothing to do, and no GLSL name
            return []
        if self.resource_structs and expr.__class__ is ast.Assign and self._binding_only(expr):
            return []
        if isinstance(expr, ast.Call) and expr.name in _BARRIERS and \
                self._resolved_intrinsic(expr):
            return [self.indent * depth + " ".join(f"{f}();" for f in _BARRIERS[expr.name])]
        if self.resources and isinstance(expr, ast.Assign):  # (most programs have none)
            store = self._resource_store(expr, depth)
            if store is not None:
                return store
        return self._glsl_expr_stmt(node, depth)

    def _resource_store(self, expr: ast.Assign, depth: int) -> list[str] | None:
        """A write to an image element (or a swizzle of one) or a whole element of a
        repacked buffer, which are statements of their own in GLSL; None for another."""
        pad = self.indent * depth
        if self._image_of(expr.target) is not None:
            return [pad + self._image_store(expr) + ";"]
        if self._image_swizzle(expr.target) is not None:
            return self._image_swizzle_store(expr, depth)
        if expr.op != "=":
            return None
        packed = self._packed_of(expr.target)
        if packed is not None:
            assert isinstance(expr.target, ast.Index)
            return [pad + f"{self.name(packed.name)}_store(uint("
                    f"{self.expr(expr.target.index, ASSIGN)}), "
                    f"{self.expr(expr.value, ASSIGN)});"]
        member = self._packed_member(expr.target)
        if member is not None:
            store, element = member
            return [pad + f"{store}(uint({self.expr(element.index, ASSIGN)}), "
                    f"{self.expr(expr.value, ASSIGN)});"]
        return None

    def _packed_member(self, target: ast.Expr) -> tuple[str, ast.Index] | None:
        """`b[i].f.g` of a repacked buffer `b`, each step a struct's field (no index), or
        `b[i].f.xz` of a vector field (`b[i].xz` of a vector element): the name of its store
        helper (recorded in `packed_members`), and `b[i]`."""
        swizzle = None
        if isinstance(target, ast.Member) and isinstance(self._hlsl_type(target.object),
                                                         T.VectorType):
            swizzle, target = target.name, target.object
        path: list[str] = []
        while isinstance(target, ast.Member) and isinstance(self._hlsl_type(target.object),
                                                            T.StructType):
            path.append(target.name)
            target = target.object
        packed = self._packed_of(target) if path or swizzle else None
        if packed is None:
            return None
        assert isinstance(target, ast.Index)
        key = (tuple(reversed(path)), swizzle)
        stores = self.packed_members.setdefault(packed.name, {})
        if key not in stores:
            spelled = self.name("_".join([f"{packed.name}_store", *key[0],
                                          *([swizzle] if swizzle else [])]))
            taken = set(stores.values())
            stores[key] = next(f"{spelled}{n or ''}" for n in range(len(taken) + 1)
                               if f"{spelled}{n or ''}" not in taken)
        return stores[key], target

    def _names_a_resource(self, expr: ast.Expr) -> bool:
        """A statement that only names a texture, sampler or buffer (or an element of
        one at a constant index: glslang's register tests write `t4[0];`): it has no
        effect, and the resource may have no GLSL variable of its own (a texture is its
        combined samplers)."""
        while isinstance(expr, ast.Index) and isinstance(expr.index, ast.Literal):
            expr = expr.object
        if not isinstance(expr, ast.Identifier):
            return False
        symbol = self._model.symbols.get(id(expr)) if self._model is not None else None
        return isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType |
                                                         T.SamplerType)

    def _packed_of(self, node: ast.Expr) -> PlainResource | None:
        if isinstance(node, ast.Index):
            found = self._resource(node.object)
            if found is not None and found.kind == "packed":
                return found
        return None

    def _packed_write(self, node: ast.Expr) -> None:
        """Refuse writes into part of a repacked buffer's element (or compound ones): only
        stores (statements) of a whole element or a field of one are translated."""
        if not self.resources:  # no buffer, so none repacked (most programs)
            return
        target = node.target if isinstance(node, ast.Assign) else \
            node.operand if isinstance(node, ast.Postfix | ast.Unary) else None
        while isinstance(target, ast.Member | ast.Index):
            packed = self._packed_of(target)
            if packed is not None:
                raise GlslError(f"a write to '{packed.name}' other than storing a whole "
                                "element or a field of one (its elements are repacked as "
                                "words: D3D's layout of them is not std430's)", node)
            target = target.object

    # ------------------------------------------------------------ expressions

    def _resolved_intrinsic(self, node: ast.Call) -> bool:
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        return not isinstance(symbol, FunctionSymbol)

    def _resource(self, node: ast.Expr) -> PlainResource | None:
        """The image or buffer `node` names (none in most programs: asked for every
        index, assignment and statement)."""
        if self.resources and isinstance(node, ast.Identifier):
            if node.name in self._binding and self._param(node):
                return self.resources.get(self._binding[node.name])
            symbol = self._model.symbols.get(id(node)) if self._model is not None else None
            if isinstance(symbol, Symbol) and symbol.kind not in ("local", "param"):
                return self.resources.get(node.name)
        return None

    def _param(self, node: ast.Identifier) -> bool:
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        return isinstance(symbol, Symbol) and symbol.kind == "param" and \
            is_global_only(symbol.type)

    def _image_of(self, node: ast.Expr) -> PlainResource | None:
        if isinstance(node, ast.Index):
            found = self._resource(node.object)
            if found is not None and found.kind == "image":
                return found
        return None

    def _coord(self, image: PlainResource, index: ast.Expr) -> str:
        size = IMAGE_DIMENSIONS[image.type.kind]
        return f"{'int' if size == 1 else f'ivec{size}'}({self.expr(index, ASSIGN)})"

    def _image_load(self, node: ast.Index, image: PlainResource) -> str:
        text = f"imageLoad({self.name(image.name)}, {self._coord(image, node.index)})"
        element = image.type.element or T.VectorType(T.FLOAT, 4)
        size = element.size if isinstance(element, T.VectorType) else 1
        return f"{text}.{'xyzw'[:size]}"

    def _widened(self, image: PlainResource, value: str) -> str:
        element = image.type.element or T.VectorType(T.FLOAT, 4)
        scalar = T.scalar_of(element)
        prefix = {"int": "i", "uint": "u"}.get(scalar.kind if scalar else "float", "")
        size = element.size if isinstance(element, T.VectorType) else 1
        zero = {"i": "0", "u": "0u"}.get(prefix, "0.0")
        if size == 4:
            return f"{prefix}vec4({value})"
        return f"{prefix}vec4({value}{f', {zero}' * (4 - size)})"

    def _image_store(self, node: ast.Assign) -> str:
        target = node.target
        assert isinstance(target, ast.Index)
        image = self._image_of(target)
        assert image is not None
        value = self.expr(node.value, ASSIGN)
        if node.op != "=":
            _pure(target.index, "the coordinate of a compound assignment to an image",
                  self._model)
            value = f"{self._image_load(target, image)} {node.op[:-1]} ({value})"
        coord = self._coord(image, target.index)
        return f"imageStore({self.name(image.name)}, {coord}, {self._widened(image, value)})"

    def _image_swizzle(self, node: ast.Expr) -> PlainResource | None:
        """The image of `t[c].zy`, a swizzle of an image element."""
        if isinstance(node, ast.Member):
            return self._image_of(node.object)
        return None

    def _image_swizzle_store(self, node: ast.Assign, depth: int) -> list[str]:
        """`t[c].zy = v` (or `op=`): the texel loaded into a block's temporary, its
        components written, the texel stored back; `c` and `v` evaluated once."""
        target = node.target
        assert isinstance(target, ast.Member) and isinstance(target.object, ast.Index)
        image = self._image_of(target.object)
        assert image is not None
        size = IMAGE_DIMENSIONS[image.type.kind]
        coord_type = "int" if size == 1 else f"ivec{size}"
        element = image.type.element or T.VectorType(T.FLOAT, 4)
        width = element.size if isinstance(element, T.VectorType) else 1
        name, index = self.name(image.name), self.expr(target.object.index, ASSIGN)
        value = self.expr(node.value, ASSIGN)
        coord = fresh_name("coord", [name, index, value])
        texel = fresh_name("texel", [name, index, value, coord])
        pad, inner = self.indent * depth, self.indent * (depth + 1)
        return [pad + "{", f"{inner}{coord_type} {coord} = {coord_type}({index});",
                f"{inner}{glsl_type(element)} {texel} = imageLoad({name}, {coord})."
                f"{'xyzw'[:width]};",
                f"{inner}{texel}.{target.name} {node.op} {value};",
                f"{inner}imageStore({name}, {coord}, {self._widened(image, texel)});",
                pad + "}"]

    def _texture_of(self, node: ast.Expr) -> T.ResourceType | None:
        """The type of a named sampled texture (not an image or buffer) or of an element of
        a texture array, if `node` is one."""
        node = self._resolved(node)
        if isinstance(node, ast.Identifier) and self._resource(node) is None or \
                self._texture_element(node):
            t = self._type(node)
            if isinstance(t, T.ResourceType) and t.kind.startswith("Texture"):
                return t
        return None

    def _texel(self, texture: ast.Expr, t: T.ResourceType, coord: str,
               sample: str | None, level: str = "0") -> str:
        """`texelFetch` of mip `level` (or of sample `sample`), narrowed to the element."""
        name, element = self.texture_ref(texture)
        combined = self._combined(name, None) + element
        third = sample if t.kind.startswith("Texture2DMS") else level
        if third is None:
            raise GlslError(f"a '{t.kind}' read without a sample index", texture)
        size = {"Texture1D": 1, "Texture2D": 2, "Texture3D": 3, "Texture1DArray": 2,
                "Texture2DArray": 3, "Texture2DMS": 2, "Texture2DMSArray": 3}.get(t.kind)
        if size is None:
            raise GlslError(f"a texel read of '{t.kind}'", texture)
        cast = "int" if size == 1 else f"ivec{size}"
        return f"texelFetch({combined}, {cast}({coord}), {third}){self._narrow(texture)}"

    def _mips_or_sample(self, node: ast.Index) -> str | None:
        """`t.mips[level][coord]` and `ms.sample[index][coord]`: `texelFetch` of that mip
        or sample."""
        inner = node.object
        if not (isinstance(inner, ast.Index) and isinstance(inner.object, ast.Member) and
                inner.object.name in ("mips", "sample") and
                isinstance(self._resolved(inner.object.object), ast.Identifier)):
            return None
        texture = self._texture_of(inner.object.object)
        if texture is None:
            return None
        multisampled = texture.kind.startswith("Texture2DMS")
        if multisampled != (inner.object.name == "sample"):
            raise GlslError(f"'.{inner.object.name}' of '{texture.kind}'", node)
        which = f"int({self.expr(inner.index, ASSIGN)})"
        coord = self.expr(node.index, ASSIGN)
        return self._texel(inner.object.object, texture, coord,
                           which if multisampled else None, which)

    # Resources, member functions, buffer-parameter copies and writes: the node types those
    # concern have a rule here, in front of GlslPrinter's (the others print as it does).
    EXPR_RULES = {ast.Identifier: "_plain_identifier", ast.Index: "_plain_index",
                  ast.Call: "_plain_call", ast.MethodCall: "_plain_method_call",
                  ast.Assign: "_plain_assign", ast.Postfix: "_plain_postfix",
                  ast.Unary: "_plain_unary"}

    def _field_access(self, node: ast.Member) -> str:
        """A texture or sampler member is only read by the methods and calls that take it
        (as the global it is bound to): anywhere else it has no GLSL value."""
        if self.resource_structs and is_resource(self._hlsl_type(node)) and \
                self._resolved(node) is not node:
            raise GlslError(f"the resource member '{node.name}' used as a value (GLSL has no "
                            "texture or sampler variables)", node)
        return super()._field_access(node)

    def _plain_identifier(self, node: ast.Identifier) -> str:
        """A buffer parameter names the global of this copy; a field or `this` inside a
        member function reads the object; a local or another parameter is its name (the
        commonest case, tested first: no other rule concerns it)."""
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if symbol.__class__ is Symbol and symbol.kind in _PLAIN_NAMES and \
                node.name not in self._binding:
            return self.name(node.name)
        if node.name in self._binding and self._param(node):
            return self.name(self._binding[node.name])
        return self.member_expr(node) or self._identifier(node)

    def _plain_call(self, node: ast.Call) -> str:
        """Member function calls, calls of the copies for buffer arguments, atomics."""
        member = self.member_expr(node) or self._specialized_call(node)
        if member is not None:
            return member
        if node.name == "printf" and node.args and self._model is not None and \
                id(node) not in self._model.symbols:  # the debug print, not a user function
            self.extensions.add(_PRINTF_EXTENSION)
            return f"debugPrintfEXT({self.args(node.args)})"
        if self._resolved_intrinsic(node):
            if node.name.startswith("Interlocked"):
                return self._interlocked(node, node.name[len("Interlocked"):], node.args)
            if node.name in _BARRIERS:
                raise GlslError(f"'{node.name}' inside an expression", node)
        return self._call(node)

    def _plain_method_call(self, node: ast.MethodCall) -> str:
        return self.member_expr(node) or self._method(node)

    def _plain_index(self, node: ast.Index) -> str:
        """Texel fetches (`.mips`, `.sample`, `t[c]`), image loads, repacked buffer
        elements."""
        fetched = self._mips_or_sample(node)
        if fetched is not None:
            return fetched
        packed = self._packed_of(node)
        if packed is not None:
            return f"{self.name(packed.name)}_load(uint({self.expr(node.index, ASSIGN)}))"
        image = self._image_of(node)
        if image is not None:
            return self._image_load(node, image)
        texture = self._texture_of(node.object)
        if texture is not None and not texture.kind.startswith("Texture2DMS"):
            return self._texel(node.object, texture, self.expr(node.index, ASSIGN), None)
        return self._index(node)

    def _plain_assign(self, node: ast.Assign) -> str:
        self._packed_write(node)
        if self.resources and (self._image_of(node.target) is not None or
                               self._image_swizzle(node.target) is not None):
            raise GlslError("an image store used as a value (GLSL's imageStore is a "
                            "statement)", node)
        return self._assign(node)

    def _plain_postfix(self, node: ast.Postfix) -> str:
        self._packed_write(node)
        return self._c_postfix(node)

    def _plain_unary(self, node: ast.Unary) -> str:
        if node.op in ("++", "--"):
            self._packed_write(node)
        return self._unary(node)

    # ------------------------------------------------------------ atomics

    def _atomic_target(self, dest: ast.Expr) -> tuple[str, str]:
        """(function prefix, leading arguments) for an atomic on `dest`."""
        image = self._image_of(dest)
        if image is not None:
            assert isinstance(dest, ast.Index)
            return "imageAtomic", f"{self.name(image.name)}, {self._coord(image, dest.index)}, "
        return "atomic", f"{self.expr(dest, ASSIGN)}, "

    def _interlocked(self, node: ast.Expr, op: str, args: list[ast.Expr],
                     dest_text: tuple[str, str] | None = None,
                     dest_type: T.Type | None = None) -> str:
        if dest_text is None:
            dest_text = self._atomic_target(args[0])
            dest_type = self._type(args[0])
            args = args[1:]
        prefix, lead = dest_text
        cast = glsl_type(dest_type) if dest_type is not None else "uint"

        def value(expr: ast.Expr) -> str:
            return f"{cast}({self.expr(expr, ASSIGN)})"

        if op in _ATOMICS:
            call = f"{prefix}{_ATOMICS[op]}({lead}{value(args[0])})"
            original = args[1] if len(args) > 1 else None
        elif op == "CompareExchange":
            call = f"{prefix}CompSwap({lead}{value(args[0])}, {value(args[1])})"
            original = args[2]
        elif op == "CompareStore":
            call = f"{prefix}CompSwap({lead}{value(args[0])}, {value(args[1])})"
            original = None
        else:
            raise GlslError(f"'Interlocked{op}' has no GLSL form", node)
        if original is None:
            return call
        wanted = self._type(original)
        if wanted is not None and dest_type is not None and wanted != dest_type:
            call = f"{glsl_type(wanted)}({call})"
        return f"{self.expr(original, ASSIGN)} = {call}"

    # ------------------------------------------------------------ methods

    def _method(self, node: ast.MethodCall) -> str:
        if self.stream is not None and self._is_stream(self._type(node.object)):
            if node.method == "Append":
                return f"{self.stream}({self.expr(node.args[0], ASSIGN)})"
            if node.method == "RestartStrip":
                return "EndPrimitive()"
        resource = self._resource(node.object)
        if resource is not None and resource.kind == "bytes":
            return self._bytes_method(node, resource)
        if resource is not None and resource.kind in ("buffer", "packed"):
            return self._buffer_method(node, resource)
        if resource is not None and resource.kind == "image":
            return self._image_method(node, resource)
        if node.method in _COMPARE_METHODS:
            return self._compare(node)
        if node.method in ("GatherCmpGreen", "GatherCmpBlue", "GatherCmpAlpha"):
            raise GlslError(f"'{node.method}' (GLSL's shadow gathers compare the first "
                            "component only)", node)
        if node.method in _LOD and self._texture_like(node.object):
            return self._level_of_detail(node)
        if node.method in _GATHER and self._texture_like(node.object):
            return self._gather(node)
        if node.method == "GetDimensions" and self._texture_like(node.object):
            return self._texture_dimensions(node)
        texture = self._texture_of(node.object)
        if node.method == "GetSamplePosition" and texture is not None and \
                texture.kind.startswith("Texture2DMS"):  # D3D's standard sample patterns
            self.helpers.add("sample_position")
            name, element = self.texture_ref(node.object)
            combined = self._combined(name, None) + element
            index = self.expr(node.args[0], ASSIGN)
            if self._type(node.args[0]) != T.INT:
                index = f"int({index})"
            return f"shadergen_sample_position(textureSamples({combined}), {index})"
        if node.method == "Load" and texture is not None and \
                texture.kind.startswith("Texture2DMS"):
            if len(node.args) > 3:
                raise GlslError(f"'{texture.kind}.Load' with a status", node)
            coord = self.expr(node.args[0], ASSIGN)
            if len(node.args) == 3:  # GLSL has no texelFetchOffset of a multisampled sampler
                offset = self.expr(node.args[2], ASSIGN)  # (an int2, as the coordinate is int)
                coord = f"{coord} + {offset}" if texture.kind == "Texture2DMS" else \
                    f"{coord} + ivec3({offset}, 0)"
            return self._texel(node.object, texture, coord, self.expr(node.args[1], ASSIGN))
        try:
            return super()._method(node)
        except GlslError as error:  # located at the call when the printer could not
            error.node = error.node or node
            raise

    def _buffer_method(self, node: ast.MethodCall, buffer: PlainResource) -> str:
        name = self.name(buffer.name)
        if node.method in COUNTER_METHODS:
            return self._counter_method(node, buffer, name)
        if node.method == "Load" and buffer.kind == "packed":
            return f"{name}_load(uint({self.expr(node.args[0], ASSIGN)}))"
        if node.method == "Load":
            return f"{name}[{self.expr(node.args[0])}]"
        if node.method == "GetDimensions":
            outs = [self.expr(a, ASSIGN) for a in node.args]
            length = f"uint({name}.length())"
            if buffer.kind == "packed":
                length += f" / {_stride(buffer.type.element, node) // 4}u"
            parts = [f"{outs[0]} = {length}"]
            if len(outs) > 1:
                parts.append(f"{outs[1]} = {_stride(buffer.type.element, node)}u")
            return ", ".join(parts)
        raise GlslError(f"'{buffer.type.kind}.{node.method}' has no GLSL form", node)

    def _counter_method(self, node: ast.MethodCall, buffer: PlainResource, name: str) -> str:
        """The counter is `<name>_counter`: IncrementCounter returns the value before,
        DecrementCounter the value after; Append stores at the incremented slot, Consume
        reads the decremented one."""
        counter = f"{name}_counter"
        if node.method in ("IncrementCounter", "Append"):
            slot = f"atomicAdd({counter}, 1u)"
        else:
            slot = f"(atomicAdd({counter}, 0xffffffffu) - 1u)"
        if node.method in ("IncrementCounter", "DecrementCounter"):
            return slot
        if node.method == "Consume":
            return f"{name}_load({slot})" if buffer.kind == "packed" else f"{name}[{slot}]"
        value = self.expr(node.args[0], ASSIGN)
        if buffer.kind == "packed":
            return f"{name}_store({slot}, {value})"
        return f"{name}[{slot}] = {value}"

    def _word(self, name: str, address: ast.Expr, offset: int) -> str:
        base = f"{self.expr(address, ASSIGN)} >> 2"
        return f"{name}[({base}) + {offset}u]" if offset else f"{name}[{base}]"

    def _bytes_method(self, node: ast.MethodCall, buffer: PlainResource) -> str:
        name = self.name(buffer.name)
        method = node.method
        count = int(method[-1]) if method[-1] in "234" else 1
        if method.startswith("Load") and method.rstrip("234") == "Load":
            if count > 1:
                _pure(node.args[0], f"the address of '{method}'", self._model)
            words = ", ".join(self._word(name, node.args[0], i) for i in range(count))
            return words if count == 1 else f"uvec{count}({words})"
        if method.startswith("Store") and method.rstrip("234") == "Store":
            value = self.expr(node.args[1], POSTFIX)
            if count == 1:
                return f"{self._word(name, node.args[0], 0)} = {value}"
            _pure(node.args[0], f"the address of '{method}'", self._model)
            _pure(node.args[1], f"the value of '{method}'", self._model)
            return ", ".join(f"{self._word(name, node.args[0], i)} = {value}.{'xyzw'[i]}"
                             for i in range(count))
        if method == "GetDimensions":
            return f"{self.expr(node.args[0], ASSIGN)} = uint({name}.length()) * 4u"
        if method.startswith("Interlocked"):
            lead = ("atomic", f"{self._word(name, node.args[0], 0)}, ")
            return self._interlocked(node, method[len("Interlocked"):], node.args[1:], lead,
                                     T.UINT)
        raise GlslError(f"'{buffer.type.kind}.{method}' has no GLSL form", node)

    def _image_method(self, node: ast.MethodCall, image: PlainResource) -> str:
        name = self.name(image.name)
        if node.method == "Load":
            return self._image_load(ast.Index(node.object, node.args[0], span=node.span), image)
        if node.method == "GetDimensions":
            outs = [self.expr(a, ASSIGN) for a in node.args]
            size = IMAGE_DIMENSIONS[image.type.kind]
            value = f"imageSize({name})"
            return ", ".join(f"{out} = {self._dimension_cast(arg)}({value}"
                             f"{'.' + 'xyz'[i] if size > 1 else ''})"
                             for i, (arg, out) in enumerate(zip(node.args, outs, strict=True)))
        raise GlslError(f"'{image.type.kind}.{node.method}' has no GLSL form", node)

    def texture_ref(self, node: ast.Expr) -> tuple[str, str]:
        """A local texture reads the global texture it stands for (`texture_alias.py`), a
        resource member the global it is bound to (`resource_members.py`)."""
        node = self._resolved(node)
        symbol = self._model.symbols.get(id(node)) if isinstance(
            node, ast.Identifier) and self._model is not None else None
        if isinstance(symbol, Symbol) and symbol.kind == "local" and \
                id(symbol.node) in self._aliases:
            return super().texture_ref(self._aliases[id(symbol.node)])
        return super().texture_ref(node)

    def _dimension_cast(self, arg: ast.Expr) -> str:
        """GetDimensions writes its out arguments as their own types (`uint` or `float`, or
        an `int` component, which fxc converts to)."""
        t = self._type(arg)
        return glsl_type(t) if isinstance(t, T.ScalarType) else "uint"

    def _texture_like(self, node: ast.Expr) -> bool:
        """A named texture or an element of a texture array: what texture methods read."""
        node = self._resolved(node)
        return isinstance(node, ast.Identifier) or self._texture_element(node)

    def _sampler_arg(self, node: ast.MethodCall) -> str:
        sampler = self._resolved(node.args[0])
        if not isinstance(sampler, ast.Identifier):
            raise GlslError("a sampler that is not a named global", node)
        return sampler.name

    def _compare(self, node: ast.MethodCall) -> str:
        texture, element = self.texture_ref(node.object)
        t = self._type(node.object)
        if not isinstance(t, T.ResourceType) or t.kind not in _SHADOW_POINTS:
            raise GlslError(f"'{node.method}' on '{t}'", node)
        sampler = self._sampler_arg(node)
        try:
            combined = f"{texture}_{sampler}" if texture in self._textures else \
                self.combined(texture, self._binding.get(sampler, sampler), shadow=True)
        except GlslError as error:  # located at the call
            error.node = error.node or node
            raise
        combined += element
        location = self.expr(node.args[1], ASSIGN)
        reference = self.expr(node.args[2], ASSIGN)
        point = _SHADOW_POINTS[t.kind].format(location, reference)
        offset = node.args[3] if len(node.args) > 3 else None
        if node.method.startswith("GatherCmp"):  # Red is the first component, as GatherCmp
            if len(node.args) > 4:
                raise GlslError(f"'{node.method}' with four offsets", node)
            if offset is None:
                return f"textureGather({combined}, {location}, {reference})"
            return f"textureGatherOffset({combined}, {location}, {reference}, " \
                f"{self.expr(offset, ASSIGN)})"
        if node.method == "SampleCmpLevelZero":
            if t.kind in ("Texture1D", "Texture1DArray", "Texture2D"):  # textureLod takes them
                function = "textureLodOffset" if offset is not None else "textureLod"
                tail = ", 0.0" + (f", {self.expr(offset, ASSIGN)}" if offset else "")
                return f"{function}({combined}, {point}{tail})"
            zero = "vec2(0.0)" if t.kind == "Texture2DArray" else "vec3(0.0)"
            if offset is not None:
                raise GlslError(f"'SampleCmpLevelZero' with an offset on '{t.kind}'", node)
            return f"textureGrad({combined}, {point}, {zero}, {zero})"
        if offset is not None:
            return f"textureOffset({combined}, {point}, {self.expr(offset, ASSIGN)})"
        return f"texture({combined}, {point})"

    def _gather(self, node: ast.MethodCall) -> str:
        name, element = self.texture_ref(node.object)
        combined = self._combined(name, self._sampler_arg(node)) + element
        rest = [self.expr(a, ASSIGN) for a in node.args[1:]]
        if len(rest) > 2:
            raise GlslError(f"'{node.method}' with four offsets", node)
        component = _GATHER[node.method]
        function = "textureGatherOffset" if len(rest) == 2 else "textureGather"
        tail = f", {component}" if component is not None else ""
        return f"{function}({combined}, {', '.join(rest)}{tail})"

    def _level_of_detail(self, node: ast.MethodCall) -> str:
        """`CalculateLevelOfDetail[Unclamped](s, uv)`: `textureQueryLod`'s level accessed
        (clamped to the texture's levels) or its computed level (unclamped); GLSL has
        derivatives, so the query, only in pixel shaders."""
        if self.stage_name != "pixel":
            raise GlslError(f"'{node.method}' outside a pixel shader", node)
        name, element = self.texture_ref(node.object)
        combined = self._combined(name, self._sampler_arg(node)) + element
        return f"textureQueryLod({combined}, {self.expr(node.args[1], ASSIGN)})." \
            f"{_LOD[node.method]}"

    def _texture_dimensions(self, node: ast.MethodCall) -> str:
        """`GetDimensions([mip,] w[, h[, d|elements]][, levels])` of a sampled texture."""
        t = self._type(node.object)
        if not isinstance(t, T.ResourceType):
            raise GlslError("'GetDimensions' on something that is not a texture", node)
        sizes = {"Texture1D": 1, "Texture1DArray": 2, "Texture2D": 2, "Texture2DArray": 3,
                 "Texture3D": 3, "TextureCube": 2, "TextureCubeArray": 3,
                 "Texture2DMS": 2, "Texture2DMSArray": 3}
        if t.kind not in sizes:
            raise GlslError(f"'GetDimensions' on '{t.kind}'", node)
        size = sizes[t.kind]
        name, element = self.texture_ref(node.object)
        combined = self._combined(name, None) + element
        args = list(node.args)
        multisampled = t.kind.startswith("Texture2DMS")
        mip = "0"
        levels = None
        if not multisampled and len(args) == size + 2:
            mip = self.expr(args[0], ASSIGN)
            levels = args[-1]
            args = args[1:-1]
        elif multisampled and len(args) == size + 1:
            levels = args[-1]  # the sample count
            args = args[:-1]
        if len(args) != size:
            raise GlslError(f"this 'GetDimensions' form of '{t.kind}'", node)
        query = f"textureSize({combined})" if multisampled else \
            f"textureSize({combined}, int({mip}))"
        parts = []
        for index, arg in enumerate(args):
            target = self._type(arg)
            cast = glsl_type(target) if target is not None else "uint"
            parts.append(f"{self.expr(arg, ASSIGN)} = {cast}({query}"
                         f"{'.' + 'xyz'[index] if size > 1 else ''})")
        if levels is not None:
            target = self._type(levels)
            cast = glsl_type(target) if target is not None else "uint"
            count = f"textureSamples({combined})" if multisampled else \
                f"textureQueryLevels({combined})"
            parts.append(f"{self.expr(levels, ASSIGN)} = {cast}({count})")
        return ", ".join(parts)


def _same_start(outer: ast.Node, inner: ast.Node) -> bool:
    """Whether two nodes begin at one place of one source (so have the same comments)."""
    a, b = outer.span, inner.span
    return a is not None and b is not None and a.start == b.start and \
        a.source_map is b.source_map


def _stride(element: T.Type | None, node: ast.Node) -> int:
    if element is None:
        raise GlslError("a buffer without an element type", node)
    return structured_size(element)


_PRINTF_EXTENSION = "GL_EXT_debug_printf"  # debugPrintfEXT, SPIR-V's debug printf in GLSL

# Intrinsics that write (out arguments, memory, the pixel's fate): not evaluated twice.
_EFFECTS = ("Interlocked", "sincos", "modf", "frexp", "clip", "abort", "printf", "errorf")


def _pure(node: ast.Expr, what: str, model: SemanticModel | None) -> None:
    """Refuse an expression GLSL would evaluate twice if it has side effects: an
    assignment, a user function or method, an intrinsic that writes."""
    for inner in ast.walk(node):
        symbol = model.symbols.get(id(inner)) if model is not None else None
        effect = isinstance(inner, ast.Assign | ast.Postfix | ast.MethodCall) or \
            isinstance(inner, ast.Unary) and inner.op in ("++", "--") or \
            isinstance(inner, ast.Call) and (isinstance(symbol, FunctionSymbol) or
                                             inner.name.startswith(_EFFECTS) or
                                             "Barrier" in inner.name)
        if effect:
            raise GlslError(f"{what} has side effects and would be evaluated twice", node)
