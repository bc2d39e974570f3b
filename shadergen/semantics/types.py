"""HLSL types as values, and the conversion rules between them.

Types are frozen dataclasses so they compare and hash by value: `float4` is
`VectorType(FLOAT, 4)` wherever it comes from.  Semantic analysis builds them
from `ast.TypeSpec` nodes with `type_from_spec`; overload resolution ranks
candidates with `conversion_cost`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from shadergen.frontend.type_names import (  # noqa: F401 - re-exported: the kinds belong with the types
    BUFFER_KINDS,
    SAMPLER_KINDS,
    SCALAR_KINDS,
    STREAM_KINDS,
    TEXTURE_KINDS,
)


class Type:
    """Base of every HLSL type."""

    __slots__ = ()

    def __str__(self) -> str:
        return self.spelling()

    def spelling(self) -> str:
        raise NotImplementedError


@dataclass(frozen=True, slots=True)
class ScalarType(Type):
    """`bool`, `int`, `uint`, `half`, `float`, `double`, the min-precision types."""

    name: str

    def __hash__(self) -> int:  # (hashes are taken for every cached conversion, overload
        return hash(self.name)  # and operator lookup: one call, not a tuple and a call)

    @property
    def kind(self) -> str:
        """'bool', 'int', 'uint' or 'float': what conversions and intrinsics care about."""
        return SCALAR_KINDS[self.name]

    def spelling(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class VectorType(Type):
    scalar: ScalarType
    size: int

    def __hash__(self) -> int:  # equal vectors have equal scalar names (as ScalarType's)
        return hash((self.scalar.name, self.size))

    def spelling(self) -> str:
        return f"{self.scalar.name}{self.size}"


@dataclass(frozen=True, slots=True)
class MatrixType(Type):
    scalar: ScalarType
    rows: int
    cols: int

    def __hash__(self) -> int:
        return hash((self.scalar.name, self.rows, self.cols))

    def spelling(self) -> str:
        return f"{self.scalar.name}{self.rows}x{self.cols}"


@dataclass(frozen=True, slots=True)
class ArrayType(Type):
    element: Type
    size: int | None

    def spelling(self) -> str:
        return f"{self.element.spelling()}[{'' if self.size is None else self.size}]"


@dataclass(frozen=True, slots=True)
class StructType(Type):
    """A user struct or a surface struct; fields in declaration order."""

    name: str
    fields: tuple[tuple[str, Type], ...] = ()

    def field(self, name: str) -> Type | None:
        for field_name, field_type in self.fields:
            if field_name == name:
                return field_type
        return None

    def spelling(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class ResourceType(Type):
    """Textures and buffers: `Texture2D<float4>`, `RWStructuredBuffer<Particle>`, ..."""

    kind: str
    element: Type | None = None
    samples: int | None = None

    def spelling(self) -> str:
        if self.element is None:
            return self.kind
        extra = f", {self.samples}" if self.samples is not None else ""
        return f"{self.kind}<{self.element.spelling()}{extra}>"


@dataclass(frozen=True, slots=True)
class SamplerType(Type):
    kind: str

    def spelling(self) -> str:
        return self.kind


@dataclass(frozen=True, slots=True)
class VoidType(Type):
    def spelling(self) -> str:
        return "void"


@dataclass(frozen=True, slots=True)
class StringType(Type):
    def spelling(self) -> str:
        return "string"


class ErrorType(Type):
    """The type of an expression that already produced an error: silences follow-on errors."""

    __slots__ = ()

    def spelling(self) -> str:
        return "<error>"


# One instance per numeric type the helpers below build (types still compare by value):
# the checker asks `source is target` before comparing, and most types it meets come
# from here, so an implicit conversion that changes nothing costs no comparison.
_SCALARS: dict[str, ScalarType] = {}
_VECTORS: dict[tuple[str, int], VectorType] = {}
_MATRICES: dict[tuple[str, int, int], MatrixType] = {}


def scalar_type(name: str) -> ScalarType:
    """The scalar type spelled `name` (one instance per HLSL scalar name)."""
    found = _SCALARS.get(name)
    if found is None:
        found = ScalarType(name)
        if name in SCALAR_KINDS:
            _SCALARS[name] = found
    return found


def vector_type(scalar: ScalarType, size: int) -> VectorType:
    """`scalar` x `size` as a vector, even of size 1 (one instance per HLSL shape: a
    template's `vector<float, 9>` is built anew each time, so the table stays small)."""
    found = _VECTORS.get((scalar.name, size))
    if found is None:
        found = VectorType(scalar_type(scalar.name), size)
        if 1 <= size <= 4:
            _VECTORS[scalar.name, size] = found
    return found


def matrix_type(scalar: ScalarType, rows: int, cols: int) -> MatrixType:
    """A `rows` x `cols` matrix of `scalar` (one instance per HLSL shape, as vectors)."""
    found = _MATRICES.get((scalar.name, rows, cols))
    if found is None:
        found = MatrixType(scalar_type(scalar.name), rows, cols)
        if 1 <= rows <= 4 and 1 <= cols <= 4:
            _MATRICES[scalar.name, rows, cols] = found
    return found


BOOL, INT, UINT, HALF, FLOAT, DOUBLE = (scalar_type(n) for n in
                                        ("bool", "int", "uint", "half", "float", "double"))
VOID = VoidType()
STRING = StringType()
ERROR = ErrorType()

_NUMERIC_SHAPE = re.compile(r"([1-4])(?:x([1-4]))?$")


def scalar_of(t: Type) -> ScalarType | None:
    """The component type of a scalar, vector or matrix; None for anything else."""
    if isinstance(t, ScalarType):
        return t
    if isinstance(t, _SHAPED):  # (a tuple: a `|` union is built at every call)
        return t.scalar
    return None


_SHAPED = (VectorType, MatrixType)


def component_count(t: Type) -> int | None:
    if isinstance(t, ScalarType):
        return 1
    if isinstance(t, VectorType):
        return t.size
    if isinstance(t, MatrixType):
        return t.rows * t.cols
    return None


def value_components(t: Type) -> int | None:
    """How many scalars a value of `t` holds, arrays and structs included (what an
    initializer list fills in order); None where that is not known (an unsized array, a
    handle)."""
    if isinstance(t, ArrayType):
        inner = value_components(t.element)
        return None if inner is None or t.size is None else inner * t.size
    if isinstance(t, StructType):
        counts = [value_components(field_type) for _, field_type in t.fields]
        return None if None in counts else sum(counts)  # type: ignore[arg-type]
    return component_count(t)


def one_component_as_scalar(t: Type) -> Type:
    """`float1` and `float1x1` convert like `float` (HLSL treats them alike)."""
    if isinstance(t, VectorType) and t.size == 1 or isinstance(t, MatrixType) and \
            t.rows == t.cols == 1:
        return t.scalar
    return t


def is_numeric(t: Type) -> bool:
    return scalar_of(t) is not None


def with_scalar(t: Type, scalar: ScalarType) -> Type:
    """The same shape with another component type: `with_scalar(float3, int)` is `int3`."""
    if isinstance(t, VectorType):
        return vector_type(scalar, t.size)
    if isinstance(t, MatrixType):
        return matrix_type(scalar, t.rows, t.cols)
    return scalar


def vector(scalar: ScalarType, size: int) -> Type:
    """`scalar` for size 1 (HLSL treats `float1` and `float` alike), else a vector."""
    return scalar if size == 1 else vector_type(scalar, size)


@lru_cache(maxsize=1024)
def numeric_type_by_name(name: str) -> Type | None:
    """`float`, `float3`, `half4x4`, `dword2`, ... → the type; None if not a numeric name.

    Cached: every type name of a program is looked up here first (a regex per lookup)."""
    if name in SCALAR_KINDS:
        return scalar_type("uint" if name == "dword" else name)
    match = _NUMERIC_SHAPE.search(name)
    if not match or name[:match.start()] not in SCALAR_KINDS:
        return None
    base = name[:match.start()]
    scalar = scalar_type("uint" if base == "dword" else base)
    if match.group(2) is None:
        return vector_type(scalar, int(match.group(1)))
    return matrix_type(scalar, int(match.group(1)), int(match.group(2)))


# ---------------------------------------------------------------- conversions

# Costs for overload ranking (lower is better); None means "not convertible".
EXACT, PROMOTE, INTEGRAL, CONVERT, SPLAT, TRUNCATE = 0, 1, 2, 3, 4, 5


def scalar_conversion_cost(source: ScalarType, target: ScalarType) -> int:
    """Same kind (half -> float) beats integer <-> integer (int -> uint), which beats the rest."""
    if source == target:
        return EXACT
    if source.kind == target.kind:
        return PROMOTE
    if source.kind != "float" and target.kind != "float":
        return INTEGRAL
    return CONVERT


@lru_cache(maxsize=4096)
def conversion_cost(source: Type, target: Type) -> int | None:
    """How an implicit conversion from `source` to `target` ranks, or None if HLSL has none.

    Shape rules (as fxc): scalar → any numeric (splat); vector → shorter vector
    or scalar (truncation, a warning); matrix → smaller matrix (truncation);
    a vector and a matrix of the same component count convert; identical
    structs, resources and samplers only to themselves.  Cached: a pure function of
    two frozen types, asked for every implicit conversion and overload candidate.
    """
    if source == target:
        return EXACT
    source, target = one_component_as_scalar(source), one_component_as_scalar(target)
    if source == target:
        return EXACT
    s_scalar, t_scalar = scalar_of(source), scalar_of(target)
    if s_scalar is None or t_scalar is None:
        if isinstance(source, ArrayType) and isinstance(target, ArrayType) and \
                source.size == target.size:
            return conversion_cost(source.element, target.element)
        return None
    element = scalar_conversion_cost(s_scalar, t_scalar)
    shape = _shape_cost(source, target)
    if shape is None:
        return None
    return max(element, shape)


def _shape_cost(source: Type, target: Type) -> int | None:
    if isinstance(source, ScalarType):
        return EXACT if isinstance(target, ScalarType) else SPLAT
    if isinstance(target, ScalarType):
        return TRUNCATE
    if isinstance(source, VectorType) and isinstance(target, VectorType):
        if source.size == target.size:
            return EXACT
        return TRUNCATE if source.size > target.size else None
    if isinstance(source, MatrixType) and isinstance(target, MatrixType):
        if (source.rows, source.cols) == (target.rows, target.cols):
            return EXACT
        if source.rows >= target.rows and source.cols >= target.cols:
            return TRUNCATE
        return None
    # vector <-> matrix with the same number of components (e.g. float4 <-> float2x2)
    if component_count(source) == component_count(target):
        return CONVERT
    return None


_RANK = {"bool": 0, "int": 1, "uint": 2, "float": 3}
_FLOAT_RANK = {"min10float": 0, "min16float": 1, "half": 2, "float16_t": 2, "float": 3,
               "float32_t": 3, "double": 4, "float64_t": 4}


def common_scalar(a: ScalarType, b: ScalarType) -> ScalarType:
    """The component type of `a op b`: the 'wider' of the two (bool < int < uint < float)."""
    if a == b:
        return a
    if a.kind == "float" and b.kind == "float":
        return a if _FLOAT_RANK.get(a.name, 3) >= _FLOAT_RANK.get(b.name, 3) else b
    return a if _RANK[a.kind] > _RANK[b.kind] else b


def binary_result_shape(a: Type, b: Type) -> tuple[int, int | None] | None:
    """(rows-or-size, cols) of `a op b` for componentwise ops; None if the shapes clash.

    Scalars combine with anything; two vectors take the shorter size (the
    longer is truncated, with a warning); matrices need a common sub-shape.
    """
    if isinstance(a, ScalarType):
        return _shape(b)
    if isinstance(b, ScalarType):
        return _shape(a)
    if isinstance(a, VectorType) and isinstance(b, VectorType):
        return (min(a.size, b.size), None)
    if isinstance(a, MatrixType) and isinstance(b, MatrixType):
        return (min(a.rows, b.rows), min(a.cols, b.cols))
    count_a, count_b = component_count(a), component_count(b)
    if count_a == count_b:
        return _shape(a if isinstance(a, VectorType) else b)
    return None


def _shape(t: Type) -> tuple[int, int | None]:
    if isinstance(t, MatrixType):
        return (t.rows, t.cols)
    if isinstance(t, VectorType):
        return (t.size, None)
    return (1, None)


def make_shape(scalar: ScalarType, shape: tuple[int, int | None]) -> Type:
    size, cols = shape
    if cols is not None:
        return matrix_type(scalar, size, cols)
    return vector(scalar, size)

