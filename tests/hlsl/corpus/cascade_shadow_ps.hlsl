// glslang: -S frag -e main -DCASCADES=4
// Cascaded shadow lookup: Texture2DArray with SampleCmp / SampleCmpLevelZero, GatherRed
// on a Texture2D for a PCF weighting, comparison results used as floats, any/all on
// vectors and a ternary with mixed operand types.

#ifndef CASCADES
#define CASCADES 3
#endif

cbuffer ShadowParams : register(b2)
{
    float4x4 cascadeMatrix[CASCADES];
    float4   cascadeSplits;
    float    depthBias;
    uint     pcfTaps;
    float2   shadowTexel;
};

Texture2DArray<float>  shadowMap   : register(t4);
Texture2D<float>       contactMap  : register(t5);
SamplerComparisonState cmpSampler  : register(s2);
SamplerState           linearClamp : register(s0);

static const float2 kPoisson[8] =
{
    float2(-0.94f, -0.40f), float2(0.95f, -0.77f), float2(-0.09f, -0.93f), float2(0.34f, 0.29f),
    float2(-0.92f, 0.46f),  float2(-0.82f, 0.15f), float2(0.97f, 0.75f),  float2(0.44f, -0.97f)
};

uint selectCascade(float viewDepth)
{
    float4 cmp = viewDepth > cascadeSplits;      // bool4 -> float4
    uint idx = (uint)dot(cmp, 1.0f);
    return min(idx, CASCADES - 1);
}

float pcf(float3 uvz, uint cascade)
{
    float sum = 0;
    uint taps = min(pcfTaps, 8u);
    for (uint i = 0; i < taps; i++)
    {
        float2 o = kPoisson[i] * shadowTexel;
        sum += shadowMap.SampleCmp(cmpSampler, float3(uvz.xy + o, cascade), uvz.z - depthBias);
    }
    return taps > 0 ? sum / taps : shadowMap.SampleCmpLevelZero(cmpSampler, float3(uvz.xy, cascade), uvz.z);
}

float contact(float2 uv, float refDepth)
{
    float4 g = contactMap.GatherRed(linearClamp, uv);
    float4 lit = g >= refDepth;
    return dot(lit, 0.25f);
}

float4 main(float4 pos : SV_Position, float3 worldPos : TEXCOORD0, float viewDepth : TEXCOORD1) : SV_Target
{
    uint c = selectCascade(viewDepth);
    float4 sp = mul(cascadeMatrix[c], float4(worldPos, 1));
    float3 uvz = sp.xyz / sp.w;
    uvz.xy = uvz.xy * float2(0.5f, -0.5f) + 0.5f;

    bool2 inside = uvz.xy >= 0 && uvz.xy <= 1;
    float shadow = all(inside) ? pcf(uvz, c) : 1;
    bool3 bad = isnan(uvz);
    if (any(bad))
        shadow = 1;

    float cs = contact(uvz.xy, uvz.z);
    float tint = (c & 1) ? 0.9f : 1;           // uint condition, mixed int/float arms
    int debug = c == 2 ? 1 : 0.5f;             // float arm truncated to int
    return float4(shadow * cs * tint, c / (float)CASCADES, debug, 1);
}
