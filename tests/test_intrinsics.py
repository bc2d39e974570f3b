"""Intrinsic and resource-method overload resolution: the signature chosen for argument types."""

from __future__ import annotations

import pytest

from shadergen.semantics.intrinsics import (
    INTRINSIC_NAMES,
    Overload,
    is_intrinsic,
    resolve_intrinsic,
    resolve_method,
)
from shadergen.semantics.types import (
    FLOAT,
    INT,
    ArrayType,
    ResourceType,
    SamplerType,
    ScalarType,
    StructType,
    Type,
    VectorType,
    numeric_type_by_name,
)

PARTICLE = StructType("Particle", (("position", VectorType(FLOAT, 3)),))
_NAMED: dict[str, Type] = {
    "SamplerState": SamplerType("SamplerState"),
    "sampler2D": SamplerType("sampler2D"),
    "SamplerComparisonState": SamplerType("SamplerComparisonState"),
    "Texture2D": ResourceType("Texture2D"),
    "Particle": PARTICLE,
    "float[4]": ArrayType(FLOAT, 4),
    # numeric_type_by_name does not parse min-precision vectors (its regex stops at the digits)
    "min16float4": VectorType(ScalarType("min16float"), 4),
}


def ty(name: str) -> Type:
    """A type from its spelling, so the cases below read like HLSL."""
    if name in _NAMED:
        return _NAMED[name]
    found = numeric_type_by_name(name)
    assert found is not None, name
    return found


def call(name: str, args: str) -> tuple[str | None, str | None]:
    resolution = resolve_intrinsic(name, [ty(a) for a in args.split()])
    assert resolution is not None
    overload = resolution.overload
    return (overload.signature() if overload else None), resolution.error


# (name, argument types, chosen signature)
INTRINSIC_CASES = [
    ("abs", "int3", "int3 abs(int3)"),
    ("abs", "float2x2", "float2x2 abs(float2x2)"),
    ("abs", "double", "double abs(double)"),
    ("acos", "float", "float acos(float)"),
    ("all", "bool3", "bool all(bool3)"),
    ("any", "float4", "bool any(float4)"),
    ("asfloat", "uint3", "float3 asfloat(uint3)"),
    ("asint", "float2", "int2 asint(float2)"),
    ("asuint", "float", "uint asuint(float)"),
    ("asuint", "int4", "uint4 asuint(int4)"),
    ("asuint", "double uint uint", "void asuint(double, out uint, out uint)"),
    ("asdouble", "uint uint", "double asdouble(uint, uint)"),
    ("asin", "half3", "half3 asin(half3)"),
    ("atan", "float", "float atan(float)"),
    ("atan2", "float2 float2", "float2 atan2(float2, float2)"),
    ("ceil", "float4", "float4 ceil(float4)"),
    ("clamp", "float3 float float", "float3 clamp(float3, float3, float3)"),
    ("clamp", "int int int", "int clamp(int, int, int)"),
    ("clip", "float4", "void clip(float4)"),
    ("cos", "float", "float cos(float)"),
    ("cosh", "float", "float cosh(float)"),
    ("countbits", "uint", "uint countbits(uint)"),
    ("countbits", "int2", "uint2 countbits(int2)"),
    ("cross", "float3 float3", "float3 cross(float3, float3)"),
    ("cross", "int3 int3", "float3 cross(float3, float3)"),
    ("ddx", "float2", "float2 ddx(float2)"),
    ("ddy", "float2", "float2 ddy(float2)"),
    ("ddx_coarse", "float", "float ddx_coarse(float)"),
    ("ddy_coarse", "float", "float ddy_coarse(float)"),
    ("ddx_fine", "float3", "float3 ddx_fine(float3)"),
    ("ddy_fine", "float3", "float3 ddy_fine(float3)"),
    ("degrees", "float", "float degrees(float)"),
    ("determinant", "float3x3", "float determinant(float3x3)"),
    ("distance", "float3 float3", "float distance(float3, float3)"),
    ("dot", "float3 float3", "float dot(float3, float3)"),
    ("dot", "int2 int2", "int dot(int2, int2)"),
    ("dot", "float4 float3", "float dot(float3, float3)"),
    ("exp", "float", "float exp(float)"),
    ("exp2", "float", "float exp2(float)"),
    ("f16tof32", "uint2", "float2 f16tof32(uint2)"),
    ("f32tof16", "float3", "uint3 f32tof16(float3)"),
    ("faceforward", "float3 float3 float3", "float3 faceforward(float3, float3, float3)"),
    ("firstbithigh", "uint", "uint firstbithigh(uint)"),
    ("firstbitlow", "int", "uint firstbitlow(int)"),
    ("floor", "float", "float floor(float)"),
    ("fmod", "float float", "float fmod(float, float)"),
    ("frac", "float2", "float2 frac(float2)"),
    ("frexp", "float3 float3", "float3 frexp(float3, out float3)"),
    ("fwidth", "float2", "float2 fwidth(float2)"),
    ("isfinite", "float3", "bool3 isfinite(float3)"),
    ("isinf", "float", "bool isinf(float)"),
    ("isnan", "float2", "bool2 isnan(float2)"),
    ("ldexp", "float3 float3", "float3 ldexp(float3, float3)"),
    ("length", "float3", "float length(float3)"),
    ("length", "half2", "half length(half2)"),
    ("lerp", "float3 float3 float", "float3 lerp(float3, float3, float3)"),
    ("lerp", "int int int", "float lerp(float, float, float)"),
    ("lerp", "half half half", "half lerp(half, half, half)"),
    ("lerp", "min16float4 min16float4 min16float",
     "min16float4 lerp(min16float4, min16float4, min16float4)"),
    ("lit", "float float float", "float4 lit(float, float, float)"),
    ("log", "float", "float log(float)"),
    ("log10", "float", "float log10(float)"),
    ("log2", "float", "float log2(float)"),
    ("mad", "float2 float2 float2", "float2 mad(float2, float2, float2)"),
    ("max", "int float", "float max(float, float)"),
    ("max", "int uint", "uint max(uint, uint)"),
    ("max", "float3 int", "float3 max(float3, float3)"),
    ("min", "half float", "float min(float, float)"),
    ("min", "int int", "int min(int, int)"),
    ("modf", "float2 float2", "float2 modf(float2, out float2)"),
    ("normalize", "float3", "float3 normalize(float3)"),
    ("pow", "float3 int", "float3 pow(float3, float3)"),
    ("radians", "float", "float radians(float)"),
    ("rcp", "float", "float rcp(float)"),
    ("reflect", "float3 float3", "float3 reflect(float3, float3)"),
    ("refract", "float3 float3 float", "float3 refract(float3, float3, float)"),
    ("reversebits", "uint", "uint reversebits(uint)"),
    ("round", "float", "float round(float)"),
    ("rsqrt", "float3", "float3 rsqrt(float3)"),
    ("saturate", "float4", "float4 saturate(float4)"),
    ("saturate", "int", "float saturate(float)"),
    ("sign", "float3", "int3 sign(float3)"),
    ("sign", "int", "int sign(int)"),
    ("sin", "float", "float sin(float)"),
    ("sincos", "float3 float3 float3", "void sincos(float3, out float3, out float3)"),
    ("sinh", "float", "float sinh(float)"),
    ("smoothstep", "float float float3", "float3 smoothstep(float3, float3, float3)"),
    ("sqrt", "int", "float sqrt(float)"),
    ("step", "float float3", "float3 step(float3, float3)"),
    ("tan", "float", "float tan(float)"),
    ("tanh", "float", "float tanh(float)"),
    ("transpose", "float3x4", "float4x3 transpose(float3x4)"),
    ("trunc", "float", "float trunc(float)"),
    ("InterlockedAdd", "int int", "void InterlockedAdd(inout int, int)"),
    ("InterlockedAdd", "uint int uint", "void InterlockedAdd(inout uint, uint, out uint)"),
    ("InterlockedAnd", "uint uint", "void InterlockedAnd(inout uint, uint)"),
    ("InterlockedOr", "uint uint", "void InterlockedOr(inout uint, uint)"),
    ("InterlockedXor", "uint uint", "void InterlockedXor(inout uint, uint)"),
    ("InterlockedMin", "int int", "void InterlockedMin(inout int, int)"),
    ("InterlockedMax", "int int int", "void InterlockedMax(inout int, int, out int)"),
    ("InterlockedExchange", "uint uint uint",
     "void InterlockedExchange(inout uint, uint, out uint)"),
    ("InterlockedCompareExchange", "uint uint uint uint",
     "void InterlockedCompareExchange(inout uint, uint, uint, out uint)"),
    ("InterlockedCompareStore", "int int int", "void InterlockedCompareStore(inout int, int, int)"),
    ("GroupMemoryBarrier", "", "void GroupMemoryBarrier()"),
    ("GroupMemoryBarrierWithGroupSync", "", "void GroupMemoryBarrierWithGroupSync()"),
    ("DeviceMemoryBarrier", "", "void DeviceMemoryBarrier()"),
    ("DeviceMemoryBarrierWithGroupSync", "", "void DeviceMemoryBarrierWithGroupSync()"),
    ("AllMemoryBarrier", "", "void AllMemoryBarrier()"),
    ("AllMemoryBarrierWithGroupSync", "", "void AllMemoryBarrierWithGroupSync()"),
    ("fma", "double double double", "double fma(double, double, double)"),
    ("dst", "float4 float4", "float4 dst(float4, float4)"),
    ("D3DCOLORtoUBYTE4", "float4", "int4 D3DCOLORtoUBYTE4(float4)"),
    ("msad4", "uint uint2 uint4", "uint4 msad4(uint, uint2, uint4)"),
    ("EvaluateAttributeAtCentroid", "float3", "float3 EvaluateAttributeAtCentroid(float3)"),
    ("EvaluateAttributeAtSample", "float2 int", "float2 EvaluateAttributeAtSample(float2, uint)"),
    ("EvaluateAttributeSnapped", "float int2", "float EvaluateAttributeSnapped(float, int2)"),
    ("GetRenderTargetSampleCount", "", "uint GetRenderTargetSampleCount()"),
    ("GetRenderTargetSamplePosition", "int", "float2 GetRenderTargetSamplePosition(int)"),
    ("WaveGetLaneIndex", "", "uint WaveGetLaneIndex()"),
    ("WaveGetLaneCount", "", "uint WaveGetLaneCount()"),
    ("WaveIsFirstLane", "", "bool WaveIsFirstLane()"),
    ("WaveActiveAnyTrue", "bool", "bool WaveActiveAnyTrue(bool)"),
    ("WaveActiveAllTrue", "int", "bool WaveActiveAllTrue(bool)"),
    ("WaveActiveBallot", "bool", "uint4 WaveActiveBallot(bool)"),
    ("WaveActiveCountBits", "bool", "uint WaveActiveCountBits(bool)"),
    ("WavePrefixCountBits", "bool", "uint WavePrefixCountBits(bool)"),
    ("WaveActiveAllEqual", "float3", "bool3 WaveActiveAllEqual(float3)"),
    ("WaveActiveSum", "float2", "float2 WaveActiveSum(float2)"),
    ("WaveActiveProduct", "int", "int WaveActiveProduct(int)"),
    ("WaveActiveMin", "uint", "uint WaveActiveMin(uint)"),
    ("WaveActiveMax", "float", "float WaveActiveMax(float)"),
    ("WavePrefixSum", "float", "float WavePrefixSum(float)"),
    ("WavePrefixProduct", "float4", "float4 WavePrefixProduct(float4)"),
    ("WaveActiveBitAnd", "uint", "uint WaveActiveBitAnd(uint)"),
    ("WaveActiveBitOr", "uint2", "uint2 WaveActiveBitOr(uint2)"),
    ("WaveActiveBitXor", "int", "int WaveActiveBitXor(int)"),
    ("WaveReadLaneFirst", "float3", "float3 WaveReadLaneFirst(float3)"),
    ("WaveReadLaneAt", "float int", "float WaveReadLaneAt(float, uint)"),
    ("QuadReadAcrossX", "float", "float QuadReadAcrossX(float)"),
    ("QuadReadAcrossY", "float2", "float2 QuadReadAcrossY(float2)"),
    ("QuadReadAcrossDiagonal", "int", "int QuadReadAcrossDiagonal(int)"),
    ("QuadReadLaneAt", "float uint", "float QuadReadLaneAt(float, uint)"),
]

MUL_CASES = [
    ("float float", "float mul(float, float)"),
    ("float float3", "float3 mul(float, float3)"),
    ("float float3x4", "float3x4 mul(float, float3x4)"),
    ("float3 float", "float3 mul(float3, float)"),
    ("float4 float4", "float mul(float4, float4)"),
    ("float4 float4x3", "float3 mul(float4, float4x3)"),
    ("float2x3 float", "float2x3 mul(float2x3, float)"),
    ("float4x3 float3", "float4 mul(float4x3, float3)"),
    ("float4x4 float4x2", "float4x2 mul(float4x4, float4x2)"),
    ("int3 float3x3", "float3 mul(float3, float3x3)"),
    ("int int", "int mul(int, int)"),
    ("float4 float4x1", "float mul(float4, float4x1)"),
    ("float4 float3x3", "float3 mul(float3, float3x3)"),
    # a shorter vector truncates the matrix (fxc warns, glslang accepts)
    ("float3 float4x4", "float4 mul(float3, float3x4)"),
    ("float4x4 float3", "float4 mul(float4x3, float3)"),
]


@pytest.mark.parametrize(("name", "args", "expected"), INTRINSIC_CASES,
                         ids=[f"{n}({a})" for n, a, _ in INTRINSIC_CASES])
def test_intrinsic(name: str, args: str, expected: str) -> None:
    assert call(name, args) == (expected, None)


@pytest.mark.parametrize(("args", "expected"), MUL_CASES, ids=[a for a, _ in MUL_CASES])
def test_mul(args: str, expected: str) -> None:
    assert call("mul", args) == (expected, None)


def test_every_intrinsic_has_a_case() -> None:
    covered = {name for name, _, _ in INTRINSIC_CASES} | {"mul"}
    assert INTRINSIC_NAMES - covered == set()


def test_result_and_out_params() -> None:
    resolution = resolve_intrinsic("sincos", [ty("float2")] * 3)
    assert resolution is not None and resolution.overload is not None
    assert resolution.overload.params == (ty("float2"),) * 3
    assert resolution.overload.out_params == frozenset({1, 2})
    dest = resolve_intrinsic("InterlockedAdd", [INT, INT, INT])
    assert dest is not None and dest.overload is not None
    assert dest.overload.out_params == frozenset({0, 2})
    assert dest.overload.inout_params == frozenset({0})


def test_one_component_vectors_act_as_scalars() -> None:
    assert call("lerp", "float1 float1 float1") == ("float lerp(float, float, float)", None)
    resolution = resolve_intrinsic("sin", [ty("float1")])
    assert resolution is not None and resolution.candidates[0].params == (FLOAT,)


# ------------------------------------------------------------------ failures

@pytest.mark.parametrize(("name", "args", "candidate"), [
    ("lerp", "float3 float3", "float3 lerp(float3, float3, float3)"),
    ("sin", "", "float sin(float)"),
    ("mul", "float4", "float4 mul(float4, float4x4)"),
    ("InterlockedExchange", "uint uint", "void InterlockedExchange(inout uint, uint, out uint)"),
    ("GroupMemoryBarrier", "int", "void GroupMemoryBarrier()"),
])
def test_arity(name: str, args: str, candidate: str) -> None:
    resolution = resolve_intrinsic(name, [ty(a) for a in args.split()])
    assert resolution is not None and resolution.overload is None
    assert resolution.error == "arity"
    assert candidate in [c.signature() for c in resolution.candidates]


@pytest.mark.parametrize(("name", "args"), [
    ("cross", "float2 float2"),
    ("dot", "float3 Texture2D"),
    ("sin", "Particle"),
    ("length", "float[4]"),
    ("mul", "float4x3 float4x4"),
    ("determinant", "float3x4"),
    ("countbits", "float"),
    ("InterlockedAdd", "float float"),
    ("asfloat", "bool"),
    ("normalize", "float4x4"),
    ("max", "float3 float4x4"),
])
def test_no_match(name: str, args: str) -> None:
    resolution = resolve_intrinsic(name, [ty(a) for a in args.split()])
    assert resolution is not None
    assert (resolution.overload, resolution.error) == (None, "no-match")
    assert resolution.candidates, "the diagnostic needs something to list"


def test_ambiguous_vector_against_matrix() -> None:
    resolution = resolve_intrinsic("max", [ty("float2x2"), ty("float4")])
    assert resolution is not None and resolution.error == "ambiguous"
    assert {c.signature() for c in resolution.candidates} == {
        "float2x2 max(float2x2, float2x2)", "float4 max(float4, float4)"}


def test_unknown_names() -> None:
    assert resolve_intrinsic("tex2Dfoo", [FLOAT]) is None
    assert resolve_intrinsic("Sample", [FLOAT]) is None
    assert not is_intrinsic("lerp3")
    assert is_intrinsic("lerp") and "mul" in INTRINSIC_NAMES


def test_overload_signature() -> None:
    overload = Overload("frexp", (FLOAT, FLOAT), FLOAT, frozenset({1}))
    assert overload.signature() == "float frexp(float, out float)"


# ------------------------------------------------------------------ resource methods

def tex(kind: str, element: str | None = None, samples: int | None = None) -> ResourceType:
    return ResourceType(kind, ty(element) if element else None, samples)


def method(obj: Type, name: str, args: str) -> tuple[str | None, str | None]:
    resolution = resolve_method(obj, name, [ty(a) for a in args.split()])
    assert resolution is not None, f"{obj} has no {name}"
    overload = resolution.overload
    return (overload.signature() if overload else None), resolution.error


SAMPLED = [  # kind, coordinates, gradient/LOD coordinates, offset (None: the kind takes none)
    ("Texture1D", "float", "float", "int"),
    ("Texture1DArray", "float2", "float", "int"),
    ("Texture2D", "float2", "float2", "int2"),
    ("Texture2DArray", "float3", "float2", "int2"),
    ("Texture3D", "float3", "float3", "int3"),
    ("TextureCube", "float3", "float3", None),
    ("TextureCubeArray", "float4", "float3", None),
]
LOAD = {"Texture1D": "int2", "Texture1DArray": "int3", "Texture2D": "int3",
        "Texture2DArray": "int4", "Texture3D": "int4"}


def _sampled_cases() -> list[tuple[str, str, str, str]]:
    cases = []
    for kind, uv, grad, offset in SAMPLED:
        off = f", {offset}" if offset else ""
        cases += [
            (kind, "Sample", f"SamplerState {uv}", f"float4 Sample(SamplerState, {uv})"),
            (kind, "SampleLevel", f"SamplerState {uv} float",
             f"float4 SampleLevel(SamplerState, {uv}, float)"),
            (kind, "SampleBias", f"SamplerState {uv} float",
             f"float4 SampleBias(SamplerState, {uv}, float)"),
            (kind, "SampleGrad", f"SamplerState {uv} {grad} {grad}",
             f"float4 SampleGrad(SamplerState, {uv}, {grad}, {grad})"),
            (kind, "CalculateLevelOfDetail", f"SamplerState {grad}",
             f"float CalculateLevelOfDetail(SamplerState, {grad})"),
        ]
        if offset:
            cases += [
                (kind, "Sample", f"SamplerState {uv} {offset}",
                 f"float4 Sample(SamplerState, {uv}{off})"),
                (kind, "SampleLevel", f"SamplerState {uv} float {offset}",
                 f"float4 SampleLevel(SamplerState, {uv}, float{off})"),
                (kind, "SampleGrad", f"SamplerState {uv} {grad} {grad} {offset}",
                 f"float4 SampleGrad(SamplerState, {uv}, {grad}, {grad}{off})"),
            ]
        if kind != "Texture3D":
            cases += [
                (kind, "SampleCmp", f"SamplerComparisonState {uv} float",
                 f"float SampleCmp(SamplerComparisonState, {uv}, float)"),
                (kind, "SampleCmpLevelZero", f"SamplerComparisonState {uv} float",
                 f"float SampleCmpLevelZero(SamplerComparisonState, {uv}, float)"),
            ]
        if kind in LOAD:
            cases.append((kind, "Load", LOAD[kind], f"float4 Load({LOAD[kind]})"))
            cases.append((kind, "Load", f"{LOAD[kind]} {offset}",
                          f"float4 Load({LOAD[kind]}{off})"))
        if kind in ("Texture2D", "Texture2DArray", "TextureCube", "TextureCubeArray"):
            for gather in ("Gather", "GatherRed", "GatherGreen", "GatherBlue", "GatherAlpha"):
                cases.append((kind, gather, f"SamplerState {uv}",
                              f"float4 {gather}(SamplerState, {uv})"))
            cases.append((kind, "GatherCmp", f"SamplerComparisonState {uv} float",
                          f"float4 GatherCmp(SamplerComparisonState, {uv}, float)"))
    return cases


DIMENSION_CASES = [
    ("Texture1D", "uint", "void GetDimensions(out uint)"),
    ("Texture1D", "uint uint uint", "void GetDimensions(uint, out uint, out uint)"),
    ("Texture1DArray", "uint uint", "void GetDimensions(out uint, out uint)"),
    ("Texture2D", "uint uint", "void GetDimensions(out uint, out uint)"),
    ("Texture2D", "float float", "void GetDimensions(out float, out float)"),
    ("Texture2D", "uint uint uint uint", "void GetDimensions(uint, out uint, out uint, out uint)"),
    ("Texture2D", "int float float float",
     "void GetDimensions(uint, out float, out float, out float)"),
    ("Texture2DArray", "uint uint uint", "void GetDimensions(out uint, out uint, out uint)"),
    ("Texture3D", "uint uint uint uint uint",
     "void GetDimensions(uint, out uint, out uint, out uint, out uint)"),
    ("TextureCube", "uint uint", "void GetDimensions(out uint, out uint)"),
    ("TextureCubeArray", "uint uint uint", "void GetDimensions(out uint, out uint, out uint)"),
    ("Texture2DMS", "uint uint uint", "void GetDimensions(out uint, out uint, out uint)"),
    ("Texture2DMSArray", "uint uint uint uint",
     "void GetDimensions(out uint, out uint, out uint, out uint)"),
    ("RWTexture2D", "uint uint", "void GetDimensions(out uint, out uint)"),
    ("RWTexture3D", "uint uint uint", "void GetDimensions(out uint, out uint, out uint)"),
    ("Buffer", "uint", "void GetDimensions(out uint)"),
    ("StructuredBuffer", "uint uint", "void GetDimensions(out uint, out uint)"),
    ("ByteAddressBuffer", "uint", "void GetDimensions(out uint)"),
]

OTHER_METHOD_CASES = [
    (tex("Texture2D", "float"), "Sample", "SamplerState float2",
     "float Sample(SamplerState, float2)"),
    (tex("Texture2D", "uint4"), "Load", "int3", "uint4 Load(int3)"),
    (tex("Texture2D", "int2"), "Gather", "SamplerState float2",
     "int4 Gather(SamplerState, float2)"),
    (tex("Texture2D"), "Sample", "sampler2D float2", "float4 Sample(SamplerState, float2)"),
    (tex("Texture2D"), "Sample", "SamplerState half2", "float4 Sample(SamplerState, float2)"),
    (tex("Texture2D"), "Sample", "SamplerState float3", "float4 Sample(SamplerState, float2)"),
    (tex("Texture2D"), "GatherRed", "SamplerState float2 int2 int2 int2 int2",
     "float4 GatherRed(SamplerState, float2, int2, int2, int2, int2)"),
    (tex("Texture2D"), "SampleCmp", "SamplerComparisonState float2 float int2",
     "float SampleCmp(SamplerComparisonState, float2, float, int2)"),
    (tex("Texture2DMS", "float4", 4), "Load", "int2 int", "float4 Load(int2, int)"),
    (tex("Texture2DMS", "float4", 4), "Load", "int2 int int2", "float4 Load(int2, int, int2)"),
    (tex("Texture2DMSArray", "float"), "Load", "int3 int", "float Load(int3, int)"),
    (tex("Texture2DMS", "float4", 4), "GetSamplePosition", "int",
     "float2 GetSamplePosition(int)"),
    (tex("RWTexture1D", "float"), "Load", "int", "float Load(int)"),
    (tex("RWTexture2D", "float4"), "Load", "int2", "float4 Load(int2)"),
    (tex("RWTexture2DArray", "uint"), "Load", "int3", "uint Load(int3)"),
    (tex("RWTexture3D", "float2"), "Load", "uint3", "float2 Load(int3)"),
    (tex("Buffer", "float4"), "Load", "int", "float4 Load(int)"),
    (tex("RWBuffer", "uint"), "Load", "uint", "uint Load(int)"),
    (ResourceType("StructuredBuffer", PARTICLE), "Load", "int", "Particle Load(int)"),
    (ResourceType("RWStructuredBuffer", PARTICLE), "IncrementCounter", "",
     "uint IncrementCounter()"),
    (ResourceType("RWStructuredBuffer", PARTICLE), "DecrementCounter", "",
     "uint DecrementCounter()"),
    (ResourceType("AppendStructuredBuffer", PARTICLE), "Append", "Particle",
     "void Append(Particle)"),
    (ResourceType("ConsumeStructuredBuffer", PARTICLE), "Consume", "", "Particle Consume()"),
    (tex("ByteAddressBuffer"), "Load", "uint", "uint Load(uint)"),
    (tex("ByteAddressBuffer"), "Load2", "int", "uint2 Load2(uint)"),
    (tex("ByteAddressBuffer"), "Load3", "uint", "uint3 Load3(uint)"),
    (tex("RWByteAddressBuffer"), "Load4", "uint", "uint4 Load4(uint)"),
    (tex("RWByteAddressBuffer"), "Store", "uint uint", "void Store(uint, uint)"),
    (tex("RWByteAddressBuffer"), "Store2", "uint uint2", "void Store2(uint, uint2)"),
    (tex("RWByteAddressBuffer"), "Store3", "uint uint3", "void Store3(uint, uint3)"),
    (tex("RWByteAddressBuffer"), "Store4", "uint uint4", "void Store4(uint, uint4)"),
    (tex("RWByteAddressBuffer"), "InterlockedAdd", "uint uint uint",
     "void InterlockedAdd(uint, uint, out uint)"),
    (tex("RWByteAddressBuffer"), "InterlockedCompareExchange", "uint uint uint uint",
     "void InterlockedCompareExchange(uint, uint, uint, out uint)"),
    (ResourceType("TriangleStream", PARTICLE), "Append", "Particle", "void Append(Particle)"),
    (ResourceType("TriangleStream", PARTICLE), "RestartStrip", "", "void RestartStrip()"),
]


@pytest.mark.parametrize(("kind", "name", "args", "expected"), _sampled_cases(),
                         ids=[f"{k}.{n}({a})" for k, n, a, _ in _sampled_cases()])
def test_sampled_texture_method(kind: str, name: str, args: str, expected: str) -> None:
    assert method(tex(kind), name, args) == (expected, None)


@pytest.mark.parametrize(("kind", "args", "expected"), DIMENSION_CASES,
                         ids=[f"{k}({a})" for k, a, _ in DIMENSION_CASES])
def test_get_dimensions(kind: str, args: str, expected: str) -> None:
    element = None if "ByteAddress" in kind else ty("float4")
    obj = ResourceType(kind, element, 4 if "MS" in kind else None)
    assert method(obj, "GetDimensions", args) == (expected, None)


@pytest.mark.parametrize(("obj", "name", "args", "expected"), OTHER_METHOD_CASES,
                         ids=[f"{o}.{n}({a})" for o, n, a, _ in OTHER_METHOD_CASES])
def test_other_method(obj: Type, name: str, args: str, expected: str) -> None:
    assert method(obj, name, args) == (expected, None)


def test_method_results() -> None:
    resolution = resolve_method(tex("Texture2D", "float"), "SampleLevel",
                                [ty("SamplerState"), ty("float2"), FLOAT])
    assert resolution is not None and resolution.overload is not None
    assert resolution.overload.result == FLOAT
    dims = resolve_method(tex("Texture2D"), "GetDimensions", [ty("uint")] * 4)
    assert dims is not None and dims.overload is not None
    assert dims.overload.out_params == frozenset({1, 2, 3})


@pytest.mark.parametrize(("obj", "name", "args", "error"), [
    (tex("Texture2D"), "Sample", "SamplerState", "arity"),
    (tex("Texture2D"), "Sample", "SamplerComparisonState float2", "no-match"),
    (tex("Texture2D"), "SampleCmp", "SamplerState float2 float", "no-match"),
    (tex("Texture2D"), "Sample", "SamplerState Texture2D", "no-match"),
    (tex("TextureCube"), "Sample", "SamplerState float3 int3", "arity"),
    (tex("Texture2D"), "Load", "float2", "no-match"),
    (tex("Texture2DMS", "float4", 4), "Load", "int2", "arity"),
    (tex("StructuredBuffer", "float4"), "GetDimensions", "uint", "arity"),
    (tex("RWByteAddressBuffer"), "InterlockedExchange", "uint uint", "arity"),
])
def test_method_failures(obj: Type, name: str, args: str, error: str) -> None:
    resolution = resolve_method(obj, name, [ty(a) for a in args.split()])
    assert resolution is not None
    assert (resolution.overload, resolution.error) == (None, error)
    assert resolution.candidates


@pytest.mark.parametrize(("obj", "name"), [
    (tex("TextureCube"), "Load"),
    (tex("Texture3D"), "SampleCmp"),
    (tex("Texture3D"), "Gather"),
    (tex("Texture1D"), "Gather"),
    (tex("Buffer", "float4"), "Sample"),
    (tex("ByteAddressBuffer"), "Store"),
    (tex("StructuredBuffer", "float4"), "Append"),
    (tex("RWTexture2D", "float4"), "Sample"),
    (tex("Texture2D"), "Frobnicate"),
    (SamplerType("SamplerState"), "Sample"),
    (FLOAT, "Sample"),
    (ResourceType("InputPatch", PARTICLE, 3), "Append"),
])
def test_no_such_method(obj: Type, name: str) -> None:
    assert resolve_method(obj, name, []) is None


def test_candidates_come_in_rank_order_and_equal_ranks_in_the_order_tried() -> None:
    # (the best first: a splat beats a truncation; a tie lists both, first shape first)
    resolution = resolve_intrinsic("lerp", [ty("float3"), ty("float3"), FLOAT])
    assert resolution is not None and resolution.error is None
    assert [c.signature() for c in resolution.candidates] == [
        "float3 lerp(float3, float3, float3)", "float lerp(float, float, float)"]
    resolution = resolve_intrinsic("max", [ty("float2x2"), ty("float4")])
    assert resolution is not None and resolution.error == "ambiguous"
    assert [c.signature() for c in resolution.candidates] == [
        "float2x2 max(float2x2, float2x2)", "float4 max(float4, float4)"]
