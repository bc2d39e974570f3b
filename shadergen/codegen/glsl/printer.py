"""The typed HLSL tree printed as GLSL 450 core (the GLSL target).

Conventions (the README states them for users):

- An HLSL `floatRxC` is a GLSL `matRxC` whose column i is HLSL row i.  Indexing
  (`m[i]`, `m[i][j]`), constructors (`float3x3(r0, r1, r2)` -> `mat3(r0, r1, r2)`)
  and truncation keep their text; `mul(v, M)` becomes `M * v`, `mul(M, v)`
  becomes `v * M`, `mul(A, B)` becomes `B * A`, and `*` between two matrices
  (componentwise in HLSL) becomes `matrixCompMult`.
- cbuffers keep HLSL packing byte for byte: each is a std140 block holding one
  `vec4` array (one element per 16-byte register), and a member is read from
  its register and components (`Material[1].yzw`, bit casts for ints and bools,
  matrices rebuilt from their registers).  std140 itself cannot express HLSL
  offsets such as a `float3` at byte 4.
- A texture used with a sampler becomes one combined `sampler*` uniform named
  `<texture>_<sampler>` (OpenGL has no separate samplers in GLSL).
- Names GLSL reserves (`input`, `output`, `sample`, built-in function names) get
  a trailing underscore.
- Implicit conversions are explicit in the tree already (`ast.Convert`), so each
  prints as the GLSL constructor or swizzle it needs.
"""

from __future__ import annotations

import dataclasses
import functools
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from shadergen.codegen.glsl.writes import written_in
from shadergen.codegen.layout import PackedMember, pack_cbuffer, type_size
from shadergen.frontend import ast
from shadergen.frontend.c_printer import ASSIGN, POSTFIX, UNARY, CPrinter
from shadergen.frontend.type_names import SCALAR_KINDS
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.resources import data_dir


class GlslError(Exception):
    """A construct the GLSL target does not translate; `node` (when known) locates it."""

    def __init__(self, message: str, node: ast.Node | None = None) -> None:
        super().__init__(message)
        self.node = node

    def located(self, fallback: ast.Node) -> CompileError:
        """The user's error this is, at its node (or at `fallback`, when it has none)."""
        node = self.node if self.node is not None and self.node.span is not None else fallback
        return CompileError(Diagnostic.error(f"cannot translate to GLSL: {self}", node.span))


class VaryingOffset(GlslError):
    """A texel offset that reads the variable `name`: an unrolled loop over `name` may
    make it constant."""

    def __init__(self, message: str, node: ast.Node, name: str) -> None:
        super().__init__(message, node)
        self.name = name


# GLSL 4.50's keywords and reserved words (its section 3.6, and Vulkan GLSL's types) that
# are plain names in HLSL.
_GLSL_KEYWORDS = frozenset([
    "input", "output", "sample", "filter", "common", "partition", "active", "asm", "class",
    "union", "enum", "typedef", "template", "this", "resource", "goto", "inline", "noinline",
    "public", "static", "extern", "external", "interface", "long", "short", "half", "fixed",
    "unsigned", "superp", "namespace", "using", "sizeof", "cast", "packed",
    "patch", "invariant", "buffer", "coherent", "restrict", "readonly", "writeonly",
    "subroutine", "smooth", "flat", "noperspective", "centroid", "layout", "attribute",
    "varying", "lowp", "mediump", "highp", "precision", "sampler", "samplerShadow", "image",
    "shared", "atomic_uint", "sampler3DRect", "precise",
    *(f"{p}vec{n}" for p in ("", "i", "u", "b", "d", "h", "f") for n in (2, 3, 4)),
    *(f"{p}mat{r}{c}" for p in ("", "d") for r in (2, 3, 4) for c in ("", "x2", "x3", "x4")),
    *(f"{p}{kind}{shape}" for p in ("", "i", "u") for kind in ("sampler", "image", "texture")
      for shape in ("1D", "1DArray", "2D", "2DArray", "2DRect", "2DMS", "2DMSArray", "3D",
                    "Cube", "CubeArray", "Buffer")),
    *(f"sampler{shape}Shadow" for shape in ("1D", "1DArray", "2D", "2DArray", "2DRect", "Cube",
                                            "CubeArray")),
    *(f"{p}subpassInput{ms}" for p in ("", "i", "u") for ms in ("", "MS")),
])
# GLSL 4.50's built-in functions (its chapter 8) that HLSL has not under the same name: a
# user's name that is one would hide or overload the function the translation calls.
_GLSL_FUNCTIONS = frozenset([
    "asinh", "acosh", "atanh", "inversesqrt", "roundEven", "fract", "mod", "mix", "atan",
    "floatBitsToInt", "floatBitsToUint", "intBitsToFloat", "uintBitsToFloat",
    *(f"{way}{kind}" for way in ("pack", "unpack")
      for kind in ("Unorm2x16", "Snorm2x16", "Unorm4x8", "Snorm4x8", "Half2x16", "Double2x32")),
    "ftransform", "matrixCompMult", "outerProduct", "inverse",
    "lessThan", "lessThanEqual", "greaterThan", "greaterThanEqual", "equal", "notEqual", "not",
    "uaddCarry", "usubBorrow", "umulExtended", "imulExtended", "bitfieldExtract",
    "bitfieldInsert", "bitfieldReverse", "bitCount", "findLSB", "findMSB",
    "texture", "textureSize", "textureQueryLod", "textureQueryLevels", "textureSamples",
    *(f"texture{kind}{offset}" for kind in ("", "Proj", "Lod", "ProjLod", "Grad", "ProjGrad")
      for offset in ("", "Offset")),
    "texelFetch", "texelFetchOffset", "textureGather", "textureGatherOffset",
    "textureGatherOffsets", "atomicCounter", "atomicCounterIncrement",
    "atomicCounterDecrement",
    *(f"{prefix}{op}" for prefix in ("atomic", "imageAtomic")
      for op in ("Add", "Min", "Max", "And", "Or", "Xor", "Exchange", "CompSwap")),
    "imageSize", "imageSamples", "imageLoad", "imageStore",
    "EmitStreamVertex", "EndStreamPrimitive", "EmitVertex", "EndPrimitive",
    "dFdx", "dFdy", "dFdxFine", "dFdyFine", "dFdxCoarse", "dFdyCoarse", "fwidthFine",
    "fwidthCoarse", "interpolateAtCentroid", "interpolateAtSample", "interpolateAtOffset",
    "noise1", "noise2", "noise3", "noise4", "barrier", "memoryBarrier",
    "memoryBarrierAtomicCounter", "memoryBarrierBuffer", "memoryBarrierShared",
    "memoryBarrierImage", "groupMemoryBarrier", "subpassLoad",
])
_RESERVED = _GLSL_KEYWORDS | _GLSL_FUNCTIONS

_DOUBLES = frozenset({"double", "float64_t"})


# tessellation's arrays of control points (resource types, but no textures)
PATCH_KINDS = ("InputPatch", "OutputPatch")


def _scalar(name: str) -> str:
    """GLSL's scalar for an HLSL one: half and the min-precision types are float."""
    return "double" if name in _DOUBLES else SCALAR_KINDS[name]


_VECTOR_PREFIX = {"float": "", "double": "d", "int": "i", "uint": "u", "bool": "b"}

_RENAMED = {"lerp": "mix", "frac": "fract", "ddx": "dFdx", "ddy": "dFdy",
            "ddx_fine": "dFdxFine", "ddy_fine": "dFdyFine", "ddx_coarse": "dFdxCoarse",
            "ddy_coarse": "dFdyCoarse", "rsqrt": "inversesqrt", "atan2": "atan",
            "firstbithigh": "findMSB", "firstbitlow": "findLSB", "countbits": "bitCount",
            "reversebits": "bitfieldReverse", "mad": "fma"}
_SAME = frozenset([
    "abs", "sign", "floor", "ceil", "round", "trunc", "sqrt", "exp", "exp2", "log", "log2",
    "pow", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "min", "max",
    "clamp", "step", "smoothstep", "length", "distance", "dot", "cross", "normalize",
    "reflect", "refract", "faceforward", "determinant", "transpose", "fma", "frexp",
    "modf", "isnan", "isinf", "all", "any", "radians", "degrees", "fwidth",
])
# (from, to) -> GLSL's reinterpretation of the bits (asfloat, asint, asuint)
_BIT_CASTS = {("int", "float"): "intBitsToFloat", ("uint", "float"): "uintBitsToFloat",
              ("float", "int"): "floatBitsToInt", ("float", "uint"): "floatBitsToUint"}
_HELPERS = {
    "saturate": "shadergen_saturate", "clip": "shadergen_clip", "fmod": "shadergen_fmod",
    "asdouble": "shadergen_asdouble", "asuint": "shadergen_asuint",  # (of a double)
    "sincos": "shadergen_sincos", "rcp": "shadergen_rcp", "log10": "shadergen_log10",
    "f32tof16": "shadergen_f32tof16", "f16tof32": "shadergen_f16tof32",
    "isfinite": "shadergen_isfinite", "lit": "shadergen_lit",
    "D3DCOLORtoUBYTE4": "shadergen_D3DCOLORtoUBYTE4",
}
_SAMPLERS = {"Texture1D": "sampler1D", "Texture2D": "sampler2D", "Texture3D": "sampler3D",
             "TextureCube": "samplerCube", "Texture1DArray": "sampler1DArray",
             "Texture2DArray": "sampler2DArray", "TextureCubeArray": "samplerCubeArray",
             "Texture2DMS": "sampler2DMS", "Texture2DMSArray": "sampler2DMSArray"}
# Binary operators none of GlslPrinter's rules concerns: printed as C without typing the
# operands (the commonest arithmetic)
_AS_C = frozenset({"+", "-", "/", "<<", ">>"})
_COMPARE = {"<": "lessThan", "<=": "lessThanEqual", ">": "greaterThan",
            ">=": "greaterThanEqual", "==": "equal", "!=": "notEqual"}


def degenerate(t: T.Type | None) -> bool:
    """A one-row or one-column matrix (`float1x3`, `float2x1`, `half1x1`)."""
    return isinstance(t, T.MatrixType) and (t.rows == 1 or t.cols == 1)


def as_vector(t: T.Type) -> T.Type:
    """A one-row or one-column matrix as the vector of its elements (in HLSL's order:
    element (r, c) is component r + c); other types as they are.  Component-wise
    arithmetic, comparisons and intrinsics then read as a vector's do."""
    if isinstance(t, T.MatrixType) and degenerate(t):
        return T.VectorType(t.scalar, max(t.rows, t.cols))
    return t


def glsl_type(t: T.Type) -> str:
    if isinstance(t, T.ScalarType):
        return _scalar(t.name)
    if isinstance(t, T.VectorType):
        base = _scalar(t.scalar.name)
        return f"{_VECTOR_PREFIX[base]}vec{t.size}" if t.size > 1 else base
    if isinstance(t, T.MatrixType):
        prefix = "d" if t.scalar.name in _DOUBLES else ""
        if t.rows == 1 or t.cols == 1:  # GLSL has no such matrices: the vector of its elements
            return glsl_type(as_vector(t))
        if t.scalar.kind != "float":
            raise GlslError(f"the matrix type '{t}' (GLSL's matrices hold only float or double; "
                            "comparing matrices gives a bool matrix)")
        return f"{prefix}mat{t.rows}" if t.rows == t.cols else f"{prefix}mat{t.rows}x{t.cols}"
    if isinstance(t, T.StructType):
        return t.name
    if isinstance(t, T.VoidType):
        return "void"
    raise GlslError(f"type '{t}' has no GLSL form here")


def _any_matrix(*types: T.Type | None) -> bool:
    """Whether one of `types` is a matrix GLSL has as a matrix (not a row or a column)."""
    return any(isinstance(t, T.MatrixType) and not degenerate(t) for t in types)


def _is_bool(t: T.Type | None) -> bool:
    scalar = T.scalar_of(t) if t is not None else None
    return scalar is not None and scalar.kind == "bool" and not isinstance(t, T.MatrixType)


def _pure_target(node: ast.Expr, what: str) -> None:
    """Refuse an assignment target GLSL would evaluate twice if it has side effects."""
    for inner in ast.walk(node):
        if isinstance(inner, ast.Assign | ast.Postfix | ast.Call | ast.MethodCall) or \
                isinstance(inner, ast.Unary) and inner.op in ("++", "--"):
            raise GlslError(f"the target of {what} has side effects and would be evaluated "
                            "twice", node)


def sampler_type(t: T.Type) -> str:
    if not isinstance(t, T.ResourceType) or t.kind not in _SAMPLERS:
        raise GlslError(f"texture type '{t}' is not supported by the GLSL target")
    scalar = T.scalar_of(t.element) if t.element is not None else None
    prefix = {"int": "i", "uint": "u"}.get(scalar.kind if scalar else "", "")
    return prefix + _SAMPLERS[t.kind]


@dataclass(frozen=True)
class _Located:
    """A value inside a cbuffer: its register (a GLSL int expression), first component."""

    array: str
    register: str
    component: int
    type: T.Type
    row_major: bool


def _holds_struct(t: T.Type) -> bool:
    return isinstance(t, T.StructType) or isinstance(t, T.ArrayType) and _holds_struct(t.element)


@dataclass(frozen=True)
class CBufferMember:
    """Where a cbuffer member lives: the block's array name and the packed layout."""

    array: str
    packed: PackedMember


def _whole_row(elements: list[str], matrix: T.Type | None) -> str | None:
    """`m[r]` when `elements` are row r's, in order (GLSL's column r)."""
    if not isinstance(matrix, T.MatrixType) or degenerate(matrix) or \
            len(elements) != matrix.cols:
        return None
    row = elements[0].rsplit("[", 1)[0]
    if elements != [f"{row}[{c}]" for c in range(matrix.cols)]:
        return None
    return row


def fresh_name(stem: str, texts: list[str]) -> str:
    """`stem`, or `stem_N`, whichever is the first no word of `texts` spells: the name of a
    temporary that shadows nothing the statement it stands in reads."""
    words = set(re.findall(r"\w+", " ".join(texts)))
    name, n = stem, 0
    while name in words:
        n += 1
        name = f"{stem}_{n}"
    return name


def _int_literal(node: ast.Literal) -> str:
    """An integer literal without its `l`/`L` suffix: HLSL's (FXC's, glslang's) `5l` is a
    32-bit int and `5ul` a uint, where GLSL reads `l` as 64-bit; `ll` is DXC's 64-bit
    integer, which GLSL 450 core cannot hold."""
    text = node.text
    digits = text.rstrip("uUlL")
    if "ll" in text[len(digits):].lower():
        raise GlslError(f"the 64-bit integer literal '{text}'", node)
    return digits + text[len(digits):].replace("l", "").replace("L", "")


def _param_qualifiers(modifiers: list[str]) -> list[str]:
    """A parameter's GLSL qualifiers: each once (HLSL takes `const const`), and `in out`
    (either order) as `inout`."""
    direction = {"in", "out", "inout"}.intersection(modifiers)
    spelled = ["const"] if "const" in modifiers else []
    if direction == {"in"}:
        return [*spelled, "in"]
    if direction == {"out"}:
        return [*spelled, "out"]
    return [*spelled, "inout"] if direction else spelled


def _without_defaults(member: ast.VarDecl) -> ast.VarDecl:
    """A struct member without its default value: GLSL has none, and glslang ignores
    HLSL's (the checker warns)."""
    if all(d.init is None for d in member.declarators):
        return member
    return dataclasses.replace(member, declarators=[
        dataclasses.replace(d, init=None) for d in member.declarators])


def _located(member: CBufferMember) -> _Located:
    """Where a whole cbuffer member starts."""
    packed = member.packed
    return _Located(member.array, str(packed.offset // 16), packed.offset % 16 // 4,
                    packed.type, packed.row_major)


class GlslPrinter(CPrinter):
    """Prints declarations, statements and expressions of a typed tree as GLSL."""

    def __init__(self, model_of: Callable[[ast.Node], SemanticModel],
                 cbuffer_members: Mapping[str, CBufferMember],
                 struct_fields: Mapping[str, list[T.Type]],
                 combined: Callable[[str, str | None], str],
                 printed_as: Mapping[int, ast.FunctionDecl] | None = None) -> None:
        super().__init__()
        self.model_of = model_of
        self._runtime_globals: set[str] = set()  # `static const` globals printed without const
        # a function's printed (pruned) copy by the id of its original: a call's arguments
        # follow the copy's parameters, which may be fewer
        self.printed_as = printed_as or {}
        self.members = cbuffer_members
        self.struct_fields = struct_fields
        self.combined = combined
        self.helpers: set[str] = set()
        self._model: SemanticModel | None = None
        self._body: ast.Block | None = None  # the body of the function being printed
        self._textures: dict[str, list[str]] = {}  # texture parameters of this function
        self.constants: set[str] = set()  # locals that are constants here (unrolled counters)
        # id(function) -> (the function, its `texture_params`)
        self._texture_memo: dict[int, tuple[ast.FunctionDecl, dict[str, list[str]]]] = {}
        # (id(struct type), row_major) -> (the type, its fields packed, those by name)
        self._packed_structs: dict[tuple[int, bool], tuple[
            T.StructType, tuple[PackedMember, ...], dict[str, PackedMember]]] = {}

    # ------------------------------------------------------------ names and types

    @staticmethod
    def name(name: str) -> str:
        return name + "_" if name in _RESERVED or name.startswith("gl_") else name

    def _type(self, node: ast.Expr) -> T.Type | None:
        """The expression's type as GLSL holds it (a one-row or one-column matrix is a
        vector); `_hlsl_type` is the checker's."""
        model = self._model  # (`_hlsl_type` inline: this runs for most subexpressions)
        t = model.types.get(id(node)) if model is not None else None
        if t.__class__ is T.MatrixType:
            return as_vector(t)
        return t

    def _hlsl_type(self, node: ast.Expr) -> T.Type | None:
        model = self._model
        return model.types.get(id(node)) if model is not None else None

    def type_spec(self, node: ast.TypeSpec) -> str:
        numeric = T.numeric_type_by_name(node.name) if not node.args else None
        if numeric is not None:
            return glsl_type(numeric)
        if node.name == "void":
            return "void"
        if node.name in ("vector", "matrix"):  # `matrix`, `vector<float, 3>`, ...
            scalar = T.numeric_type_by_name(node.args[0].name) if node.args and isinstance(
                node.args[0], ast.TypeSpec) else T.FLOAT
            sizes = [a for a in node.args[1:] if isinstance(a, int)]
            if not isinstance(scalar, T.ScalarType) or len(sizes) != len(node.args[1:]):
                raise GlslError(f"the type '{node.name}<...>' with these arguments")
            if node.name == "vector":
                return glsl_type(T.VectorType(scalar, sizes[0] if sizes else 4))
            rows, cols = sizes if len(sizes) == 2 else (4, 4)
            return glsl_type(T.MatrixType(scalar, rows, cols))
        if node.args:
            raise GlslError(f"template type '{node.name}<...>' is not supported by GLSL")
        return node.name

    # ------------------------------------------------------------ declarations

    def decl(self, node: ast.Node, depth: int) -> list[str]:
        if isinstance(node, ast.FunctionDecl):
            self._model = self.model_of(node)
        if isinstance(node, ast.VarDecl):
            return self._var_lines(node, depth, top=depth == 0)
        if isinstance(node, ast.StructDecl):
            if node.methods:
                raise GlslError(f"struct '{node.name}' has member functions")
            pad = self.indent * depth
            lines = [pad + f"struct {node.name}", pad + "{"]
            for member in node.fields:
                lines += self._var_lines(_without_defaults(member), depth + 1, top=False)
            if not node.fields:  # GLSL has no empty struct: one member nothing reads
                lines.append(pad + self.indent + "int shadergen_empty;")
            return lines + [pad + "};"]
        if isinstance(node, ast.Pragma):
            return []
        return super().decl(node, depth)

    def _var_lines(self, node: ast.VarDecl, depth: int, top: bool) -> list[str]:
        pad = self.indent * depth
        if not top and "static" in node.modifiers and "const" not in node.modifiers:
            self._unwritten_static(node)
        modifiers = ["const"] if "const" in node.modifiers else []  # once: HLSL may repeat it
        if top and "static" in node.modifiers and "const" not in node.modifiers:
            modifiers = []
        if top and modifiers and not all(self._constant(d.init) for d in node.declarators):
            # `static const float4 bar = cbValue;`: a GLSL global const needs a constant
            # expression, and a plain global may have any initializer
            modifiers = []
            self._runtime_globals.update(d.name for d in node.declarators)
        head = " ".join([*modifiers, self.type_spec(node.type)])
        parts = []
        for declarator in node.declarators:
            text = self.name(declarator.name) + self.dims(declarator.array_dims)
            if declarator.init is not None:
                text += " = " + self._initializer(declarator, declarator.init)
            parts.append(text)
        return [f"{pad}{head} {', '.join(parts)};"]

    def _unwritten_static(self, node: ast.VarDecl) -> None:
        """A `static` local keeps its value from one call of its function to the next; GLSL
        has no such locals, so one is printed as a plain local only where its function never
        writes it (then the two are the same), and refused by name otherwise."""
        model = self._model
        symbols = [model.symbols.get(id(d)) for d in node.declarators] if model else []
        watched = {id(symbol) for symbol in symbols if symbol is not None}
        written = written_in(self._body, watched, model) if self._body is not None and \
            model is not None else node.declarators[0].name
        if written is not None:
            raise GlslError(f"the static local '{written}', which its function writes (GLSL "
                            "has no static locals: its value would not last from one call "
                            "to the next)", node)

    def _constant(self, init: ast.Expr | ast.InitList | None) -> bool:
        """Whether a global's initializer is a GLSL constant expression: it reads no
        cbuffer member, no other global but a constant one, and calls no user function."""
        if init is None:
            return True
        model = self._model
        for node in ast.walk(init):
            symbol = model.symbols.get(id(node)) if model is not None else None
            if isinstance(symbol, FunctionSymbol):
                return False
            if isinstance(node, ast.Identifier) and isinstance(symbol, Symbol) and (
                    symbol.kind == "uniform" or node.name in self._runtime_globals or
                    symbol.kind == "global" and symbol.readonly_reason != "const"):
                return False
        return True

    def _initializer(self, declarator: ast.Declarator, init) -> str:
        if isinstance(init, ast.InitList):
            symbol = self._symbol_of(declarator)
            if symbol is None:
                raise GlslError(f"cannot type the initializer list of '{declarator.name}'")
            return self._init_list(symbol.type, init)
        return self.expr(init, ASSIGN)

    def _symbol_of(self, node: ast.Node) -> Symbol | None:
        for model in ([self._model] if self._model is not None else []) + [self.model_of(node)]:
            symbol = model.symbols.get(id(node))
            if isinstance(symbol, Symbol):
                return symbol
        return None

    def _init_list(self, t: T.Type, init) -> str:
        if not isinstance(init, ast.InitList):
            return self.expr(init, ASSIGN)
        if self._elided(t, init):
            return self._from_scalars(t, init)
        if isinstance(t, T.ArrayType):
            if isinstance(t.element, T.ArrayType) and not all(
                    isinstance(i, ast.InitList) for i in init.items):
                raise GlslError("a nested array's initializer list without inner braces",
                                init)
            items = ", ".join(self._init_list(t.element, i) for i in init.items)
            inner, dims = t.element, ""  # GLSL's `float[2][4](float[4](...), ...)`
            while isinstance(inner, T.ArrayType):
                dims += f"[{inner.size}]"
                inner = inner.element
            return f"{glsl_type(inner)}[{len(init.items)}]{dims}({items})"
        if isinstance(t, T.StructType):
            fields = [ft for _, ft in t.fields]
            items = ", ".join(self._init_list(ft, i) for ft, i in zip(fields, init.items,
                                                                       strict=False))
            return f"{t.name}({items})"
        items = ", ".join(self.expr(i, ASSIGN) for i in _flat_items(init))  # vector or matrix
        return f"{glsl_type(t)}({items})"

    def _elided(self, t: T.Type, init: ast.InitList) -> bool:
        """Whether an array's or struct's initializer leaves out inner braces
        (`float4 m[2] = { 1, 2, 3, 4, 5, 6, 7, 8 }`): HLSL fills the components in order."""
        if isinstance(t, T.ArrayType):
            targets = [t.element] * len(init.items)
            if t.size is not None and len(init.items) != t.size:
                return True
        elif isinstance(t, T.StructType):
            targets = [ft for _, ft in t.fields]
            if len(init.items) != len(targets):
                return True
        else:
            return False
        return any(not isinstance(item, ast.InitList) and not isinstance(target, T.ScalarType)
                   and isinstance(self._type(item), T.ScalarType)
                   for item, target in zip(init.items, targets, strict=False))

    def _from_scalars(self, t: T.Type, init: ast.InitList) -> str:
        """An initializer without inner braces: its scalars, in order, fill `t`'s components
        (elements, fields, rows), each part built with its GLSL constructor."""
        leaves = _flat_items(init)
        if not all(isinstance(self._type(leaf), T.ScalarType) for leaf in leaves):
            raise GlslError("an initializer list without inner braces that spreads vectors "
                            "over elements", init)
        wanted = T.value_components(t) or 0
        if len(leaves) != wanted:
            raise GlslError(f"an initializer list of {len(leaves)} values for '{t}' "
                            f"({wanted} components)", init)
        values = iter([(self.expr(leaf, ASSIGN), self._type(leaf)) for leaf in leaves])

        def build(part: T.Type) -> str:
            if isinstance(part, T.ArrayType):
                items = ", ".join(build(part.element) for _ in range(part.size or 0))
                inner, dims = part.element, ""
                while isinstance(inner, T.ArrayType):
                    dims += f"[{inner.size}]"
                    inner = inner.element
                return f"{glsl_type(inner)}[{part.size}]{dims}({items})"
            if isinstance(part, T.StructType):
                return f"{part.name}({', '.join(build(ft) for _, ft in part.fields)})"
            if isinstance(part, T.ScalarType):  # a struct's int field from 1.5: converted
                text, source = next(values)
                return text if source == part else f"{glsl_type(part)}({text})"
            items = ", ".join(next(values)[0] for _ in range(T.value_components(part) or 0))
            return f"{glsl_type(part)}({items})"

        return build(t)

    def texture_params(self, decl: ast.FunctionDecl) -> dict[str, list[str]]:
        """`_texture_params` of `decl`, worked out once per printer: it walks the body, and
        every call of the function asks again to print its arguments."""
        known = self._texture_memo.get(id(decl))
        if known is None or known[0] is not decl:
            known = (decl, self._texture_params(decl))
            self._texture_memo[id(decl)] = known
        return known[1]

    def _texture_params(self, decl: ast.FunctionDecl) -> dict[str, list[str]]:
        """Texture parameters and the samplers the body uses each with (GLSL passes one
        combined sampler per pair).  A patch (`InputPatch`, `OutputPatch`) is an array of
        control points, no texture: a hull shader's body is not walked for its patches."""
        model = self.model_of(decl)
        found: dict[str, list[str]] = {}
        for param in decl.params:
            symbol = model.symbols.get(id(param))
            if isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType) and \
                    symbol.type.kind not in PATCH_KINDS:
                found[param.name] = []
        if not found or decl.body is None:
            return found
        for node in ast.walk(decl.body):
            if isinstance(node, ast.MethodCall) and isinstance(node.object, ast.Identifier) \
                    and node.object.name in found:
                sampler = self._sampler_name(node.args[0], decl) if node.args and \
                    node.method.startswith(("Sample", "Gather")) else None
                name = sampler or "texel"
                if name not in found[node.object.name]:
                    found[node.object.name].append(name)
        return found

    def _sampler_name(self, sampler: ast.Expr, decl: ast.FunctionDecl) -> str | None:
        """The global a texture parameter of `decl` is sampled with, by name."""
        return sampler.name if isinstance(sampler, ast.Identifier) else None

    def _resolved(self, node: ast.Expr) -> ast.Expr:
        """The resource `node` names (surfaces have no resource members: itself)."""
        return node

    def function(self, node: ast.FunctionDecl, depth: int) -> list[str]:
        self._textures = self.texture_params(node)
        self._model = self.model_of(node)
        self._body = node.body
        pad = self.indent * depth
        params = ", ".join(self.param(p) for p in node.params)
        head = self.type_spec(node.return_type)
        signature = f"{pad}{head} {self.name(node.name)}({params})"
        if node.body is None:
            return [signature + ";"]
        return [signature] + self.block(node.body, depth)

    def param(self, node: ast.Param) -> str:
        if node.name in self._textures:
            symbol = self._model.symbols.get(id(node)) if self._model is not None else None
            kind = sampler_type(symbol.type) if isinstance(symbol, Symbol) else "sampler2D"
            return ", ".join(f"{kind} {node.name}_{s}" for s in self._textures[node.name]) \
                or f"{kind} {node.name}_texel"
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if isinstance(symbol, Symbol) and isinstance(symbol.type, T.SamplerType):
            raise GlslError(f"the sampler parameter '{node.name}' (GLSL samples a texture "
                            "through a combined sampler; the surface backend prints no "
                            "copies per sampler)", node)
        return " ".join([*_param_qualifiers(node.modifiers), self.type_spec(node.type),
                         self.name(node.name)]) + self.dims(node.array_dims)

    # ------------------------------------------------------------ statements

    # Declarations, pragmas (none in GLSL), loops declaring their counter and writes to
    # several matrix elements have GLSL rules; the other statements print as C.
    STMT_RULES = {ast.DeclStmt: "_glsl_decl_stmt", ast.Pragma: "_no_lines",
                  ast.For: "_glsl_for", ast.ExprStmt: "_glsl_expr_stmt"}

    def _glsl_decl_stmt(self, node: ast.DeclStmt, depth: int) -> list[str]:
        return self._var_lines(node.decl, depth, top=False)

    def _no_lines(self, node: ast.Stmt, depth: int) -> list[str]:
        return []

    def _glsl_for(self, node: ast.For, depth: int) -> list[str]:
        if not isinstance(node.init, ast.VarDecl):
            return self._c_for(node, depth)
        init = self._var_lines(node.init, 0, top=False)[0].rstrip(";")
        pad = self.indent * depth
        cond = self.expr(node.cond) if node.cond is not None else ""
        step = self.expr(node.step) if node.step is not None else ""
        return [f"{pad}for ({init}; {cond}; {step})"] + self.body(node.body, depth)

    def _glsl_expr_stmt(self, node: ast.ExprStmt, depth: int) -> list[str]:
        if isinstance(node.expr, ast.Assign) and self._is_matrix_swizzle_write(node.expr):
            return self._matrix_swizzle_write(node.expr, depth)
        return self._c_expr_stmt(node, depth)

    def _is_matrix_swizzle_write(self, node: ast.Assign) -> bool:
        """`m._11_22 = v`: a write to more than one element of a matrix."""
        target = node.target
        return isinstance(target, ast.Member) and isinstance(
            self._hlsl_type(target.object), T.MatrixType) and target.name.count("_") > 1

    def _matrix_swizzle_write(self, node: ast.Assign, depth: int) -> list[str]:
        """`m._11_22 = v` (or `op=`), which GLSL cannot write at once: `v` evaluated once
        into a block's temporary, then one write per element."""
        target = node.target
        assert isinstance(target, ast.Member)
        _pure_target(target.object, f"a write to the matrix swizzle '.{target.name}'")
        t = self._type(node.value)
        if t is None:
            raise GlslError(f"the value written to the matrix swizzle '.{target.name}'", node)
        elements = self._matrix_elements(target)
        row = _whole_row(elements, self._hlsl_type(target.object))
        if row is not None:  # `m._21_22_23` of a float2x3 is GLSL's column `m[1]`
            return [f"{self.indent * depth}{row} {node.op} {self.expr(node.value, ASSIGN)};"]
        value = self.expr(node.value, ASSIGN)
        temp = fresh_name("swizzled", [value, *elements])
        parts = [f"{temp}.{'xyzw'[i]}" if isinstance(t, T.VectorType) and t.size > 1 else temp
                 for i in range(len(elements))]
        pad, inner = self.indent * depth, self.indent * (depth + 1)
        return [pad + "{", f"{inner}{glsl_type(t)} {temp} = {value};",
                *(f"{inner}{element} {node.op} {part};" for element, part in zip(
                    elements, parts, strict=True)), pad + "}"]

    # ------------------------------------------------------------ expressions

    # Each node type's GLSL rules are a method of their own (Comma and Postfix print as C).
    EXPR_RULES = {ast.Literal: "_literal", ast.Identifier: "_identifier", ast.Index: "_index",
                  ast.Member: "_member_access", ast.Convert: "_convert", ast.Cast: "_cast",
                  ast.Construct: "_construct", ast.Binary: "_binary", ast.Assign: "_assign",
                  ast.Unary: "_unary", ast.Conditional: "_conditional", ast.Call: "_call",
                  ast.MethodCall: "_method"}

    def _literal(self, node: ast.Literal) -> str:
        text = node.text
        if node.kind == "int":
            return _int_literal(node)
        if node.kind == "float":
            text = text.rstrip("hH")
            if text.isdigit():  # `2h`: GLSL reads a float only with a point or an exponent
                text += ".0"
            elif text[-1] in "fF" and text[:-1].isdigit():  # `10f`
                text = f"{text[:-1]}.0{text[-1]}"
            if text.lower().endswith("l") and not text.lower().endswith("lf"):
                text = text[:-1] + "lf"
        return text

    def _identifier(self, node: ast.Identifier) -> str:
        """A name; a cbuffer member is read from its registers (a struct one field by
        field)."""
        member = self._member(node)
        if member is None:
            return self.name(node.name)
        if _holds_struct(member.packed.type):
            return self._read_located(_located(member), node)
        return self.read_text(member, None)

    def _index(self, node: ast.Index) -> str:
        located = self._structured_read(node)
        if located is not None:
            return self._read_located(located, node)
        if self._whole_row(node):
            return self.expr(node.object)
        if isinstance(node.object, ast.Index):
            nested = self._nested_cbuffer_element(node)
            if nested is not None:
                return nested
        if isinstance(node.object, ast.Identifier):
            member = self._member(node.object)
            if member is not None:
                return self.read_text(member, self.expr(node.index))
        integral = self._integral_index(node.index)
        if integral is not None:
            return f"{self.object(node.object)}[{integral}]"
        return self._c_index(node)

    def _nested_cbuffer_element(self, node: ast.Index) -> str | None:
        """`a[i][j]` of a cbuffer array of arrays: read from the register each index times
        its sub-array's stride in registers adds up to (every element starts a register)."""
        indexes = []
        inner: ast.Expr = node
        while isinstance(inner, ast.Index):
            indexes.append(inner.index)
            inner = inner.object
        member = self._member(inner) if isinstance(inner, ast.Identifier) else None
        if member is None:
            return None
        packed = member.packed
        t, terms = packed.type, [str(packed.offset // 16)]
        for index in reversed(indexes):
            if not isinstance(t, T.ArrayType):
                return None  # an element of a vector or matrix: its object is an element here
            stride = -(-type_size(t.element, packed.row_major) // 16)
            text = f"int({self.expr(index, ASSIGN)})"
            terms.append(f"{stride} * {text}" if stride != 1 else text)
            t = t.element
        return self._read_located(_Located(member.array, " + ".join(terms),
                                           packed.offset % 16 // 4, t, packed.row_major), node)

    def _integral_index(self, index: ast.Expr) -> str | None:
        """`int(i)` for a float or bool index (HLSL truncates it; GLSL wants an integer),
        None for an integer one."""
        t = self._type(index)
        scalar = T.scalar_of(t) if t is not None else None
        if scalar is not None and scalar.kind in ("float", "bool"):
            return f"int({self.expr(index)})"
        return None

    def _member_access(self, node: ast.Member) -> str:
        owner = self._hlsl_type(node.object)
        if owner.__class__ is T.VectorType or owner.__class__ is T.ScalarType:
            # a swizzle (the commonest member): a vector is no struct to read field by field
            # from a cbuffer's registers, no matrix, and its components keep their names
            return f"{self.object(node.object)}.{node.name}"
        located = self._structured_read(node)
        if located is not None:
            return self._read_located(located, node)
        if isinstance(owner, T.MatrixType):
            return self._matrix_swizzle(node)
        return self._field_access(node)

    def _field_access(self, node: ast.Member) -> str:
        """`s.f` of a struct (the plain printer refuses a resource member here)."""
        return f"{self.object(node.object)}.{self._field(node)}"

    def _construct(self, node: ast.Construct) -> str:
        return f"{self.type_spec(node.type)}({self.args(node.args)})"

    def _assign(self, node: ast.Assign) -> str:
        if self._is_matrix_swizzle_write(node):
            raise GlslError("a write to a matrix swizzle used as a value (GLSL writes its "
                            "elements one statement each)", node)
        if node.op in ("*=", "&=", "|=", "^="):
            special = self._compound(node)
            if special is not None:
                return special
        return self._c_assign(node)

    def _unary(self, node: ast.Unary) -> str:
        if node.op == "!" and self._is_vector(node.operand):
            return f"not({self.expr(node.operand)})"
        return self._c_unary(node)

    def _conditional(self, node: ast.Conditional) -> str:
        if self._is_vector(node.cond):
            return self._select(node)
        return self._c_conditional(node)

    def _matrix_swizzle(self, node: ast.Member) -> str:
        elements = self._matrix_elements(node)
        if len(elements) == 1:
            return elements[0]
        t = self._type(node)
        if t is None:
            raise GlslError(f"the matrix swizzle '.{node.name}'", node)
        return f"{glsl_type(t)}({', '.join(elements)})"

    def _matrix_elements(self, node: ast.Member) -> list[str]:
        """`m._m01_m10` (zero-based) or `m._12_21` (one-based): HLSL element (r, c) is
        `m[r][c]` in GLSL too, since GLSL column r holds HLSL row r."""
        match = re.fullmatch(r"(?:_m[0-3][0-3])+|(?:_[1-4][1-4])+", node.name)
        if match is None:
            raise GlslError(f"the matrix member '.{node.name}'", node)
        zero_based = node.name.startswith("_m")
        digits = [(int(r) - (not zero_based), int(c) - (not zero_based))
                  for r, c in re.findall(r"_m?([0-9])([0-9])", node.name)]
        base = self.object(node.object)
        matrix = self._hlsl_type(node.object)
        if degenerate(matrix):  # a vector in GLSL: element (r, c) is component r + c
            elements = [base if matrix.rows == matrix.cols else f"{base}[{r + c}]"
                        for r, c in digits]
        else:
            elements = [f"{base}[{r}][{c}]" for r, c in digits]
        return elements

    def _whole_row(self, node: ast.Index) -> bool:
        """`m[0]` of a one-row matrix is the whole GLSL vector; `v[0]` of a one-component
        vector (a GLSL scalar) is the scalar.  Another index is out of range in HLSL."""
        t = self._hlsl_type(node.object)
        one_row = isinstance(t, T.MatrixType) and t.rows == 1
        one = isinstance(t, T.ScalarType) or isinstance(t, T.VectorType) and t.size == 1
        if not (one_row or one):
            return False
        if not (isinstance(node.index, ast.Literal) and node.index.text.rstrip("uUlL") == "0"):
            raise GlslError(f"an index other than a literal 0 into a '{t}'", node)
        return True

    def _field(self, node: ast.Member) -> str:
        owner = self._type(node.object)
        return self.name(node.name) if isinstance(owner, T.StructType) else node.name

    def _select(self, node: ast.Conditional) -> str:
        """A vector condition selects per component: `mix(else, then, cond)`, a scalar arm
        splatted to the condition's size (HLSL broadcasts it; GLSL's mix does not)."""
        size = self._type(node.cond).size

        def arm(expr: ast.Expr) -> str:
            text = self.expr(expr, ASSIGN)
            t = self._type(expr)
            if isinstance(t, T.ScalarType):
                return f"{glsl_type(T.VectorType(t, size))}({text})"
            return text

        return f"mix({arm(node.else_)}, {arm(node.then)}, {self.expr(node.cond, ASSIGN)})"

    def _is_vector(self, node: ast.Expr) -> bool:
        t = self._type(node)
        return isinstance(t, T.VectorType) and t.size > 1

    def _member(self, node: ast.Identifier) -> CBufferMember | None:
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if isinstance(symbol, Symbol) and symbol.kind == "uniform":
            return self.members.get(symbol.name)
        return None

    def _structured_read(self, node: ast.Expr) -> _Located | None:
        """Where a read of a cbuffer struct or struct array (or a part of one) lives, if
        `node` is one: member, index and field chains become register arithmetic."""
        if isinstance(node, ast.Identifier):
            member = self._member(node)
            if member is None or not _holds_struct(member.packed.type):
                return None
            return _located(member)
        if isinstance(node, ast.Index):
            inner = self._structured_read(node.object)
            if inner is None or not isinstance(inner.type, T.ArrayType):
                return None
            stride = -(-type_size(inner.type.element, inner.row_major) // 16)
            step = f"int({self.expr(node.index)})"
            register = f"{inner.register} + {step}" if stride == 1 else \
                f"{inner.register} + {stride} * {step}"
            return _Located(inner.array, register, 0, inner.type.element, inner.row_major)
        if isinstance(node, ast.Member):
            inner = self._structured_read(node.object)
            if inner is None or not isinstance(inner.type, T.StructType):
                return None
            field = self._packed_struct(inner.type, inner.row_major)[1].get(node.name)
            if field is None:
                return None
            offset = inner.component * 4 + field.offset
            register = f"{inner.register} + {offset // 16}" if offset // 16 else inner.register
            return _Located(inner.array, register, offset % 16 // 4, field.type, inner.row_major)
        return None

    def _packed_struct(self, t: T.StructType, row_major: bool
                       ) -> tuple[tuple[PackedMember, ...], dict[str, PackedMember]]:
        """A cbuffer struct's fields where fxc packs them (in order, and by name), worked
        out once per printer and matrix order: every read of a field, or of the whole
        struct, asks (by the type's identity: hashing a struct type hashes its fields)."""
        key = (id(t), row_major)
        known = self._packed_structs.get(key)
        if known is None or known[0] is not t:
            members = pack_cbuffer([(n, f, row_major) for n, f in t.fields]).members
            known = self._packed_structs[key] = (t, members, {m.name: m for m in members})
        return known[1], known[2]

    def _read_located(self, located: _Located, node: ast.Node | None) -> str:
        t = located.type
        if isinstance(t, T.ArrayType):  # whole: every element, each from its registers
            stride = -(-type_size(t.element, located.row_major) // 16)
            items = ", ".join(self._read_located(_Located(
                located.array, f"{located.register} + {stride * i}" if i else located.register,
                0, t.element, located.row_major), node) for i in range(t.size or 0))
            element = t.element.name if isinstance(t.element, T.StructType) else \
                glsl_type(t.element)
            return f"{element}[{t.size}]({items})"
        if isinstance(t, T.StructType):
            parts = []
            for field in self._packed_struct(t, located.row_major)[0]:
                offset = located.component * 4 + field.offset
                register = f"{located.register} + {offset // 16}" if offset // 16 else \
                    located.register
                parts.append(self._read_located(_Located(
                    located.array, register, offset % 16 // 4, field.type, located.row_major),
                    node))
            return f"{t.name}({', '.join(parts)})"
        return self._read(located.array, located.register, located.component, t,
                          located.row_major)

    def read_text(self, member: CBufferMember, index: str | None) -> str:
        """GLSL reading a cbuffer member (element `index` of an array) from its registers."""
        packed = member.packed
        t = packed.type
        register = packed.offset // 16
        component = packed.offset % 16 // 4
        if isinstance(t, T.ArrayType):
            if index is None:  # used whole (passed on, copied): every element's registers
                return self._read_located(_Located(member.array, str(register), component, t,
                                                   packed.row_major), None)
            element = t.element
            stride = (packed.array_stride or 16) // 16
            base = f"{register} + {stride} * int({index})" if stride != 1 else \
                f"{register} + int({index})"
            if isinstance(element, T.ArrayType):  # a sub-array: its elements, one by one
                return self._read_located(_Located(member.array, base, component, element,
                                                   packed.row_major), None)
            return self._read(member.array, base, component, element, packed.row_major)
        if index is not None and isinstance(t, T.MatrixType) and t.rows == 1:
            raise GlslError(f"an index into the one-row matrix '{packed.name}'")
        if index is not None and isinstance(t, T.VectorType):
            return self._read_element(member.array, register, component, t, index)
        if index is not None:
            return f"{self._read(member.array, str(register), component, t, packed.row_major)}" \
                f"[{index}]"
        return self._read(member.array, str(register), component, t, packed.row_major)

    def _read_element(self, array: str, register: int, component: int, t: T.VectorType,
                      index: str) -> str:
        """Element `index` of a vector member: a constant index reads its one component; a
        variable one indexes the register from `.x` — Mesa reads `v.zw[0]` as `v.x`."""
        constant = re.fullmatch(r"(\d+)[uU]?", index)
        if constant is not None:
            return self._read(array, str(register), component + int(constant.group(1)),
                              t.scalar, False)
        if component == 0:
            return f"{self._read(array, str(register), 0, t, False)}[{index}]"
        whole = T.VectorType(t.scalar, component + t.size)
        return f"{self._read(array, str(register), 0, whole, False)}[{component} + int({index})]"

    def _read(self, array: str, register: str, component: int, t: T.Type,
              row_major: bool) -> str:
        if isinstance(t, T.MatrixType):
            vectors = t.rows if row_major else t.cols
            size = t.cols if row_major else t.rows
            swizzle = "xyzw"[:size]
            parts = ", ".join(f"{array}[{register} + {i}].{swizzle}" if i else
                              f"{array}[{register}].{swizzle}" for i in range(vectors))
            if degenerate(t) and t.scalar.kind != "float":
                raise GlslError(f"the cbuffer member of type '{t}'")
            if row_major or degenerate(t):  # registers are HLSL rows: GLSL columns directly;
                return f"{glsl_type(t)}({parts})"  # or a vector's elements in HLSL's order
            flipped = T.MatrixType(t.scalar, t.cols, t.rows)
            return f"transpose({glsl_type(flipped)}({parts}))"
        size = t.size if isinstance(t, T.VectorType) else 1
        value = f"{array}[{register}].{'xyzw'[component:component + size]}"
        scalar = T.scalar_of(t)
        kind = scalar.kind if scalar is not None else "float"
        if kind == "int":
            return f"floatBitsToInt({value})"
        if kind == "uint":
            return f"floatBitsToUint({value})"
        if kind == "bool":
            zero = "0u" if size == 1 else f"uvec{size}(0u)"
            return (f"(floatBitsToUint({value}) != {zero})" if size == 1 else
                    f"notEqual(floatBitsToUint({value}), {zero})")
        return value

    def _convert(self, node: ast.Convert) -> str:
        source, target = self._type(node.operand), node.type
        if node.kind == "truncate" and isinstance(source, T.VectorType) and \
                isinstance(target, T.VectorType) and source.scalar == target.scalar:
            return f"{self.object(node.operand)}.{'xyzw'[:target.size]}"
        if node.kind == "truncate" and isinstance(target, T.ScalarType) and \
                isinstance(source, T.VectorType):
            value = f"{self.object(node.operand)}.x"
            return value if source.scalar == target else f"{glsl_type(target)}({value})"
        # after the swizzles, which print the operand as an object: printed before them, a
        # chain of truncations printed each operand twice
        inner = self.expr(node.operand, ASSIGN)
        if isinstance(target, T.MatrixType) and (isinstance(source, T.ScalarType) or isinstance(
                source, T.VectorType) and source.size == 1):
            # HLSL splats a scalar over every element; GLSL's mat(s) fills the diagonal only
            if degenerate(target):
                return f"{glsl_type(target)}({inner})"
            zero = "0.0lf" if target.scalar.name in _DOUBLES else "0.0"
            scalar = glsl_type(target.scalar)
            value = inner if glsl_type(source) == scalar else f"{scalar}({inner})"
            return f"({glsl_type(target)}({zero}) + {value})"
        return f"{glsl_type(target)}({inner})"

    def _cast(self, node: ast.Cast) -> str:
        target = self._type(node)
        if isinstance(target, T.StructType):
            if isinstance(node.operand, ast.Literal) and node.operand.text.rstrip("fFhHuUlL") \
                    in ("0", "0.0", "0."):
                return self._zero(target)
            raise GlslError(f"cast to struct '{target.name}' from a non-zero value")
        if target is None:
            raise GlslError("untyped cast")
        source = self._type(node.operand)
        if isinstance(target, T.MatrixType) and (isinstance(source, T.ScalarType) or
                                                 isinstance(source, T.VectorType) and
                                                 source.size == 1):
            return self._convert(ast.Convert("splat", target, node.operand, span=node.span))
        return f"{glsl_type(target)}({self.expr(node.operand, ASSIGN)})"

    def _zero(self, t: T.Type) -> str:
        if isinstance(t, T.StructType):
            fields = self.struct_fields.get(t.name)
            if fields is None:
                fields = [ft for _, ft in t.fields] or [T.INT]  # an empty struct's placeholder
            return f"{t.name}({', '.join(self._zero(f) for f in fields)})"
        if isinstance(t, T.ArrayType):
            items = ", ".join([self._zero(t.element)] * (t.size or 1))
            return f"{glsl_type(t.element)}[{t.size}]({items})"
        zero = {"bool": "false", "int": "0", "uint": "0u"}.get(
            T.scalar_of(t).kind if T.scalar_of(t) else "float", "0.0")
        return f"{glsl_type(t)}({zero})" if not isinstance(t, T.ScalarType) else zero

    def _binary(self, node: ast.Binary) -> str:
        if node.op in _AS_C:
            return self._c_binary(node)
        left, right = self._type(node.left), self._type(node.right)
        vector = isinstance(left, T.VectorType) and left.size > 1 or \
            isinstance(right, T.VectorType) and right.size > 1
        if node.op in _COMPARE and _any_matrix(left, right):
            raise GlslError(f"comparing matrices with '{node.op}' (it gives a bool matrix, "
                            "which GLSL does not have)", node)
        if node.op in _COMPARE and vector:
            return f"{_COMPARE[node.op]}({self.expr(node.left, ASSIGN)}, " \
                f"{self.expr(node.right, ASSIGN)})"
        if node.op in ("&&", "||") and vector:
            size = max(t.size if isinstance(t, T.VectorType) else 1 for t in (left, right))
            op = "&" if node.op == "&&" else "|"  # HLSL evaluates both sides of vectors
            return (f"bvec{size}(uvec{size}({self.expr(node.left, ASSIGN)}) {op} "
                    f"uvec{size}({self.expr(node.right, ASSIGN)}))")
        if node.op in ("&", "|", "^") and _is_bool(left) and _is_bool(right):
            return self._bool_bitwise(node, left, right)
        if node.op == "*" and isinstance(left, T.MatrixType) and isinstance(right, T.MatrixType):
            return f"matrixCompMult({self.expr(node.left, ASSIGN)}, " \
                f"{self.expr(node.right, ASSIGN)})"
        if node.op == "%" and T.scalar_of(left or T.UINT) is not None and \
                T.scalar_of(left or T.UINT).kind == "int":  # GLSL leaves negative % undefined
            self.helpers.add("imod")
            return f"shadergen_imod({self.expr(node.left, ASSIGN)}, " \
                f"{self.expr(node.right, ASSIGN)})"
        if node.op == "%" and T.scalar_of(left or T.INT) is not None and \
                T.scalar_of(left).kind == "float":
            self.helpers.add("fmod")
            return f"shadergen_fmod({self.expr(node.left, ASSIGN)}, " \
                f"{self.expr(node.right, ASSIGN)})"
        return self._c_binary(node)

    def _compound(self, node: ast.Assign) -> str | None:
        """`m *= x` of a matrix is component-wise in HLSL, a matrix product in GLSL; `b |= c`
        of bools has no GLSL operator."""
        target, value = self._type(node.target), self._type(node.value)
        if node.op == "*=" and isinstance(target, T.MatrixType):
            operand = node.value
            if isinstance(operand, ast.Convert) and not isinstance(
                    self._type(operand.operand), T.MatrixType | T.VectorType):
                return f"{self.expr(node.target, UNARY)} *= {self.expr(operand.operand, ASSIGN)}"
            if isinstance(value, T.MatrixType):
                _pure_target(node.target, "a matrix '*='")
                text = self.expr(node.target, UNARY)
                return f"{text} = matrixCompMult({text}, {self.expr(node.value, ASSIGN)})"
        if node.op != "*=" and _is_bool(target) and _is_bool(value):
            _pure_target(node.target, f"a bool '{node.op}'")
            text = self.expr(node.target, UNARY)
            binary = ast.Binary(node.op[0], node.target, node.value, span=node.span)
            return f"{text} = {self._bool_bitwise(binary, target, value)}"  # type: ignore
        return None

    def _bool_bitwise(self, node: ast.Binary, left: T.Type, right: T.Type) -> str:
        """HLSL's `&`, `|`, `^` on bools (GLSL has them for integers only): both sides are
        evaluated, so through uint (`&&`/`||` would skip the right side)."""
        size = max(t.size if isinstance(t, T.VectorType) else 1 for t in (left, right))
        unsigned, boolean = ("uint", "bool") if size == 1 else (f"uvec{size}", f"bvec{size}")
        return (f"{boolean}({unsigned}({self.expr(node.left, ASSIGN)}) {node.op} "
                f"{unsigned}({self.expr(node.right, ASSIGN)}))")

    def _call(self, node: ast.Call) -> str:
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        args = node.args
        if isinstance(symbol, FunctionSymbol):
            callee = self.printed_as.get(id(symbol.decl), symbol.decl)
            return f"{self.name(node.name)}({self._user_args(callee, args)})"
        name = node.name
        if name in ("mul", "transpose", "determinant") and any(
                degenerate(self._hlsl_type(a)) for a in args):
            raise GlslError(f"'{name}' of a one-row or one-column matrix", node)
        if name == "dot" or (name == "mul" and all(
                isinstance(self._type(a), T.VectorType) for a in args)):
            scalar = T.scalar_of(self._type(args[0]) or T.FLOAT)
            if scalar is not None and scalar.kind in ("int", "uint"):  # GLSL's dot: floats
                self.helpers.add("idot")
                return f"shadergen_idot({self.args(args)})"
        if name == "mul":
            a, b = args
            ta, tb = self._type(a), self._type(b)
            if isinstance(ta, T.VectorType) and isinstance(tb, T.VectorType):
                return f"dot({self.expr(a, ASSIGN)}, {self.expr(b, ASSIGN)})"
            if isinstance(ta, T.ScalarType) or isinstance(tb, T.ScalarType):
                return f"({self.expr(a, UNARY)} * {self.expr(b, UNARY)})"
            return f"({self.expr(b, UNARY)} * {self.expr(a, UNARY)})"
        if name in ("any", "all"):
            t = self._type(args[0])
            scalar = T.scalar_of(t) if t is not None else None
            if isinstance(t, T.ScalarType):
                return f"({self.expr(args[0])} != {self._zero(t)})" if t.kind != "bool" \
                    else self.expr(args[0])
            if scalar is not None and scalar.kind != "bool":
                return f"{name}(notEqual({self.expr(args[0], ASSIGN)}, {self._zero(t)}))"
        if name in ("asfloat", "asint", "asuint") and len(args) == 1:
            return self._reinterpret(node, args[0])
        if name == "mad":
            t = self._type(node)
            scalar = T.scalar_of(t) if t is not None else None
            if scalar is not None and scalar.kind != "float":
                return f"({self.expr(args[0], UNARY)} * {self.expr(args[1], UNARY)} + " \
                    f"{self.expr(args[2], UNARY)})"
        if name == "ldexp":  # HLSL's exponent is a float (GLSL's an int): x * 2^e
            return f"({self.expr(args[0], UNARY)} * exp2({self.expr(args[1], ASSIGN)}))"
        if name in _HELPERS:
            self.helpers.add(name)
            return f"{_HELPERS[name]}({self.args(args)})"
        if name in _RENAMED:
            return f"{_RENAMED[name]}({self.args(args)})"
        if name in _SAME:
            return f"{name}({self.args(args)})"
        raise GlslError(f"intrinsic '{name}' is not translated to GLSL", node)

    def _reinterpret(self, node: ast.Call, arg: ast.Expr) -> str:
        """`asfloat`, `asint`, `asuint` of one value: GLSL's bit casts between float and the
        integers, a conversion between int and uint (the same bits), nothing to the same
        type."""
        source = glsl_type(T.scalar_of(self._type(arg) or T.FLOAT) or T.FLOAT)
        result_type = self._type(node)
        target = glsl_type(T.scalar_of(result_type or T.FLOAT) or T.FLOAT)
        if source == target:
            return self.expr(arg)
        function = _BIT_CASTS.get((source, target))
        if function is None:  # int <-> uint
            return f"{glsl_type(result_type)}({self.expr(arg, ASSIGN)})"
        return f"{function}({self.expr(arg, ASSIGN)})"

    def _user_args(self, callee: ast.FunctionDecl, args: list[ast.Expr],
                   samplers: Mapping[str, str] | None = None) -> str:
        """Arguments of a user call; a texture argument becomes the combined samplers the
        callee's parameter stands for (`samplers`: the globals the callee's copy takes for
        its sampler parameters, by parameter)."""
        textures = self.texture_params(callee)
        samplers = samplers or {}
        parts = []
        missing = callee.params[len(args):]  # GLSL has no default arguments: spell them out
        if any(p.default is None for p in missing):
            raise GlslError(f"a call of '{callee.name}' that leaves out a parameter without "
                            "a default")
        args = [*args, *(p.default for p in missing)]
        for param, arg in zip(callee.params, args, strict=False):
            if isinstance(arg, ast.InitList):  # a default `{ 1, 2 }`: its type's constructor
                symbol = self.model_of(callee).symbols.get(id(param))
                if not isinstance(symbol, Symbol):
                    raise GlslError(f"cannot type the default of '{param.name}'", param)
                parts.append(self._init_list(symbol.type, arg))
                continue
            if param.name not in textures:
                parts.append(self.expr(arg, ASSIGN))
                continue
            arg = self._resolved(arg)
            if not isinstance(arg, ast.Identifier):
                raise GlslError("a texture argument that is not a named texture")
            for sampler in textures[param.name] or ["texel"]:
                if arg.name in self._textures:
                    parts.append(f"{arg.name}_{sampler}")
                elif self._shadow_param(callee, param.name, sampler):
                    parts.append(self.combined(arg.name, samplers.get(sampler, sampler),
                                               shadow=True))
                else:
                    parts.append(self.combined(arg.name, None if sampler == "texel"
                                               else samplers.get(sampler, sampler)))
        return ", ".join(parts)

    def _shadow_param(self, decl: ast.FunctionDecl, param: str, sampler: str) -> bool:
        """Whether `decl` compares with its texture parameter and `sampler` (surfaces never
        do; the plain printer says)."""
        return False

    def _combined(self, texture: str, sampler: str | None) -> str:
        if texture in self._textures:  # a texture parameter: its combined parameter
            return f"{texture}_{sampler or 'texel'}"
        return self.combined(texture, sampler)

    def _constant_offset(self, offset: ast.Expr, method: str) -> None:
        """GLSL's texel offsets are constant expressions; HLSL's loops over offsets are
        unrolled by fxc, which GLSL does not do for us."""
        for inner in ast.walk(offset):
            if isinstance(inner, ast.Identifier):
                symbol = self._model.symbols.get(id(inner)) if self._model else None
                if not (isinstance(symbol, Symbol) and symbol.const) and \
                        inner.name not in self.constants:
                    raise VaryingOffset(f"a '{method}' offset that is not a constant "
                                        f"expression (GLSL requires one; '{inner.name}' "
                                        "varies)", offset, inner.name)
            elif isinstance(inner, ast.Call | ast.MethodCall | ast.Assign | ast.Postfix):
                raise GlslError(f"a '{method}' offset that is not a constant expression", offset)

    def _narrow(self, texture: ast.Expr) -> str:
        """The swizzle that narrows a GLSL texture read (always 4 wide) to the element."""
        t = self._type(texture)
        element = t.element if isinstance(t, T.ResourceType) else None
        size = element.size if isinstance(element, T.VectorType) else \
            1 if isinstance(element, T.ScalarType) else 4
        return "" if size == 4 else "." + "xyzw"[:size]

    def _texture_element(self, node: ast.Expr) -> bool:
        """Whether `node` is an element of a global texture array (`ts[i]`)."""
        return isinstance(node, ast.Index) and isinstance(node.object, ast.Identifier) and \
            isinstance(self._hlsl_type(node.object), T.ArrayType) and \
            isinstance(self._hlsl_type(node), T.ResourceType)

    def texture_ref(self, node: ast.Expr) -> tuple[str, str]:
        """(name, GLSL index) of the texture a method reads: a named texture (no index),
        or an element of a texture array, which is that element of each of its combined
        sampler arrays (`ts[i].Sample(s, uv)` -> `texture(ts_s[i], uv)`)."""
        if isinstance(node, ast.Identifier):
            return node.name, ""
        if self._texture_element(node):
            assert isinstance(node, ast.Index) and isinstance(node.object, ast.Identifier)
            index = self._integral_index(node.index) or self.expr(node.index)
            return node.object.name, f"[{index}]"
        raise GlslError("a method call on something other than a named texture")

    def _method(self, node: ast.MethodCall) -> str:
        name, element = self.texture_ref(node.object)
        args = node.args
        method = node.method
        if method in ("Sample", "SampleLevel", "SampleGrad", "SampleBias", "Gather"):
            sampler = self._resolved(args[0])
            if not isinstance(sampler, ast.Identifier):
                raise GlslError("a sampler that is not a named global")
            combined = self._combined(name, sampler.name) + element
            # arguments after the sampler without the offset, and the offset if given
            plain = {"Sample": 1, "SampleLevel": 2, "SampleGrad": 3, "SampleBias": 2,
                     "Gather": 1}[method]
            if len(args) - 1 > plain + 1:
                raise GlslError(f"'{method}' with a clamp or status argument", node)
            rest = [self.expr(a, ASSIGN) for a in args[1:plain + 1]]
            function = {"Sample": "texture", "SampleLevel": "textureLod",
                        "SampleGrad": "textureGrad", "SampleBias": "texture",
                        "Gather": "textureGather"}[method]
            if len(args) - 1 > plain:
                offset = args[plain + 1]
                if method != "Gather":
                    self._constant_offset(offset, method)
                function += "Offset"
                if method == "SampleBias":  # GLSL: (sampler, P, offset, bias)
                    rest.insert(1, self.expr(offset, ASSIGN))
                else:
                    rest.append(self.expr(offset, ASSIGN))
            narrow = "" if method == "Gather" else self._narrow(node.object)
            return f"{function}({combined}, {', '.join(rest)}){narrow}"
        if method in ("SampleCmp", "SampleCmpLevelZero"):  # a shadow sampler: the
            sampler = self._resolved(args[0])  # reference is the last coordinate
            if not isinstance(sampler, ast.Identifier):
                raise GlslError("a sampler that is not a named global")
            combined = self._combined(name, sampler.name) + element
            coords, reference = args[1], args[2]
            t = self._type(coords)
            size = t.size if isinstance(t, T.VectorType) else 1
            point = f"vec{size + 1}({self.expr(coords, ASSIGN)}, {self.expr(reference, ASSIGN)})"
            if method == "SampleCmpLevelZero" and size <= 2:
                return f"textureLod({combined}, {point}, 0.0)"
            return f"texture({combined}, {point})"
        if method == "Load":
            combined = self._combined(name, None) + element
            location = self.expr(args[0], POSTFIX)
            t = self._type(args[0])
            size = t.size if isinstance(t, T.VectorType) else 1
            coords = "xyzw"[:size - 1]
            if len(args) > 2:
                raise GlslError("'Load' with a status argument", node)
            function, offset = "texelFetch", ""
            if len(args) == 2:
                self._constant_offset(args[1], method)
                function, offset = "texelFetchOffset", f", {self.expr(args[1], ASSIGN)}"
            return f"{function}({combined}, {location}.{coords}, " \
                f"{location}.{'xyzw'[size - 1]}{offset}){self._narrow(node.object)}"
        if method == "GetDimensions":
            combined = self._combined(name, None) + element
            outs = [self.expr(a, ASSIGN) for a in args]
            parts = []
            for index, target in enumerate(outs):
                t = self._type(args[index])
                cast = glsl_type(t) if t is not None else "uint"
                parts.append(f"{target} = {cast}(textureSize({combined}, 0)."
                             f"{'xyzw'[index]})")
            return ", ".join(parts)
        raise GlslError(f"texture method '{method}' is not translated to GLSL")


def helper_source(names: set[str]) -> str:
    """The sections of templates/glsl_helpers.glsl that `names` need, in file order."""
    return "\n\n".join(body for name, body in _helper_sections() if name in names)


@functools.cache
def _helper_sections() -> tuple[tuple[str, str], ...]:
    """(name, body) of each `//@ name` section of templates/glsl_helpers.glsl: read once
    per process (the file is shadergen's own, not the user's)."""
    text = (data_dir("templates") / "glsl_helpers.glsl").read_text(encoding="utf-8")
    sections = []
    for section in text.split("//@ ")[1:]:
        name, _, body = section.partition("\n")
        sections.append((name.strip(), body.strip()))
    return tuple(sections)


# Jinja filters the GLSL templates use (the surface frames and plain translation's)
FILTERS = (("glsl_type", glsl_type), ("glsl_name", GlslPrinter.name))


def _flat_items(init: ast.InitList) -> list[ast.Expr]:
    """A vector's or matrix's initializer items with inner braces removed: HLSL reads
    `{ { 1, 2 }, { 3, 4 } }` as the flat list of components, GLSL's constructor takes them
    (or vectors) in one argument list."""
    items: list[ast.Expr] = []
    for item in init.items:
        items += _flat_items(item) if isinstance(item, ast.InitList) else [item]
    return items
