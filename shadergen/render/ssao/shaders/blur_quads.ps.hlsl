// blur_quads.ps.hlsl -- the rest of a depth-aware 4x4 box after gtao_fast.ps.hlsl's
// QUAD_AVERAGE (each texel already the depth-weighted mean of its 2x2 quad): the texel
// and the same place in the three neighbouring quads towards which it lies off its
// quad's centre (texels x-2..x+1 for even x, x..x+3 for odd; y alike), four reads where
// a 4x4 box is sixteen texels; each weighted by saturate(1 - |z - z0| / (blurParams.x
// z0)), 0 off geometry; the mean clamped to [0, 1].  Any 4x4 window holds one period of
// the rotation pattern.  Output: visibility, or (visibility, z) with KEEP_DEPTH.

#include "common.hlsli"

#ifndef KEEP_DEPTH
#define KEEP_DEPTH 1
#endif
#if KEEP_DEPTH
#define BLUR_OUTPUT float2
#define BLUR_RESULT(visibility, depth) float2(visibility, depth)
#else
#define BLUR_OUTPUT float
#define BLUR_RESULT(visibility, depth) (visibility)
#endif

Texture2D<float2> aoTexture : register(t4);
SamplerState aoSampler : register(s0);   // clamped at the edges

BLUR_OUTPUT main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    float2 center = aoTexture.SampleLevel(aoSampler, uv, 0.0f);
    if (center.y <= 0.0f)
        return BLUR_RESULT(center.x, center.y);
    // towards the neighbouring quads: -2 texels for an even texel, +2 for an odd one
    float2 parity = frac(floor(uv * aoSize.xy) * 0.5f) * 2.0f;
    float2 step2 = (parity * 4.0f - 2.0f) * aoSize.zw;
    float tolerance = 1.0f / (blurParams.x * center.y);
    float2 a = aoTexture.SampleLevel(aoSampler, uv + float2(step2.x, 0.0f), 0.0f);
    float2 b = aoTexture.SampleLevel(aoSampler, uv + float2(0.0f, step2.y), 0.0f);
    float2 c = aoTexture.SampleLevel(aoSampler, uv + step2, 0.0f);
    float3 depth = float3(a.y, b.y, c.y);
    float3 weight = saturate(1.0f - abs(depth - center.y) * tolerance) * step(1e-30f, depth);
    float total = center.x + dot(weight, float3(a.x, b.x, c.x));
    float weights = 1.0f + dot(weight, float3(1.0f, 1.0f, 1.0f));
    return BLUR_RESULT(saturate(total / weights), center.y);
}
