"""Constants as bytes: a cbuffer's contents in fxc's layout, a member as a plain uniform.

The "ubo" interface uploads `cbuffer_bytes` into a std140 block whose vec4 registers
are exactly the HLSL cbuffer's; the "plain" interface writes `plain_uniform_bytes`
into SPIRV-Cross's loose uniforms (see bindings.py for both conventions).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from shadergen.render.core.context import HarnessError
from shadergen.render.core.scene_inputs import ValueType, parse_type


def _round_up(value: int, multiple: int) -> int:
    return -(-value // multiple) * multiple


def member_value(constants: Mapping[str, np.ndarray], member: Mapping[str, Any],
           value_type: ValueType) -> np.ndarray:
    name = member["name"]
    if name not in constants:
        raise HarnessError(f"no value for cbuffer member '{name}' in the inputs")
    try:
        return np.asarray(constants[name], dtype=value_type.dtype).reshape(value_type.shape)
    except ValueError as error:
        raise HarnessError(f"cbuffer member '{name}': value does not fit "
                           f"'{member['type']}': {error}") from None


def cbuffer_bytes(cbuffer: Mapping[str, Any], constants: Mapping[str, np.ndarray]) -> bytes:
    """The cbuffer's contents as D3D would see them: `registers * 16` bytes, fxc layout.

    Members sit at their reflected offsets; an array element starts every
    `array_stride` bytes; a column_major floatRxC is C registers, register k holding
    HLSL column k, a row_major one R registers each holding a row.  Bool is uint 0/1.
    """
    out = bytearray(cbuffer["registers"] * 16)

    def put(offset: int, data: np.ndarray, name: str) -> None:
        raw = data.tobytes()
        if offset < 0 or offset + len(raw) > len(out):
            raise HarnessError(f"cbuffer '{cbuffer['name']}' member '{name}': bytes "
                               f"{offset}..{offset + len(raw)} lie outside its {len(out)}")
        out[offset:offset + len(raw)] = raw

    for member in cbuffer["members"]:
        value_type = parse_type(member["type"])
        value = member_value(constants, member, value_type)
        elements = value.reshape((value_type.array or 1, *value_type.element_shape))
        if value_type.matrix:
            vectors, length = ((value_type.rows, value_type.cols) if member.get("row_major")
                               else (value_type.cols, value_type.rows))
            element_bytes = (vectors - 1) * 16 + 4 * length
        else:
            element_bytes = 4 * value_type.components
        # an array of arrays is flat (parse_type): its reflected stride is the outer one's
        nested = member["type"].count("[") > 1
        stride = (not nested and member.get("array_stride")) or _round_up(element_bytes, 16)
        for index, element in enumerate(elements):
            base = member["offset"] + index * stride
            if value_type.matrix:
                vectors = element if member.get("row_major") else element.T
                for k, vector in enumerate(vectors):
                    put(base + 16 * k, np.ascontiguousarray(vector), member["name"])
            else:
                put(base, element.ravel(), member["name"])
    return bytes(out)


def plain_uniform_bytes(value: np.ndarray, value_type: ValueType) -> bytes:
    """A member's value as the data of SPIRV-Cross's plain uniform (see the module doc).

    Scalars, vectors and arrays are their components in order; a matrix is its HLSL
    values row by row, which GL reads as the columns of the transposed GLSL matrix.
    """
    return np.ascontiguousarray(value, dtype=value_type.dtype).tobytes()

