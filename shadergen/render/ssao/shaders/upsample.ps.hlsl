// upsample.ps.hlsl -- the AO target (visibility, view depth) back to full resolution.
// AO texel (i, j) holds full-resolution texel (scale i, scale j) (prepare.ps.hlsl), so a
// full-resolution texel has up to four AO texels around it with bilinear weights; each
// is also weighted by how close its view depth is to this texel's (blurParams.x,
// relative), so edges stay sharp.  UPSAMPLE_NEAREST takes the AO texel of the block
// instead (the article's recipe, which has no filtering).  UPSAMPLE_GATHER reads the four
// AO texels with two gathers (visibility, depth) instead of four loads: the same weights.

#include "common.hlsli"

#ifndef UPSAMPLE_NEAREST
#define UPSAMPLE_NEAREST 0
#endif
#ifndef UPSAMPLE_GATHER
#define UPSAMPLE_GATHER 0
#endif

Texture2D<float2> aoTexture : register(t4);
SamplerState aoSampler : register(s0);   // clamped at the edges, as the loads are

float main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    int2 texel = int2(uv * sourceSize.xy);
    int scale = AO_SCALE;
    int2 base = texel / scale;
#if UPSAMPLE_NEAREST
    return aoTexture.Load(int3(base, 0)).x;
#else
    float depth = depthTexture.Load(int3(texel, 0));
    if (depth >= 1.0f)
        return 1.0f;
    float z = viewDepth(depth);
    float2 fraction = float2(texel - base * scale) / float(scale);
    float tolerance = 1.0f / (blurParams.x * z);
    float total = 0.0f;
    float weights = 0.0f;
    float nearestAo = 1.0f;
    float nearestDifference = 1e30f;
#if UPSAMPLE_GATHER
    // a gather's texels come as (0, 1), (1, 1), (1, 0), (0, 0): reorder to k's corners
    float2 corners = (float2(base) + 1.0f) * aoSize.zw;
    float4 visibilities = aoTexture.GatherRed(aoSampler, corners).wzxy;
    float4 depths = aoTexture.GatherGreen(aoSampler, corners).wzxy;
#endif
    [unroll]
    for (int k = 0; k < 4; ++k)
    {
        int2 corner = int2(k & 1, k >> 1);
        float2 bilinear = lerp(1.0f - fraction, fraction, float2(corner));
#if UPSAMPLE_GATHER
        float2 s = float2(visibilities[k], depths[k]);
#else
        float2 s = aoTexture.Load(int3(min(base + corner, int2(aoSize.xy) - 1), 0));
#endif
        float difference = s.y > 0.0f ? abs(s.y - z) : 1e30f;
        float weight = bilinear.x * bilinear.y * saturate(1.0f - difference * tolerance);
        total += weight * s.x;
        weights += weight;
        if (difference < nearestDifference)
        {
            nearestDifference = difference;
            nearestAo = s.x;
        }
    }
    return weights > 1e-4f ? total / weights : nearestAo;
#endif
}
