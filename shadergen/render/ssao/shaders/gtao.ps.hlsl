// gtao.ps.hlsl -- a cosine-weighted horizon integral in the style of GTAO (Jimenez et
// al. 2016), at the AO resolution: the better-founded variant beside the article's.
//
// SLICES screen-space directions per pixel (rotated by the 4x4 block pattern); on
// each, STEPS samples per side find the highest horizon within the AO radius (a
// sample farther than aoRadius.x in 3D does not count, as a ray-traced AO ray would
// not be blocked by it); the horizons are clamped to the hemisphere of the normal
// projected onto the slice, and the slice's cosine-weighted visible arc is
//     |n'| / 4 * sum over both sides of (cos n + 2 h sin n - cos(2 h - n))
// with n the projected normal's angle from the view vector.  The mean over slices
// estimates the cosine-weighted visibility the ray-traced truth measures.
// Output: (visibility, view depth; 0 where no geometry), for the blur and upsampling.

#include "common.hlsli"

#ifndef SLICES
#define SLICES 2
#endif
#ifndef STEPS
#define STEPS 3
#endif
#ifndef ROTATIONS
#define ROTATIONS 16
#endif

// The cosine of the highest horizon on one side, starting from the tangent limit.
float horizonCosine(int2 texel, float2 direction, float radiusPixels, float jitter,
                    float3 p, float3 v, float limit)
{
    float best = limit;
    [unroll]
    for (int j = 0; j < STEPS; ++j)
    {
        float t = (float(j) + jitter) / float(STEPS);
        float2 offset = direction * max(t * t * radiusPixels, float(j + 1));
        float4 s = aoPosition(texel + int2(round(offset)));
        float3 d = s.xyz - p;
        float distance2 = dot(d, d);
        float c = dot(d, v) * rsqrt(max(distance2, 1e-12f));
        bool inside = s.w > 0.0f && distance2 < aoRadius.x * aoRadius.x;
        best = inside ? max(best, c) : best;
    }
    return best;
}

float2 main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    int2 texel = int2(uv * aoSize.xy);
    float4 center = aoPosition(texel);
    if (center.w <= 0.0f)
        return float2(1.0f, 0.0f);
    float3 p = center.xyz;
    float3 v = normalize(-p);
    float3 n = aoNormal(texel);
    float radiusPixels = radiusInPixels(p.z);
    float index = fmod(rotationIndex(texel), float(ROTATIONS));
    float rotation = index / float(ROTATIONS);
    float jitter = frac(0.5f + 0.618034f * index);
    float visibility = 0.0f;
    // slice s at angle pi (s + rotation) / SLICES: the first by one sine and cosine, the
    // others turned from it (trigonometry is most of a CPU rasteriser's per-pixel cost)
    float first = PI * rotation / float(SLICES);
    float2 direction = float2(cos(first), sin(first));
    float2 turn = float2(cos(PI / float(SLICES)), sin(PI / float(SLICES)));
    [unroll]
    for (int s = 0; s < SLICES; ++s)
    {
        float3 side = float3(direction, 0.0f) - v * dot(float3(direction, 0.0f), v);
        side = normalize(side);
        float3 axis = cross(v, side);
        float3 projected = n - axis * dot(n, axis);
        float length = sqrt(max(dot(projected, projected), 1e-12f));
        float cosN = saturate(dot(projected, v) / length);
        // the normal's angle n from v on the slice (sign: towards `side`), by its sine
        float sinN = (dot(projected, side) >= 0.0f ? 1.0f : -1.0f)
                   * sqrt(saturate(1.0f - cosN * cosN));
        float plus = clamp(horizonCosine(texel, direction, radiusPixels, jitter, p, v, -sinN),
                           -1.0f, 1.0f);
        float minus = clamp(horizonCosine(texel, -direction, radiusPixels, jitter, p, v, sinN),
                            -1.0f, 1.0f);
        visibility += length * 0.25f * sliceArcs(plus, minus, cosN, sinN);
        direction = float2(direction.x * turn.x - direction.y * turn.y,
                           direction.x * turn.y + direction.y * turn.x);
    }
    return float2(saturate(visibility / float(SLICES)), p.z);
}
