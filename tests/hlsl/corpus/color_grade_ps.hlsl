// glslang: -S frag -e main -I include
// Color grading: a 3D LUT, lift/gamma/gain, user overloads that share a name with an
// intrinsic (max(float3) -> the largest component), float1 values splatted to float3,
// ternaries mixing int/uint/float/bool and comparison results used as floats.
#include "common.hlsli"

cbuffer Grading : register(b0)
{
    float4 lift;          // rgb + master in w
    float4 gamma;
    float4 gain;
    float  lutStrength;
    uint   lutSize;
    int    debugSplit;    // -1 = off
    bool   applyDither;
};

Texture2D<float4> sceneColor : register(t0);
Texture3D<float4> gradingLut : register(t1);
SamplerState      linearClamp : register(s0);

// Component-wise reductions named after the intrinsics they build on.
float max(float3 v) { return max(max(v.x, v.y), v.z); }
float min(float3 v) { return min(min(v.x, v.y), v.z); }

float3 liftGammaGain(float3 c)
{
    float1 masterLift = lift.w;
    float1 masterGain = gain.w;
    float3 l = masterLift;                       // float1 splats like a scalar
    float3 g = masterGain;
    l += lift.rgb;
    g *= gain.rgb;
    float3 x = saturate(c * g + l * (1 - c));
    return pow(x, 1.0f / max(gamma.rgb, float3(1e-3f, 1e-3f, 1e-3f)));
}

float3 applyLut(float3 c)
{
    float scale = (lutSize - 1.0f) / lutSize;
    float offset = 0.5f / lutSize;
    float3 graded = gradingLut.SampleLevel(linearClamp, saturate(c) * scale + offset, 0).rgb;
    return lerp(c, graded, lutStrength);
}

float3 saturation(float3 c, float amount)
{
    float hi = max(c);
    float lo = min(c);
    float sat = hi > 0 ? (hi - lo) / hi : 0;
    return lerp(luminance(c).xxx, c, amount * (sat < 0.95f) + (sat >= 0.95f));
}

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target
{
    float3 c = sceneColor.SampleLevel(linearClamp, uv, 0).rgb;
    float3 graded = applyLut(liftGammaGain(c));
    graded = saturation(graded, 1.1f);

    int px = (int)pos.x;
    bool split = debugSplit >= 0 && px < debugSplit;
    float3 result = split ? c : graded;

    float noise = applyDither ? interleavedGradientNoise(pos.xy) / 255.0f : 0;
    result += noise - 0.5f / 255.0f * applyDither;
    uint lineMask = (px == debugSplit) ? 1u : 0;
    result = lerp(result, float3(1, 0, 0), lineMask);
    return float4(linearToSrgb(result), max(result));
}
