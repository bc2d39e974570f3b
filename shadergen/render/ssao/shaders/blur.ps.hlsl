// blur.ps.hlsl -- one axis (BLUR_AXIS 0: x, 1: y) of a separable, depth-aware bilateral
// blur of the AO target (visibility, view depth).  Taps at -2..2 texels weighted 1/2, 1,
// 1, 1, 1/2: a box one 4x4 rotation period wide, so the rotation pattern averages out
// exactly on a plane.  Each tap is also weighted by its distance from the centre's
// tangent plane relative to the centre's depth (blurParams.x), so AO never bleeds across
// depth edges; tap positions come from their depth (common.hlsli aoViewPosition), so a
// tap is one texel read.  BLUR_PLANE 0 weighs by the depth difference instead (no normal
// read, half the cost on llvmpipe; blurs less on surfaces seen at grazing angles).

#include "common.hlsli"

#ifndef BLUR_AXIS
#define BLUR_AXIS 0
#endif
#ifndef BLUR_PLANE
#define BLUR_PLANE 1
#endif

Texture2D<float2> aoTexture : register(t4);

float2 main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    int2 texel = int2(uv * aoSize.xy);
    float2 center = aoTexture.Load(int3(texel, 0));
    if (center.y <= 0.0f)
        return center;
#if BLUR_PLANE
    float3 p = aoViewPosition(texel, center.y);
    float3 n = aoNormal(texel);
#endif
    float tolerance = 1.0f / (blurParams.x * center.y);
    int2 step = BLUR_AXIS == 0 ? int2(1, 0) : int2(0, 1);
    float total = center.x;   // the centre tap: weight 1, at distance 0 from its own plane
    float weights = 1.0f;
    [unroll]
    for (int k = -2; k <= 2; ++k)
    {
        if (k == 0)
            continue;
        int2 at = clamp(texel + step * k, int2(0, 0), int2(aoSize.xy) - 1);
        float2 s = aoTexture.Load(int3(at, 0));
#if BLUR_PLANE
        float distance = abs(dot(aoViewPosition(at, s.y) - p, n));
#else
        float distance = abs(s.y - center.y);
#endif
        float weight = (abs(k) == 2 ? 0.5f : 1.0f) * saturate(1.0f - distance * tolerance)
                     * (s.y > 0.0f ? 1.0f : 0.0f);
        total += weight * s.x;
        weights += weight;
    }
    return float2(weights > 0.0f ? total / weights : center.x, center.y);
}
