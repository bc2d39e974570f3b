"""Names that are types before any user declaration: HLSL's built-ins and the surface structs.

The post-lexer needs them to tell declarations from expressions; semantic
analysis gives them meaning.
"""

from __future__ import annotations

_SCALARS = (
    "bool", "int", "uint", "dword", "half", "float", "double",
    "min16float", "min10float", "min16int", "min12int", "min16uint",
    "int16_t", "uint16_t", "int64_t", "uint64_t", "float16_t", "float32_t", "float64_t",
)

_RESOURCES = (
    "Texture1D", "Texture1DArray", "Texture2D", "Texture2DArray", "Texture2DMS",
    "Texture2DMSArray", "Texture3D", "TextureCube", "TextureCubeArray",
    "RWTexture1D", "RWTexture1DArray", "RWTexture2D", "RWTexture2DArray", "RWTexture3D",
    "Buffer", "RWBuffer", "StructuredBuffer", "RWStructuredBuffer",
    "AppendStructuredBuffer", "ConsumeStructuredBuffer",
    "ByteAddressBuffer", "RWByteAddressBuffer",
    "SamplerState", "SamplerComparisonState",
    "PointStream", "LineStream", "TriangleStream", "InputPatch", "OutputPatch",
    "sampler", "sampler1D", "sampler2D", "sampler3D", "samplerCUBE",
)

SCALAR_TYPE_NAMES: frozenset[str] = frozenset(_SCALARS)


def _numeric_names() -> set[str]:
    names: set[str] = set()
    for scalar in _SCALARS:
        names.add(scalar)
        for rows in range(1, 5):
            names.add(f"{scalar}{rows}")
            for cols in range(1, 5):
                names.add(f"{scalar}{rows}x{cols}")
    return names


BUILTIN_TYPE_NAMES: frozenset[str] = frozenset(
    _numeric_names() | set(_RESOURCES) | {"vector", "matrix", "void", "string"})

SURFACE_TYPE_NAMES: frozenset[str] = frozenset({
    "VTX_FUNC_INPUT", "VTX_FUNC_OUTPUT", "SUF_FUNC_INPUT", "SUF_FUNC_OUTPUT",
    "LIGHT_FUNC_INPUT", "LIGHT_FUNC_OUTPUT",
})
