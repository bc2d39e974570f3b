"""Names that are types before any user declaration: HLSL's built-ins and the surface structs.

The parser's lexer hack needs them to tell declarations from expressions; semantic
analysis gives them meaning.
"""

from __future__ import annotations

# Scalar type names and the kind of value each holds (what conversions and intrinsics see).
SCALAR_KINDS: dict[str, str] = {
    "bool": "bool", "int": "int", "uint": "uint", "dword": "uint", "half": "float",
    "float": "float", "double": "float", "min16float": "float", "min10float": "float",
    "min16int": "int", "min12int": "int", "min16uint": "uint", "int16_t": "int",
    "uint16_t": "uint", "int64_t": "int", "uint64_t": "uint", "float16_t": "float",
    "float32_t": "float", "float64_t": "float",
}
_SCALARS = tuple(SCALAR_KINDS)

TEXTURE_KINDS: frozenset[str] = frozenset({
    "Texture1D", "Texture1DArray", "Texture2D", "Texture2DArray", "Texture2DMS",
    "Texture2DMSArray", "Texture3D", "TextureCube", "TextureCubeArray",
    "RWTexture1D", "RWTexture1DArray", "RWTexture2D", "RWTexture2DArray", "RWTexture3D",
})
BUFFER_KINDS: frozenset[str] = frozenset({
    "Buffer", "RWBuffer", "StructuredBuffer", "RWStructuredBuffer", "AppendStructuredBuffer",
    "ConsumeStructuredBuffer", "ByteAddressBuffer", "RWByteAddressBuffer",
})
STREAM_KINDS: frozenset[str] = frozenset({"PointStream", "LineStream", "TriangleStream",
                                          "InputPatch", "OutputPatch"})
# Sampler type names, legacy D3D9 spellings included, and the sampler each one is.
SAMPLER_KINDS: dict[str, str] = {
    "SamplerState": "SamplerState", "sampler": "SamplerState", "sampler1D": "SamplerState",
    "sampler2D": "SamplerState", "sampler3D": "SamplerState", "samplerCUBE": "SamplerState",
    "SamplerComparisonState": "SamplerComparisonState",
}
_RESOURCES = TEXTURE_KINDS | BUFFER_KINDS | STREAM_KINDS | set(SAMPLER_KINDS)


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
    _numeric_names() | _RESOURCES | {"vector", "matrix", "void", "string", "ConstantBuffer"})

SURFACE_TYPE_NAMES: frozenset[str] = frozenset({
    "VTX_FUNC_INPUT", "VTX_FUNC_OUTPUT", "SUF_FUNC_INPUT", "SUF_FUNC_OUTPUT",
    "LIGHT_FUNC_INPUT", "LIGHT_FUNC_OUTPUT", "TESS_FUNC_INPUT", "TESS_FUNC_OUTPUT",
})
