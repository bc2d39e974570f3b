// angle_ao.ps.hlsl -- the "Angle based SSAO" article's method, at the AO resolution.
//
// PAIRS pairs of samples placed symmetrically about the shading point p in screen
// space (a nearly uniform pattern of directions and distances, rotated by one of
// ROTATIONS angles chosen by the pixel's place in its 4x4 block).  Per pair, the
// angles theta1, theta2 between the view vector v and the directions from p to the
// two samples; the pair's AO is min((theta1 + theta2) / pi, 1) -- 1 on a plane,
// less in a crease.  A sample whose depth differs from p's by more than farDepth.x
// is moved towards the point on the other sample's plane (the "pink point": where
// its view ray meets the line through p and the other sample), fully at
// farDepth.y; a pair with no, one or two far samples has weight 1, 0.5 or 0 and
// the weighted AO is renormalised.  USE_NORMALS clamps both angles to the tangent
// plane of the pixel's normal.  ACOS_MODE picks the arc-cosine (common.hlsli).
// Output: (visibility, view depth; 0 where no geometry), for the blur and upsampling.

#include "common.hlsli"

#ifndef PAIRS
#define PAIRS 6
#endif
#ifndef ROTATIONS
#define ROTATIONS 16
#endif
#ifndef USE_NORMALS
#define USE_NORMALS 0
#endif

// The pink point for far sample `far`, given the valid sample `valid` of its pair.
float3 planePoint(float3 p, float3 valid, float3 far)
{
    float3 u = p - valid;
    float3 ru = cross(far, u);
    float denominator = dot(ru, ru);
    float t = denominator > 1e-12f ? dot(cross(p, u), ru) / denominator : -1.0f;
    return t > 0.0f ? far * t : 2.0f * p - valid;
}

// How far a sample is: 0 near, 1 fully replaced (also off-screen and background).
float farness(float4 sample, float3 p)
{
    float difference = abs(sample.z - p.z);
    float far = saturate((difference - farDepth.x) / max(farDepth.y - farDepth.x, 1e-6f));
    return sample.w <= 0.0f ? 1.0f : far;
}

float cosineTo(float3 p, float3 s, float3 v)
{
    float3 d = s - p;
    return dot(d, v) * rsqrt(max(dot(d, d), 1e-12f));
}

float2 main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    int2 texel = int2(uv * aoSize.xy);
    float4 center = aoPosition(texel);
    if (center.w <= 0.0f)
        return float2(1.0f, 0.0f);
    float3 p = center.xyz;
    float3 v = normalize(-p);
    float radiusPixels = radiusInPixels(p.z);
    float rotation = fmod(rotationIndex(texel), float(ROTATIONS)) / float(ROTATIONS);
#if USE_NORMALS
    float3 n = aoNormal(texel);
#endif
    float total = 0.0f;
    float weights = 0.0f;
    // pair k at angle pi (k + rotation) / PAIRS: the first by one sine and cosine, the
    // others turned from it (trigonometry is much of a CPU rasteriser's per-pixel cost)
    float first = PI * rotation / float(PAIRS);
    float2 direction = float2(cos(first), sin(first));
    float2 turn = float2(cos(PI / float(PAIRS)), sin(PI / float(PAIRS)));
    [unroll]
    for (int k = 0; k < PAIRS; ++k)
    {
        float distance = 0.15f + 0.85f * frac(0.5f + 0.618034f * float(k));
        int2 offset = int2(round(direction * max(distance * radiusPixels, 1.0f)));
        float4 a = aoPosition(texel + offset);
        float4 b = aoPosition(texel - offset);
        float farA = farness(a, p);
        float farB = farness(b, p);
        // a pair of two far samples weighs 0 (its AO, finite, adds nothing); the farther
        // sample moves towards its pink point; selects, not branches, as a CPU's vectors
        // run both sides of a branch anyway
        float weight = (farA >= 1.0f ? 0.0f : 0.5f) + (farB >= 1.0f ? 0.0f : 0.5f);
        bool aFarther = farA >= farB;
        float3 farther = aFarther ? a.xyz : b.xyz;
        float3 other = aFarther ? b.xyz : a.xyz;
        float3 pink = lerp(farther, planePoint(p, other, farther), aFarther ? farA : farB);
        float3 sa = aFarther && farA > 0.0f ? pink : a.xyz;
        float3 sb = aFarther ? b.xyz : pink;
        float cosA = cosineTo(p, sa, v);
        float cosB = cosineTo(p, sb, v);
#if USE_NORMALS
        float3 slice = normalize(cross(p, float3(direction, 0.0f)));
        float3 projected = n - slice * dot(n, slice);
        float3 tangent = cross(slice, projected);
        float3 side = float3(direction, 0.0f) - v * dot(float3(direction, 0.0f), v);
        tangent *= (dot(tangent, side) >= 0.0f ? 1.0f : -1.0f)
                   * rsqrt(max(dot(tangent, tangent), 1e-12f));
        cosA = max(cosA, dot(tangent, v));
        cosB = max(cosB, -dot(tangent, v));
#endif
        float ao = min((acosApprox(cosA) + acosApprox(cosB)) / PI, 1.0f);
        total += weight * ao;
        weights += weight;
        direction = float2(direction.x * turn.x - direction.y * turn.y,
                           direction.x * turn.y + direction.y * turn.x);
    }
    return float2(weights > 0.0f ? total / weights : 1.0f, p.z);
}
