"""HLSL Shader Model 5 intrinsic functions and resource methods, with overload resolution.

Intrinsics are described by templates ("T lerp(T, T, T) for float-like T of any
shape") that are instantiated against the argument types, the way fxc/dxc
deduce them: the component type is the promoted component of the arguments,
the shape is tried from each argument's shape.  Every instantiation is ranked
by its conversion costs (worst conversion first, then the sum), so a splat
(`lerp(float3, float3, float)`) beats a truncation; a unique best wins, a tie
is ambiguous.  Resource methods are concrete overload sets per resource kind.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from operator import itemgetter

from shadergen.semantics.types import (
    BOOL,
    DOUBLE,
    EXACT,
    FLOAT,
    INT,
    SAMPLER_KINDS,
    UINT,
    VOID,
    MatrixType,
    ResourceType,
    SamplerType,
    ScalarType,
    Type,
    VectorType,
    common_scalar,
    conversion_cost,
    make_shape,
    matrix_type,
    one_component_as_scalar,
    scalar_of,
    vector,
    vector_type,
    with_scalar,
)

__all__ = [
    "INTRINSIC_NAMES",
    "Overload",
    "Resolution",
    "is_intrinsic",
    "resolve_intrinsic",
    "resolve_method",
]


@dataclass(frozen=True)
class Overload:
    """One concrete signature: what the caller coerces arguments to and what the call yields."""

    name: str
    params: tuple[Type, ...]
    result: Type
    out_params: frozenset[int] = frozenset()
    inout_params: frozenset[int] = frozenset()   # the subset of out_params that is also read

    def signature(self) -> str:
        """`float3 lerp(float3, float3, float3)`, with `out`/`inout` marked, for diagnostics."""
        params = ", ".join(self._param(i, p) for i, p in enumerate(self.params))
        return f"{self.result} {self.name}({params})"

    def _param(self, index: int, param: Type) -> str:
        if index in self.inout_params:
            return f"inout {param}"
        return f"out {param}" if index in self.out_params else str(param)


@dataclass(frozen=True)
class Resolution:
    """The outcome of resolving one call; `candidates` feeds the diagnostic notes.

    Frozen: one resolution is shared by every call with the same argument types."""

    overload: Overload | None
    candidates: tuple[Overload, ...] = ()
    error: str | None = None


# ---------------------------------------------------------------- conversions

SAMPLER = SamplerType("SamplerState")
COMPARISON_SAMPLER = SamplerType("SamplerComparisonState")
FLOAT2, FLOAT4 = vector_type(FLOAT, 2), vector_type(FLOAT, 4)

Shape = tuple[int, "int | None"]


_squash = one_component_as_scalar


def _cost(source: Type, target: Type) -> int | None:
    """`conversion_cost`, plus sampler aliases (`sampler2D` is a `SamplerState`)."""
    if isinstance(source, SamplerType) and isinstance(target, SamplerType):
        same = SAMPLER_KINDS.get(source.kind, source.kind) == \
            SAMPLER_KINDS.get(target.kind, target.kind)
        return EXACT if same else None
    return conversion_cost(_squash(source), _squash(target))


def _arg_cost(arg: Type, param: Type, out: bool, inout: bool) -> int | None:
    """An `out` argument receives the parameter's value, so the conversion runs backwards."""
    if inout:
        forward, backward = _cost(arg, param), _cost(param, arg)
        if forward is None or backward is None:
            return None
        return max(forward, backward)
    return _cost(param, arg) if out else _cost(arg, param)


def _class(s: ScalarType) -> str:
    """Component class for template admission: double is kept apart from the other floats."""
    return "double" if s.name in ("double", "float64_t") else s.kind


def _shape(t: Type) -> Shape | None:
    t = _squash(t)
    if isinstance(t, ScalarType):
        return (1, None)
    if isinstance(t, VectorType):
        return (t.size, None)
    if isinstance(t, MatrixType):
        return (t.rows, t.cols)
    return None


def _shape_class(shape: Shape) -> str:
    size, cols = shape
    if cols is not None:
        return "m"
    return "s" if size == 1 else "v"


# ---------------------------------------------------------------- templates

_FL = frozenset({"float"})
_FLD = frozenset({"float", "double"})
_NUM = frozenset({"int", "uint", "float"})
_NUMD = _NUM | {"double"}
_ANY = _NUMD | {"bool"}
_INTS = frozenset({"int", "uint"})
_AS = frozenset({"int", "uint", "float"})

Code = str | Type
_SHAPED = frozenset({"T", "B", "I", "U", "F", "D", "Tt"})
_DERIVED = {"B": BOOL, "I": INT, "U": UINT, "F": FLOAT, "D": DOUBLE}


@dataclass(frozen=True)
class _Template:
    """A signature with one type variable T (a component class set times a shape set).

    Codes in `params`/`result`: "T"; "S" (T's component as a scalar); "B", "I",
    "U", "F", "D" (T's shape with bool/int/uint/float/double components); "Tt"
    (T transposed); or a concrete `Type`.
    """

    params: tuple[Code, ...]
    result: Code
    comps: frozenset[str] = _FL
    shapes: str = "svm"
    default: ScalarType = FLOAT
    out: frozenset[int] = frozenset()
    inout: frozenset[int] = frozenset()
    strict: bool = False
    square: bool = False
    comp_from: tuple[int, ...] | None = None

    @property
    def arity(self) -> int:
        return len(self.params)

    @property
    def generic(self) -> bool:
        return any(isinstance(c, str) for c in (*self.params, self.result))

    def cost(self, overload: Overload, args: Sequence[Type]) -> list[int | None]:
        return [_arg_cost(a, p, i in self.out, i in self.inout)
                for i, (a, p) in enumerate(zip(args, overload.params, strict=True))]

    def instantiate(self, name: str, args: Sequence[Type]) -> list[Overload]:
        """The instantiations worth trying for these arguments (one per argument shape)."""
        if not self.generic:
            return [self.build(name, FLOAT)]
        positions = self.comp_from if self.comp_from is not None else [
            i for i, c in enumerate(self.params) if c in ("T", "S")]
        component = self.component([args[i] for i in positions])
        if component is None:
            return []
        shaped = [args[i] for i, c in enumerate(self.params) if c in _SHAPED]
        return [self.build(name, make_shape(component, s)) for s in self.shapes_for(shaped)]

    def hint(self, name: str, args: Sequence[Type]) -> list[Overload]:
        """Instantiations for a diagnostic when the arity is wrong: shapes from any argument."""
        if not self.generic:
            return [self.build(name, FLOAT)]
        component = self.component(args) or self.default
        shapes = self.shapes_for(args) or [self.default_shape()]
        return [self.build(name, make_shape(component, s)) for s in shapes]

    def component(self, args: Sequence[Type]) -> ScalarType | None:
        scalars = [s for s in (scalar_of(_squash(a)) for a in args) if s is not None]
        if not scalars:
            return None
        promoted = scalars[0]
        for s in scalars[1:]:
            promoted = common_scalar(promoted, s)
        kind = _class(promoted)
        if kind in self.comps:
            return promoted
        if self.strict:
            return None
        if kind == "double" and "float" in self.comps:
            return FLOAT
        if kind == "bool" and "int" in self.comps:
            return INT
        return self.default

    def shapes_for(self, args: Sequence[Type]) -> list[Shape]:
        found: list[Shape] = []
        for arg in args:
            shape = _shape(arg)
            if shape is None:
                continue
            for s in self.admit(shape):
                if s not in found:
                    found.append(s)
        return found

    def admit(self, shape: Shape) -> list[Shape]:
        """The shape itself if T may take it, else the admitted shapes with as many components."""
        if self.allowed(shape):
            return [shape]
        size, cols = shape
        count = size * (cols or 1)
        options: list[Shape] = [(count, None)] if count <= 4 else []
        options += [(r, c) for r in range(1, 5) for c in range(1, 5) if r * c == count]
        return [s for s in options if self.allowed(s)]

    def allowed(self, shape: Shape) -> bool:
        if _shape_class(shape) not in self.shapes:
            return False
        return not self.square or shape[1] is None or shape[0] == shape[1]

    def default_shape(self) -> Shape:
        for shape in ((1, None), (4, None), (4, 4)):
            if self.allowed(shape):
                return shape
        return (4, 4)

    def build(self, name: str, t: Type) -> Overload:
        params = tuple(self.subst(c, t) for c in self.params)
        return Overload(name, params, self.subst(self.result, t), self.out | self.inout,
                        self.inout)

    @staticmethod
    def subst(code: Code, t: Type) -> Type:
        if isinstance(code, Type):
            return code
        if code == "T":
            return t
        if code == "S":
            scalar = scalar_of(t)
            assert scalar is not None
            return scalar
        if code == "Tt":
            return matrix_type(t.scalar, t.cols, t.rows) if isinstance(t, MatrixType) else t
        return with_scalar(t, _DERIVED[code])


class _Mul:
    """`mul`: nine shape forms, chosen by the argument kinds; matrix inner dimensions match."""

    arity = 2
    out: frozenset[int] = frozenset()
    inout: frozenset[int] = frozenset()

    def cost(self, overload: Overload, args: Sequence[Type]) -> list[int | None]:
        return [_cost(a, p) for a, p in zip(args, overload.params, strict=True)]

    def instantiate(self, name: str, args: Sequence[Type]) -> list[Overload]:
        a, b = (_squash(x) for x in args)
        scalar_a, scalar_b = scalar_of(a), scalar_of(b)
        if scalar_a is None or scalar_b is None:
            return []
        component = _Template((), "T", comps=_NUMD, default=FLOAT).component([a, b])
        assert component is not None
        return [Overload(name, (pa, pb), r) for pa, pb, r in self.forms(a, b, component)]

    @staticmethod
    def forms(a: Type, b: Type, s: ScalarType) -> list[tuple[Type, Type, Type]]:
        if isinstance(a, ScalarType):
            if isinstance(b, ScalarType):
                return [(s, s, s)]
            shaped = with_scalar(b, s)
            return [(s, shaped, shaped)]
        if isinstance(b, ScalarType):
            shaped = with_scalar(a, s)
            return [(shaped, s, shaped)]
        if isinstance(a, VectorType) and isinstance(b, VectorType):
            sizes = sorted({a.size, b.size})
            return [(vector_type(s, n), vector_type(s, n), s) for n in sizes]
        if isinstance(a, VectorType) and isinstance(b, MatrixType):
            forms = [(vector(s, b.rows), with_scalar(b, s), vector(s, b.cols))]
            if a.size < b.rows:  # the matrix's extra rows are truncated (a warning in fxc)
                forms.append((a if a.scalar == s else with_scalar(a, s),
                              matrix_type(s, a.size, b.cols), vector(s, b.cols)))
            return forms
        if isinstance(a, MatrixType) and isinstance(b, VectorType):
            forms = [(with_scalar(a, s), vector(s, a.cols), vector(s, a.rows))]
            if b.size < a.cols:  # the matrix's extra columns are truncated
                forms.append((matrix_type(s, a.rows, b.size),
                              b if b.scalar == s else with_scalar(b, s), vector(s, a.rows)))
            return forms
        if isinstance(a, MatrixType) and isinstance(b, MatrixType) and a.cols == b.rows:
            return [(with_scalar(a, s), with_scalar(b, s), matrix_type(s, a.rows, b.cols))]
        return []

    def hint(self, name: str, args: Sequence[Type]) -> list[Overload]:
        f4, m4 = FLOAT4, matrix_type(FLOAT, 4, 4)
        shapes = [(FLOAT, FLOAT, FLOAT), (f4, m4, f4), (m4, f4, f4), (m4, m4, m4), (f4, f4, FLOAT),
                  (FLOAT, f4, f4), (f4, FLOAT, f4), (FLOAT, m4, m4), (m4, FLOAT, m4)]
        return [Overload(name, (pa, pb), r) for pa, pb, r in shapes]


def _t(params: str | tuple[Code, ...], result: Code, **options: object) -> _Template:
    """Shorthand: params as a space-separated code string or a tuple of codes/types."""
    codes = tuple(params.split()) if isinstance(params, str) else params
    return _Template(codes, result, **options)  # type: ignore[arg-type]


def _outs(*indices: int) -> frozenset[int]:
    return frozenset(indices)


_UNARY_FLOAT = (
    "acos", "asin", "atan", "ceil", "cos", "cosh", "ddx", "ddy", "ddx_coarse", "ddy_coarse",
    "ddx_fine", "ddy_fine", "degrees", "exp", "exp2", "floor", "frac", "fwidth", "log", "log10",
    "log2", "radians", "round", "rsqrt", "sin", "sinh", "sqrt", "tan", "tanh", "trunc",
)


def _intrinsic_table() -> dict[str, list[_Template | _Mul]]:
    table: dict[str, list[_Template | _Mul]] = {}
    for name in _UNARY_FLOAT:
        table[name] = [_t("T", "T")]
    for name in ("rcp", "saturate"):
        table[name] = [_t("T", "T", comps=_FLD)]
    table["abs"] = [_t("T", "T", comps=_NUMD)]
    table["sign"] = [_t("T", "I", comps=_NUMD)]
    for name in ("atan2", "fmod", "pow", "step", "ldexp"):
        table[name] = [_t("T T", "T")]
    for name in ("min", "max"):
        table[name] = [_t("T T", "T", comps=_NUMD)]
    table["clamp"] = [_t("T T T", "T", comps=_NUMD)]
    table["mad"] = [_t("T T T", "T", comps=_NUMD)]
    table["fma"] = [_t("T T T", "T", comps=frozenset({"double"}), strict=True)]
    for name in ("lerp", "smoothstep"):
        table[name] = [_t("T T T", "T")]
    table["clip"] = [_t("T", VOID)]
    table["sincos"] = [_t("T T T", VOID, out=_outs(1, 2))]
    for name in ("modf", "frexp"):
        table[name] = [_t("T T", "T", out=_outs(1))]
    for name in ("isfinite", "isinf", "isnan"):
        table[name] = [_t("T", "B")]
    for name in ("all", "any"):
        table[name] = [_t("T", BOOL, comps=_ANY)]
    table["asfloat"] = [_t("T", "F", comps=_AS, strict=True)]
    table["asint"] = [_t("T", "I", comps=_AS, strict=True)]
    table["asuint"] = [_t("T", "U", comps=_AS, strict=True),
                       _t("T U U", VOID, comps=frozenset({"double"}), shapes="sv", strict=True,
                          out=_outs(1, 2), comp_from=(0,))]
    table["asdouble"] = [_t("T T", "D", comps=frozenset({"uint"}), default=UINT, shapes="sv")]
    for name in ("countbits", "reversebits", "firstbithigh", "firstbitlow"):
        table[name] = [_t("T", "U", comps=_INTS, shapes="sv", strict=True)]
    table["f16tof32"] = [_t("T", "F", comps=frozenset({"uint"}), default=UINT, shapes="sv")]
    table["f32tof16"] = [_t("T", "U", shapes="sv")]
    table["dot"] = [_t("T T", "S", comps=_NUMD, shapes="sv")]
    table["length"] = [_t("T", "S", shapes="sv")]
    table["distance"] = [_t("T T", "S", shapes="sv")]
    table["normalize"] = [_t("T", "T", shapes="sv")]
    table["reflect"] = [_t("T T", "T", shapes="sv")]
    table["refract"] = [_t("T T S", "T", shapes="sv")]
    table["faceforward"] = [_t("T T T", "T", shapes="sv")]
    float3 = vector_type(FLOAT, 3)
    table["cross"] = [_t((float3, float3), float3)]
    table["lit"] = [_t((FLOAT, FLOAT, FLOAT), FLOAT4)]
    table["dst"] = [_t((FLOAT4, FLOAT4), FLOAT4)]
    table["D3DCOLORtoUBYTE4"] = [_t((FLOAT4,), vector_type(INT, 4))]
    table["msad4"] = [_t((UINT, vector_type(UINT, 2), vector_type(UINT, 4)), vector_type(UINT, 4))]
    table["determinant"] = [_t("T", "S", shapes="m", square=True)]
    table["transpose"] = [_t("T", "Tt", comps=_ANY, shapes="m")]
    table["mul"] = [_Mul()]
    table["EvaluateAttributeAtCentroid"] = [_t("T", "T", comps=_NUM)]
    table["EvaluateAttributeAtSample"] = [_t(("T", UINT), "T", comps=_NUM)]
    table["EvaluateAttributeSnapped"] = [_t(("T", vector_type(INT, 2)), "T", comps=_NUM)]
    table["GetRenderTargetSampleCount"] = [_t((), UINT)]
    table["GetRenderTargetSamplePosition"] = [_t((INT,), FLOAT2)]
    for name in ("GroupMemoryBarrier", "GroupMemoryBarrierWithGroupSync", "DeviceMemoryBarrier",
                 "DeviceMemoryBarrierWithGroupSync", "AllMemoryBarrier",
                 "AllMemoryBarrierWithGroupSync"):
        table[name] = [_t((), VOID)]
    atomic = {"comps": _INTS, "shapes": "s", "strict": True, "inout": _outs(0),
              "comp_from": (0,)}
    for op in ("Add", "And", "Or", "Xor", "Min", "Max"):
        table[f"Interlocked{op}"] = [_t("T T", VOID, **atomic),
                                     _t("T T T", VOID, out=_outs(2), **atomic)]
    table["InterlockedExchange"] = [_t("T T T", VOID, out=_outs(2), **atomic)]
    table["InterlockedCompareExchange"] = [_t("T T T T", VOID, out=_outs(3), **atomic)]
    table["InterlockedCompareStore"] = [_t("T T T", VOID, **atomic)]
    _wave_intrinsics(table)
    return table


def _wave_intrinsics(table: dict[str, list[_Template | _Mul]]) -> None:
    """Shader Model 6 wave and quad operations (glslang reads them as subgroup operations)."""
    for name in ("WaveGetLaneIndex", "WaveGetLaneCount"):
        table[name] = [_t((), UINT)]
    table["WaveIsFirstLane"] = [_t((), BOOL)]
    for name in ("WaveActiveAnyTrue", "WaveActiveAllTrue"):
        table[name] = [_t((BOOL,), BOOL)]
    table["WaveActiveBallot"] = [_t((BOOL,), vector_type(UINT, 4))]
    for name in ("WaveActiveCountBits", "WavePrefixCountBits"):
        table[name] = [_t((BOOL,), UINT)]
    table["WaveActiveAllEqual"] = [_t("T", "B", comps=_ANY)]
    for name in ("WaveActiveSum", "WaveActiveProduct", "WaveActiveMin", "WaveActiveMax",
                 "WavePrefixSum", "WavePrefixProduct"):
        table[name] = [_t("T", "T", comps=_NUMD)]
    for name in ("WaveActiveBitAnd", "WaveActiveBitOr", "WaveActiveBitXor"):
        table[name] = [_t("T", "T", comps=_INTS, strict=True)]
    for name in ("WaveReadLaneFirst", "QuadReadAcrossX", "QuadReadAcrossY",
                 "QuadReadAcrossDiagonal"):
        table[name] = [_t("T", "T", comps=_ANY)]
    for name in ("WaveReadLaneAt", "QuadReadLaneAt"):
        table[name] = [_t(("T", UINT), "T", comps=_ANY)]


_INTRINSICS = _intrinsic_table()
INTRINSIC_NAMES: frozenset[str] = frozenset(_INTRINSICS)


def is_intrinsic(name: str) -> bool:
    """Whether `name` is an HLSL intrinsic (user functions may still overload it)."""
    return name in _INTRINSICS


# ---------------------------------------------------------------- resolution

def _rank(costs: list[int | None]) -> tuple[int, int] | None:
    """Worst conversion first, then the total: a splat beats a truncation, fewer beat more."""
    if any(c is None for c in costs):
        return None
    known = [c for c in costs if c is not None]
    return (max(known, default=EXACT), sum(known))


def _choose(ranked: dict[Overload, tuple[int, int]], tried: Sequence[Overload]) -> Resolution:
    """The best of the ranked overloads, in rank order (equal ranks in the order tried), or
    no match listing `tried`.  Sorted with their ranks: hashing an overload hashes each of
    its types, and a cold resolution was mostly that."""
    if not ranked:
        return Resolution(None, tuple(tried), "no-match")
    order = sorted(ranked.items(), key=itemgetter(1))
    first = order[0][1]
    best = tuple(o for o, rank in order if rank == first)
    if len(best) > 1:
        return Resolution(None, best, "ambiguous")
    return Resolution(best[0], tuple(o for o, _ in order), None)


def _dedupe(overloads: list[Overload]) -> list[Overload]:
    return list(dict.fromkeys(overloads))


def resolve_intrinsic(name: str, args: Sequence[Type]) -> Resolution | None:
    """Pick the overload of intrinsic `name` for `args`; None when `name` is no intrinsic."""
    return _resolve_intrinsic(name, tuple(args))


@lru_cache(maxsize=4096)
def _resolve_intrinsic(name: str, args: tuple[Type, ...]) -> Resolution | None:
    """`resolve_intrinsic`, once per name and argument types in a process: a pure function
    of immutable types, and instantiating every template was a fifth of type checking."""
    templates = _INTRINSICS.get(name)
    if templates is None:
        return None
    matching = [t for t in templates if t.arity == len(args)]
    if not matching:
        hints = [o for t in templates for o in t.hint(name, args)]
        return Resolution(None, tuple(_dedupe(hints)), "arity")
    ranked: dict[Overload, tuple[int, int]] = {}
    tried: list[Overload] = []
    for template in matching:
        for overload in template.instantiate(name, args):
            tried.append(overload)
            rank = _rank(template.cost(overload, args))
            if rank is not None:
                known = ranked.get(overload)
                if known is None or rank < known:
                    ranked[overload] = rank
    if ranked:
        return _choose(ranked, ())
    if not tried:
        tried = [o for t in matching for o in t.hint(name, args)]
    return _choose(ranked, _dedupe(tried))  # the candidates a diagnostic lists, once each


def resolve_method(obj: Type, method: str, args: Sequence[Type]) -> Resolution | None:
    """Pick the overload of `obj.method(args)`; None when the type has no such method."""
    return _resolve_method(obj, method, tuple(args))


@lru_cache(maxsize=4096)
def _resolve_method(obj: Type, method: str, args: tuple[Type, ...]) -> Resolution | None:
    """`resolve_method` once per type, method and argument types (as `_resolve_intrinsic`)."""
    if not isinstance(obj, ResourceType):
        return None
    overloads = _methods(obj).get(method)
    if overloads is None:
        return None
    matching = [o for o in overloads if len(o.params) == len(args)]
    if not matching:
        return Resolution(None, tuple(overloads), "arity")
    ranked: dict[Overload, tuple[int, int]] = {}
    for overload in matching:
        costs = [_arg_cost(a, p, i in overload.out_params, False)
                 for i, (a, p) in enumerate(zip(args, overload.params, strict=True))]
        rank = _rank(costs)
        if rank is not None:
            ranked[overload] = rank
    return _choose(ranked, matching)


# ---------------------------------------------------------------- resource methods

# kind -> (coordinate components, base dimension for gradients/LOD, offset components or 0)
_TEXTURES = {
    "Texture1D": (1, 1, 1), "Texture1DArray": (2, 1, 1), "Texture2D": (2, 2, 2),
    "Texture2DArray": (3, 2, 2), "Texture3D": (3, 3, 3), "TextureCube": (3, 3, 0),
    "TextureCubeArray": (4, 3, 0),
}
_MS_TEXTURES = {"Texture2DMS": (2, 2, 2), "Texture2DMSArray": (3, 2, 2)}
_RW_TEXTURES = {"RWTexture1D": 1, "RWTexture1DArray": 2, "RWTexture2D": 2,
                "RWTexture2DArray": 3, "RWTexture3D": 3}
# GetDimensions outputs (before `levels` / `samples`) per texture kind
_DIMENSIONS = {
    "Texture1D": ("width",), "Texture1DArray": ("width", "elements"),
    "Texture2D": ("width", "height"), "Texture2DArray": ("width", "height", "elements"),
    "Texture3D": ("width", "height", "depth"), "TextureCube": ("width", "height"),
    "TextureCubeArray": ("width", "height", "elements"), "Texture2DMS": ("width", "height"),
    "Texture2DMSArray": ("width", "height", "elements"), "RWTexture1D": ("width",),
    "RWTexture1DArray": ("width", "elements"), "RWTexture2D": ("width", "height"),
    "RWTexture2DArray": ("width", "height", "elements"),
    "RWTexture3D": ("width", "height", "depth"),
}
_CMP_KINDS = frozenset({"Texture1D", "Texture1DArray", "Texture2D", "Texture2DArray",
                        "TextureCube", "TextureCubeArray"})
_GATHER_KINDS = frozenset({"Texture2D", "Texture2DArray", "TextureCube", "TextureCubeArray"})
_STRUCTURED = frozenset({"StructuredBuffer", "RWStructuredBuffer", "AppendStructuredBuffer",
                         "ConsumeStructuredBuffer"})
_STREAMS = frozenset({"PointStream", "LineStream", "TriangleStream"})
_CHANNELS = ("", "Red", "Green", "Blue", "Alpha")


def _ints(n: int) -> Type:
    return vector(INT, n)


def _floats(n: int) -> Type:
    return vector(FLOAT, n)


def _uints(n: int) -> Type:
    return vector(UINT, n)


class _MethodTable:
    """Collects the overloads of one resource type's methods, in declaration order."""

    def __init__(self) -> None:
        self.methods: dict[str, list[Overload]] = {}

    def add(self, name: str, params: Sequence[Type], result: Type,
            out: Sequence[int] = ()) -> None:
        self.methods.setdefault(name, []).append(
            Overload(name, tuple(params), result, frozenset(out)))

    def with_offset(self, name: str, params: Sequence[Type], result: Type, offset: int) -> None:
        """The plain form and, when the kind takes texel offsets, the one with an offset."""
        self.add(name, params, result)
        if offset:
            self.add(name, [*params, _ints(offset)], result)

    def dimensions(self, leading: Sequence[Type], names: int, scalar: ScalarType,
                   trailing: int = 0) -> None:
        count = len(leading) + names + trailing
        self.add("GetDimensions", [*leading, *[scalar] * (names + trailing)], VOID,
                 range(len(leading), count))


@lru_cache(maxsize=256)
def _methods(obj: ResourceType) -> dict[str, list[Overload]]:
    element = obj.element if obj.element is not None else FLOAT4
    table = _MethodTable()
    kind = obj.kind
    if kind in _TEXTURES:
        _sampled_texture(table, kind, element)
    elif kind in _MS_TEXTURES:
        coords, _, offset = _MS_TEXTURES[kind]
        dims = len(_DIMENSIONS[kind])
        table.add("Load", [_ints(coords), INT], element)
        table.add("Load", [_ints(coords), INT, _ints(offset)], element)
        table.add("GetSamplePosition", [INT], FLOAT2)
        for scalar in (UINT, FLOAT):
            table.dimensions((), dims, scalar, trailing=1)
    elif kind in _RW_TEXTURES:
        table.add("Load", [_ints(_RW_TEXTURES[kind])], element)
        for scalar in (UINT, FLOAT):
            table.dimensions((), len(_DIMENSIONS[kind]), scalar)
    elif kind in ("Buffer", "RWBuffer"):
        table.add("Load", [INT], element)
        table.dimensions((), 1, UINT)
    elif kind in _STRUCTURED:
        _structured(table, kind, element)
    elif kind in ("ByteAddressBuffer", "RWByteAddressBuffer"):
        _byte_address(table, kind)
    elif kind in _STREAMS:
        table.add("Append", [element], VOID)
        table.add("RestartStrip", [], VOID)
    return table.methods


def _sampled_texture(table: _MethodTable, kind: str, element: Type) -> None:
    coords, base, offset = _TEXTURES[kind]
    uv = _floats(coords)
    table.with_offset("Sample", [SAMPLER, uv], element, offset)
    table.with_offset("SampleLevel", [SAMPLER, uv, FLOAT], element, offset)
    table.with_offset("SampleBias", [SAMPLER, uv, FLOAT], element, offset)
    table.with_offset("SampleGrad", [SAMPLER, uv, _floats(base), _floats(base)], element, offset)
    if kind in _CMP_KINDS:
        table.with_offset("SampleCmp", [COMPARISON_SAMPLER, uv, FLOAT], FLOAT, offset)
        table.with_offset("SampleCmpLevelZero", [COMPARISON_SAMPLER, uv, FLOAT], FLOAT, offset)
    if kind in _GATHER_KINDS:
        texel = vector_type(scalar_of(element) or FLOAT, 4)
        for channel in _CHANNELS:
            table.with_offset(f"Gather{channel}", [SAMPLER, uv], texel, offset)
            table.with_offset(f"GatherCmp{channel}", [COMPARISON_SAMPLER, uv, FLOAT], FLOAT4,
                              offset)
            if channel and offset:
                four = [_ints(offset)] * 4
                table.add(f"Gather{channel}", [SAMPLER, uv, *four], texel)
                table.add(f"GatherCmp{channel}", [COMPARISON_SAMPLER, uv, FLOAT, *four], FLOAT4)
    if kind not in ("TextureCube", "TextureCubeArray"):
        table.with_offset("Load", [_ints(coords + 1)], element, offset)
    for name in ("CalculateLevelOfDetail", "CalculateLevelOfDetailUnclamped"):
        for sampler in (SAMPLER, COMPARISON_SAMPLER):
            table.add(name, [sampler, _floats(base)], FLOAT)
    names = len(_DIMENSIONS[kind])
    for scalar in (UINT, FLOAT):
        table.dimensions((), names, scalar)
        table.dimensions((UINT,), names, scalar, trailing=1)


def _structured(table: _MethodTable, kind: str, element: Type) -> None:
    if kind in ("StructuredBuffer", "RWStructuredBuffer"):
        table.add("Load", [INT], element)
    if kind == "RWStructuredBuffer":
        table.add("IncrementCounter", [], UINT)
        table.add("DecrementCounter", [], UINT)
    if kind == "AppendStructuredBuffer":
        table.add("Append", [element], VOID)
    if kind == "ConsumeStructuredBuffer":
        table.add("Consume", [], element)
    table.dimensions((), 2, UINT)


def _byte_address(table: _MethodTable, kind: str) -> None:
    for n in range(1, 5):
        suffix = str(n) if n > 1 else ""
        table.add(f"Load{suffix}", [UINT], _uints(n))
    table.dimensions((), 1, UINT)
    if kind != "RWByteAddressBuffer":
        return
    for n in range(1, 5):
        suffix = str(n) if n > 1 else ""
        table.add(f"Store{suffix}", [UINT, _uints(n)], VOID)
    for op in ("Add", "And", "Or", "Xor", "Min", "Max"):
        table.add(f"Interlocked{op}", [UINT, UINT], VOID)
        table.add(f"Interlocked{op}", [UINT, UINT, UINT], VOID, out=(2,))
    table.add("InterlockedExchange", [UINT, UINT, UINT], VOID, out=(2,))
    table.add("InterlockedCompareExchange", [UINT, UINT, UINT, UINT], VOID, out=(3,))
    table.add("InterlockedCompareStore", [UINT, UINT, UINT], VOID)
