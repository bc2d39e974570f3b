// glslang: -S frag -e main -I include -DACOS_APPROX=2
// Angle-based SSAO (depth-only variant) at half resolution: 6 paired samples per pixel,
// per-pair AO = min((θleft + θright) / π, 1), the far sample of a pair replaced by a point
// on the near sample's plane, pair weights 1 / 0.5 / 0 with re-normalisation, and a
// 4x4-pixel block of 16 pattern rotations. ACOS_APPROX picks acos (0), the linear
// π(1 - x)/2 (1) or the quadratic π(1 - sign(x)x²)/2 (2).
#include "common.hlsli"

#ifndef ACOS_APPROX
#define ACOS_APPROX 0
#endif
#define NUM_PAIRS 6

cbuffer SSAOParams : register(b0)
{
    float4x4 invProj;
    float2   depthTexelSize;
    float    radiusPixels;
    float    maxDepthDelta;   // view-space distance beyond which a sample is "far"
    float    strength;
};

Texture2D<float> depthTex   : register(t0);    // hardware depth, half resolution
SamplerState     pointClamp : register(s0);

static const float2 kPairDirections[NUM_PAIRS] =
{
    float2(1.0f, 0.0f),        float2(0.5f, 0.8660254f),  float2(-0.5f, 0.8660254f),
    float2(0.7071068f, 0.7071068f) * 0.5f, float2(-0.7071068f, 0.7071068f) * 0.5f, float2(0.0f, 0.75f),
};

float fastAcos(float x)
{
#if ACOS_APPROX == 1
    return PI * (1.0f - x) * 0.5f;
#elif ACOS_APPROX == 2
    return PI * (1.0f - sign(x) * x * x) * 0.5f;
#else
    return acos(clamp(x, -1.0f, 1.0f));
#endif
}

float3 viewPosition(float2 uv)
{
    float z = depthTex.SampleLevel(pointClamp, uv, 0);
    float4 clip = float4(uv * float2(2.0f, -2.0f) + float2(-1.0f, 1.0f), z, 1.0f);
    float4 v = mul(clip, invProj);
    return v.xyz / v.w;
}

float pairOcclusion(float3 P, float3 left, float3 right, out float weight)
{
    float3 dl = left - P, dr = right - P;
    bool farL = abs(dl.z) > maxDepthDelta;
    bool farR = abs(dr.z) > maxDepthDelta;
    weight = farL && farR ? 0.0f : (farL || farR ? 0.5f : 1.0f);

    // Replace a far sample by its mirror on the plane through P and the near sample.
    if (farL && !farR)
        dl = -dr;
    else if (farR && !farL)
        dr = -dl;

    float cosAngle = dot(normalize(dl), normalize(dr));
    return min(fastAcos(cosAngle) / PI, 1.0f);
}

float4 main(float4 position : SV_Position, float2 uv : TEXCOORD0) : SV_Target
{
    float3 P = viewPosition(uv);
    uint2 block = (uint2)position.xy & 3u;
    float angle = (block.x + block.y * 4u) * (PI / 16.0f);
    float s, c;
    sincos(angle, s, c);
    float2x2 rot = { c, s, -s, c };

    float ao = 0.0f, totalWeight = 0.0f;
    [unroll]
    for (int i = 0; i < NUM_PAIRS; ++i)
    {
        float2 offset = mul(kPairDirections[i], rot) * radiusPixels * depthTexelSize;
        float w;
        float a = pairOcclusion(P, viewPosition(uv + offset), viewPosition(uv - offset), w);
        ao += a * w;
        totalWeight += w;
    }
    ao = totalWeight > 0.0f ? ao / totalWeight : 1.0f;
    return pow(saturate(ao), strength).xxxx;
}
