"""Structured-buffer elements: HLSL's tight layout, and whether std430 stores them the same.

D3D stores a structured buffer's elements tightly (every component 4 bytes, no padding,
the stride is the sum of the sizes).  GLSL's std430 aligns a `vec3` or `vec4` to 16 bytes
and a `vec2` to 8, so a `float3` followed by a `float` lands elsewhere.  The GLSL target
declares storage blocks only for element types both layouts place identically, and refuses
the others by name rather than reading the wrong bytes.
"""

from __future__ import annotations

from shadergen.semantics import types as T


class LayoutMismatch(Exception):
    """The element type has no std430 form with HLSL's byte layout; says which part."""


def structured_size(t: T.Type) -> int:
    """The element's size (and stride) in a D3D structured buffer."""
    if isinstance(t, T.ScalarType):
        return 8 if t.name in ("double", "int64_t", "uint64_t") else 4
    if isinstance(t, T.VectorType):
        return t.size * structured_size(t.scalar)
    if isinstance(t, T.MatrixType):
        return t.rows * t.cols * structured_size(t.scalar)
    if isinstance(t, T.ArrayType):
        return (t.size or 0) * structured_size(t.element)
    if isinstance(t, T.StructType):
        return sum(structured_size(f) for _, f in t.fields)
    raise LayoutMismatch(f"'{t}' cannot be a buffer element")


def _std430(t: T.Type) -> tuple[int, int]:
    """(alignment, size) under std430."""
    if isinstance(t, T.ScalarType):
        size = structured_size(t)
        return size, size
    if isinstance(t, T.VectorType):
        component = structured_size(t.scalar)
        return component * (4 if t.size == 3 else t.size), component * t.size
    if isinstance(t, T.ArrayType):
        align, size = _std430(t.element)
        stride = -(-size // align) * align
        return align, stride * (t.size or 0)
    if isinstance(t, T.StructType):
        align, offset = 4, 0
        for _, field in t.fields:
            field_align, field_size = _std430(field)
            align = max(align, field_align)
            offset = -(-offset // field_align) * field_align + field_size
        return align, -(-offset // align) * align
    raise LayoutMismatch(f"'{t}' in a storage buffer")


def _stride(t: T.Type) -> int:
    align, size = _std430(t)
    return -(-size // align) * align


def check_std430(t: T.Type, path: str = "element") -> None:
    """Raise LayoutMismatch naming the first part of `t` std430 places differently."""
    if isinstance(t, T.MatrixType):
        raise LayoutMismatch(f"{path} is a matrix ('{t}'); D3D and std430 order its "
                             "components differently")
    if isinstance(t, T.ArrayType):
        check_element(t.element, path + "[]")
    elif isinstance(t, T.StructType):
        offset = tight = 0
        for name, field in t.fields:
            check_std430(field, f"{path}.{name}")
            align, size = _std430(field)
            offset = -(-offset // align) * align
            if offset != tight:
                raise LayoutMismatch(f"{path}.{name} ('{field}') is at byte {offset} in "
                                     f"std430 but at byte {tight} in D3D")
            offset += size
            tight += structured_size(field)


def check_element(t: T.Type, path: str = "element") -> None:
    """`check_std430`, and the stride of an array of `t` agrees too."""
    check_std430(t, path)
    if _stride(t) != structured_size(t):
        raise LayoutMismatch(f"{path} ('{t}') has a {_stride(t)}-byte stride in std430 but "
                             f"{structured_size(t)} bytes in D3D")


def packed_words(t: T.Type) -> None:
    """Raise LayoutMismatch unless `t` can be read from and written to 32-bit words at D3D's
    offsets: scalars, vectors, matrices, arrays and structs of 32-bit components."""
    if isinstance(t, T.ScalarType | T.VectorType):
        if structured_size(T.scalar_of(t) or T.FLOAT) != 4:
            raise LayoutMismatch(f"'{t}' (64-bit components)")
    elif isinstance(t, T.MatrixType):
        packed_words(t.scalar)
    elif isinstance(t, T.ArrayType):
        packed_words(t.element)
    elif isinstance(t, T.StructType):
        for _, field in t.fields:
            packed_words(field)
    else:
        raise LayoutMismatch(f"'{t}' cannot be a buffer element")


def std430_words(t: T.Type) -> tuple[int, list[tuple[int, int]]]:
    """Where std430 (glslang's layout of a structured buffer, which SPIRV-Cross's GLSL
    keeps) places each 32-bit word of a repacked element: (its stride in words, [(D3D
    word, std430 word)] in D3D order).  Raise LayoutMismatch for a matrix (glslang's order
    of its components is not worked out here) or a 64-bit component."""
    words: list[tuple[int, int]] = []

    def place(part: T.Type, tight: int, offset: int) -> None:
        if isinstance(part, T.ScalarType):
            if structured_size(part) != 4:
                raise LayoutMismatch(f"'{part}' (64-bit components)")
            words.append((tight // 4, offset // 4))
        elif isinstance(part, T.VectorType):
            for index in range(part.size):
                place(part.scalar, tight + 4 * index, offset + 4 * index)
        elif isinstance(part, T.ArrayType):
            stride = _stride(part.element)
            for index in range(part.size or 0):
                place(part.element, tight + index * structured_size(part.element),
                      offset + index * stride)
        elif isinstance(part, T.StructType):
            at = 0
            for _, field in part.fields:
                align, size = _std430(field)
                at = -(-at // align) * align
                place(field, tight, offset + at)
                at += size
                tight += structured_size(field)
        else:
            raise LayoutMismatch(f"'{part}' (a matrix)")

    place(t, 0, 0)
    return _stride(t) // 4, words
