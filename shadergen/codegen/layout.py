"""Constant-buffer packing under fxc's rules (D3D11, Shader Model 5).

Generated shaders are compiled by more than one compiler: fxc/dxc for D3D and
glslang for Vulkan, and glslang's implicit cbuffer layout is not fxc's (it rounds
up after arrays, matrices and structs like std140).  So shadergen computes the
fxc layout itself, once, and uses it twice: for the offsets in the reflection
JSON that the engine fills constant buffers from, and for the explicit
`packoffset(cN.x)` it writes on every generated cbuffer member, which every
compiler honours, so every compiler agrees with the reflection.

The rules, in bytes:

- members are packed in declaration order into 16-byte registers;
- a scalar or vector never straddles a register: if it does not fit in the rest
  of the current one it starts the next; 64-bit components sit on 8-byte
  boundaries (D3D pairs them as .xy/.zw), so `double3`/`double4` start a register;
- arrays, matrices and structs always start a register;
- array elements each start a register (stride rounded up to 16) and the last
  one is not padded; a matrix is an array of its columns (column_major, the
  default: `cols` registers of `rows` components) or its rows (row_major);
- a struct packs like a nested cbuffer starting at a register; its size is not
  rounded up;
- whatever follows may share the last register of an array, matrix or struct
  if it fits there.

Component sizes: 8 bytes for `double`, `float64_t`, `int64_t` and `uint64_t`,
4 for everything else.  The min-precision types and `half` are stored as 32 bits
in a cbuffer; `float16_t`, `int16_t` and `uint16_t` are taken as 4 bytes too,
which is their cbuffer size without dxc's `-enable-16bit-types` (with it, dxc
packs them as 2 bytes, which this module does not model).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from shadergen.frontend.type_names import SCALAR_KINDS
from shadergen.semantics.types import (
    ArrayType,
    MatrixType,
    ScalarType,
    StructType,
    Type,
    VectorType,
)

REGISTER = 16
_64_BIT = frozenset({"double", "float64_t", "int64_t", "uint64_t"})
_COMPONENTS = "xyzw"


@dataclass(frozen=True)
class PackedMember:
    """One cbuffer member at its fxc position."""

    name: str
    type: Type
    offset: int        # bytes from the start of the cbuffer
    size: int          # bytes it occupies; arrays and matrices: up to the end of the last element
    row_major: bool
    array_stride: int | None   # 16-byte-rounded element stride for arrays, else None
    matrix_stride: int | None  # bytes between the registers of consecutive columns (rows
    #                            if row_major) for matrices, else None

    def packoffset(self) -> str:
        """The `packoffset` operand for `offset`: "c3", "c2.z", "c5.w"."""
        if self.offset % 4:
            raise ValueError(f"'{self.name}': offset {self.offset} is not a component boundary")
        register, byte = divmod(self.offset, REGISTER)
        return f"c{register}" + (f".{_COMPONENTS[byte // 4]}" if byte else "")


@dataclass(frozen=True)
class PackedBuffer:
    """A cbuffer's members at their fxc positions."""

    members: tuple[PackedMember, ...]
    size: int          # bytes up to the end of the last member, not rounded up

    @property
    def registers(self) -> int:
        """How many 16-byte registers the buffer spans."""
        return -(-self.size // REGISTER)


def pack_cbuffer(members: Sequence[tuple[str, Type, bool]]) -> PackedBuffer:
    """(name, type, row_major) in declaration order -> offsets under fxc rules.

    `row_major` on an array or struct member applies to the matrices inside it
    (as `#pragma pack_matrix(row_major)` would).  Raises ValueError for unsized
    arrays and for types a cbuffer cannot hold (textures, samplers, ...).
    """
    packed: list[PackedMember] = []
    end = 0
    for name, member_type, row_major in members:
        try:
            offset, size = _place(end, member_type, row_major)
        except ValueError as error:
            raise ValueError(f"cbuffer member '{name}': {error}") from None
        array_stride = matrix_stride = None
        if isinstance(member_type, ArrayType):
            array_stride = _round_up(type_size(member_type.element, row_major), REGISTER)
        elif isinstance(member_type, MatrixType):
            matrix_stride = _matrix_shape(member_type, row_major)[2]
        packed.append(PackedMember(name, member_type, offset, size, row_major,
                                   array_stride, matrix_stride))
        end = offset + size
    return PackedBuffer(tuple(packed), end)


def type_size(t: Type, row_major: bool = False) -> int:
    """Bytes a member of type `t` occupies (the same meaning as `PackedMember.size`)."""
    if isinstance(t, ScalarType | VectorType):
        scalar, count = (t, 1) if isinstance(t, ScalarType) else (t.scalar, t.size)
        return count * _scalar_size(scalar)
    if isinstance(t, MatrixType):
        vectors, vector_size, stride = _matrix_shape(t, row_major)
        return (vectors - 1) * stride + vector_size
    if isinstance(t, ArrayType):
        if t.size is None:
            raise ValueError(f"unsized array '{t}' cannot be in a cbuffer")
        if t.size < 1:
            raise ValueError(f"array '{t}' has no elements")
        element = type_size(t.element, row_major)
        return (t.size - 1) * _round_up(element, REGISTER) + element
    if isinstance(t, StructType):
        try:
            return pack_cbuffer([(name, field, row_major) for name, field in t.fields]).size
        except ValueError as error:
            raise ValueError(f"struct '{t.name}': {error}") from None
    raise ValueError(f"'{t}' cannot be in a cbuffer (only numeric types, arrays and structs)")


def _place(end: int, t: Type, row_major: bool) -> tuple[int, int]:
    """(offset, size) of a member of type `t` placed after byte `end`."""
    size = type_size(t, row_major)
    if not isinstance(t, ScalarType | VectorType):
        return _round_up(end, REGISTER), size
    scalar = t if isinstance(t, ScalarType) else t.scalar
    offset = _round_up(end, _scalar_size(scalar))
    if offset % REGISTER + size > REGISTER:
        offset = _round_up(offset, REGISTER)
    return offset, size


def _matrix_shape(t: MatrixType, row_major: bool) -> tuple[int, int, int]:
    """(vectors, bytes per vector, stride): columns for column_major, rows for row_major."""
    vectors, length = (t.rows, t.cols) if row_major else (t.cols, t.rows)
    vector_size = length * _scalar_size(t.scalar)
    return vectors, vector_size, _round_up(vector_size, REGISTER)


def _scalar_size(scalar: ScalarType) -> int:
    if scalar.name not in SCALAR_KINDS:
        raise ValueError(f"unknown scalar type '{scalar.name}'")
    return 8 if scalar.name in _64_BIT else 4


def _round_up(value: int, multiple: int) -> int:
    return -(-value // multiple) * multiple
