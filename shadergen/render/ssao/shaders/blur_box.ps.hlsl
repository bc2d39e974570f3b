// blur_box.ps.hlsl -- a depth-aware 4x4 box blur of the AO target (visibility, view depth)
// in one pass: the 4x4 block of texels x-1..x+2, y-1..y+2 is exactly one period of the
// rotation pattern, so on a plane the 16 rotations average out in one pass; read by
// four gathers of each channel (a gather brings a 2x2 quad for the price of about one
// read on a CPU rasteriser, where separable 5-tap passes cost two passes of five reads).
// A tap weighs saturate(1 - |z - z0| / (blurParams.x z0)) (0 off geometry): AO never
// bleeds across a depth edge.  A box needs no tap order, so the gathers' order is moot.
// The window is centred half an AO texel up and right of the texel, i.e. on the middle
// of the full-resolution pixels the nearest upsampling gives the texel.

#include "common.hlsli"

#ifndef KEEP_DEPTH
#define KEEP_DEPTH 1   // 0: write visibility alone (nothing after reads the depth)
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
    float2 texel = floor(uv * aoSize.xy);
    float2 center = aoTexture.SampleLevel(aoSampler, uv, 0.0f);
    if (center.y <= 0.0f)
        return BLUR_RESULT(center.x, center.y);
    float tolerance = 1.0f / (blurParams.x * center.y);
    float total = 0.0f;
    float weights = 0.0f;
    [unroll]
    for (int k = 0; k < 4; ++k)
    {
        // the quads' shared corners: texel + (0 or 2, 0 or 2), in uv
        float2 corner = (texel + float2(float(k & 1), float(k >> 1)) * 2.0f) * aoSize.zw;
        float4 visibility = aoTexture.GatherRed(aoSampler, corner);
        float4 depth = aoTexture.GatherGreen(aoSampler, corner);
        float4 weight = saturate(1.0f - abs(depth - center.y) * tolerance)
                      * step(1e-30f, depth);
        total += dot(weight, visibility);
        weights += dot(weight, float4(1.0f, 1.0f, 1.0f, 1.0f));
    }
    return BLUR_RESULT(saturate(weights > 0.0f ? total / weights : center.x), center.y);
}
