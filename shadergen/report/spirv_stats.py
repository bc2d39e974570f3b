"""Counting what a compiled shader keeps: interface variables, bound resources, instructions.

Reads a SPIR-V binary directly (the format is a flat list of 32-bit words:
a 5-word header, then instructions whose first word holds the word count and
opcode), so comparing pruned and unpruned variants needs no disassembler.
"""

from __future__ import annotations

import struct
import tempfile
from dataclasses import dataclass
from pathlib import Path

from shadergen.tools.glslang import ToolError, spirv_opt

_OP_ENTRY_POINT, _OP_DECORATE, _OP_VARIABLE = 15, 71, 59
_OP_FUNCTION, _OP_FUNCTION_END = 54, 56
_LOCATION, _BINDING, _BUILTIN = 30, 33, 11
_INPUT, _OUTPUT = 1, 3


@dataclass(frozen=True)
class SpirvStats:
    inputs: int          # stage inputs with a location (vertex attributes, interpolants)
    outputs: int         # stage outputs with a location (interpolants, render targets)
    resources: int       # variables with a binding (cbuffers, textures, samplers)
    instructions: int    # instructions inside functions

    def as_tuple(self) -> tuple[int, int, int, int]:
        return (self.inputs, self.outputs, self.resources, self.instructions)


def _instructions(spirv: bytes):
    words = struct.unpack(f"<{len(spirv) // 4}I", spirv)
    if words[0] != 0x07230203:
        raise ValueError("not a SPIR-V module")
    index = 5
    while index < len(words):
        count, opcode = words[index] >> 16, words[index] & 0xFFFF
        if count == 0:
            raise ValueError("malformed SPIR-V: zero-length instruction")
        yield opcode, words[index + 1:index + count]
        index += count


def stats(spirv: bytes) -> SpirvStats:
    """Counts for one module (one entry point)."""
    located, bound, builtin = set(), set(), set()
    storage: dict[int, int] = {}
    interface: set[int] = set()
    in_function = False
    instructions = 0
    for opcode, operands in _instructions(spirv):
        if opcode == _OP_DECORATE:
            target, decoration = operands[0], operands[1]
            {_LOCATION: located, _BINDING: bound, _BUILTIN: builtin}.get(
                decoration, set()).add(target)
        elif opcode == _OP_VARIABLE and not in_function:
            storage[operands[1]] = operands[2]
        elif opcode == _OP_ENTRY_POINT:
            name_words = 0
            for word in operands[2:]:  # the name is a nul-terminated string
                name_words += 1
                if any((word >> shift) & 0xFF == 0 for shift in (0, 8, 16, 24)):
                    break
            interface |= set(operands[2 + name_words:])
        if opcode == _OP_FUNCTION:
            in_function = True
        elif opcode == _OP_FUNCTION_END:
            in_function = False
        elif in_function:
            instructions += 1
    inputs = sum(1 for v in interface if storage.get(v) == _INPUT and v in located)
    outputs = sum(1 for v in interface if storage.get(v) == _OUTPUT and v in located)
    resources = sum(1 for v in bound if v in storage)
    return SpirvStats(inputs, outputs, resources, instructions)


def optimize(spirv: bytes) -> bytes:
    """`spirv-opt -O`: what a whole-module optimizer leaves of one stage."""
    return spirv_opt(spirv, "-O")


def compiled_spirv(text: str, stage: str, filename: str = "shader.hlsl") -> bytes:
    """Generated HLSL compiled by glslang (and checked by spirv-val), not optimized."""
    from shadergen.tools.validate import validate_hlsl

    with tempfile.TemporaryDirectory(prefix="shadergen-") as folder:
        path = Path(folder) / filename
        path.write_text(text, encoding="utf-8")
        result = validate_hlsl(path, stage)
        if not result.ok or result.spirv is None:
            raise ToolError(f"{filename} does not compile",
                            "\n".join(result.internal_errors +
                                      [d.message for d in result.user_errors]))
        return result.spirv


def compiled_stats(text: str, stage: str, filename: str = "shader.hlsl") -> SpirvStats:
    """Compile generated HLSL with glslang, optimize with `spirv-opt -O`, and count."""
    return stats(optimize(compiled_spirv(text, stage, filename)))
