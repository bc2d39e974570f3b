// glslang: -S frag -e main -I include -DPCF_TAPS=16
// Cascaded shadow lookup: cascade chosen by view depth, a Texture2DArray of shadow maps,
// SamplerComparisonState + SampleCmpLevelZero over a Poisson disk rotated per pixel.
#include "common.hlsli"

#define NUM_CASCADES 4

cbuffer ShadowConstants : register(b3)
{
    row_major float4x4 cascadeViewProj[NUM_CASCADES] : packoffset(c0);
    float4             cascadeSplits                 : packoffset(c16);  // view-space far depth per cascade
    float2             shadowTexelSize               : packoffset(c17.x);
    float              depthBias                     : packoffset(c17.z);
    float              filterRadius                  : packoffset(c17.w);
};

Texture2DArray<float>  shadowMaps    : register(t8);
SamplerComparisonState shadowSampler : register(s2);

static const float2 kPoisson[16] =
{
    float2(-0.94201624f, -0.39906216f), float2( 0.94558609f, -0.76890725f),
    float2(-0.09418410f, -0.92938870f), float2( 0.34495938f,  0.29387760f),
    float2(-0.91588581f,  0.45771432f), float2(-0.81544232f, -0.87912464f),
    float2(-0.38277543f,  0.27676845f), float2( 0.97484398f,  0.75648379f),
    float2( 0.44323325f, -0.97511554f), float2( 0.53742981f, -0.47373420f),
    float2(-0.26496911f, -0.41893023f), float2( 0.79197514f,  0.19090188f),
    float2(-0.24188840f,  0.99706507f), float2(-0.81409955f,  0.91437590f),
    float2( 0.19984126f,  0.78641367f), float2( 0.14383161f, -0.14100790f),
};

struct PSInput
{
    float4 position  : SV_Position;
    float3 worldPos  : TEXCOORD0;
    float  viewDepth : TEXCOORD1;
};

uint selectCascade(float viewDepth)
{
    float4 past = step(cascadeSplits, viewDepth.xxxx);   // 1 for every split we are beyond
    return min((uint)dot(past, 1.0f.xxxx), NUM_CASCADES - 1);
}

float sampleShadowPCF(float3 worldPos, uint cascade, float2 pixel)
{
    float4 lp = mul(float4(worldPos, 1.0f), cascadeViewProj[cascade]);
    float3 uvz = lp.xyz / lp.w;
    float2 uv = uvz.xy * float2(0.5f, -0.5f) + 0.5f;
    float compareDepth = uvz.z - depthBias * (cascade + 1);

    [branch]
    if (any(uv < 0.0f) || any(uv > 1.0f))
        return 1.0f;

    float s, c;
    sincos(interleavedGradientNoise(pixel) * TWO_PI, s, c);
    float2x2 rot = float2x2(c, -s, s, c);

    float lit = 0.0f;
    [unroll]
    for (int i = 0; i < PCF_TAPS; ++i)
    {
        float2 offset = mul(kPoisson[i], rot) * shadowTexelSize * filterRadius;
        lit += shadowMaps.SampleCmpLevelZero(shadowSampler, float3(uv + offset, cascade), compareDepth);
    }
    return lit / PCF_TAPS;
}

float4 main(PSInput input) : SV_Target
{
    uint cascade = selectCascade(input.viewDepth);
    float shadow = sampleShadowPCF(input.worldPos, cascade, input.position.xy);

    // Debug tint per cascade, blended in at 10%.
    static const float3 kCascadeTint[NUM_CASCADES] =
    {
        float3(1, 0.5, 0.5), float3(0.5, 1, 0.5), float3(0.5, 0.5, 1), float3(1, 1, 0.5)
    };
    return float4(lerp(shadow.xxx, kCascadeTint[cascade] * shadow, 0.1f), 1.0f);
}
