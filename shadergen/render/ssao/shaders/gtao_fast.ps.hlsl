// gtao_fast.ps.hlsl -- gtao.ps.hlsl's horizon integral (the same samples, horizons and
// arcs), with each sample's arithmetic cut down for a CPU rasteriser, where it, not the
// texel read, is most of a sample's cost:
//  - samples read the full-resolution depth by a point-sampled SampleLevel at a uv that
//    is the centre's plus a multiple of one texel step, not by Load at an integer texel
//    (no per-sample integer conversion, clamp, corner multiply or bounds compare); an
//    off-screen sample is one float test;
//  - a sample's view position is never divided out: with w = depthToView.y - depth its
//    view position is depthToView.x ray / w, so w (s - p) = depthToView.x ray - w p and
//    the horizon cosine dot(s - p, v) / |s - p| and the radius test |s - p| < radius
//    hold for w (s - p) alike (w > 0): one multiply-add per component, no division;
//  - the slice's projected normal by two dot products, the rotation index by bit
//    arithmetic, the first direction by a polynomial (no table, no library cos / sin).
// With the G-buffer's normals and CLAMP_VISIBILITY it is the gtao kernel to float
// rounding (tested).  DEPTH_NORMALS takes the normal from the depth instead (no G-buffer
// read).  CLAMP_VISIBILITY 0 leaves the estimate unclamped above 1: with one slice per
// pixel a slice's estimate may exceed 1 where the mean over slices cannot, so clamping
// before the blur averages the slices would darken (blur_box.ps.hlsl clamps after).
// Output: (visibility, view depth; 0 where no geometry), as gtao.ps.hlsl's.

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
#ifndef CLAMP_VISIBILITY
#define CLAMP_VISIBILITY 1
#endif
#ifndef QUAD_AVERAGE
#define QUAD_AVERAGE 0
#endif

// The 4x4 block's rotation index in Bayer order, common.hlsli rotationIndex's, by bit
// arithmetic (a CPU rasteriser reads a table per lane, as it reads a texture)
float bayerIndex(int2 texel)
{
    int x = texel.x ^ texel.y;
    int y = texel.y;
    return float(((x & 1) << 3) | ((y & 1) << 2) | (x & 2) | ((y >> 1) & 1));
}

// (cos, sin) of pi r for r in [0, 1]: Taylor polynomials about pi / 2 (error < 2e-4),
// a few multiply-adds where the library's cos and sin reduce their argument first
float2 halfTurn(float r)
{
    float u = PI * r - HALF_PI;
    float u2 = u * u;
    float s = u * (1.0f + u2 * (-1.0f / 6.0f + u2 * (1.0f / 120.0f - u2 / 5040.0f)));
    float c = 1.0f + u2 * (-0.5f + u2 * (1.0f / 24.0f + u2 * (-1.0f / 720.0f
                                                               + u2 / 40320.0f)));
    return float2(-s, c);
}

// The values of `a` over this pixel's 2x2 quad: (its own, its x neighbour's, its y
// neighbour's, the diagonal one's), rebuilt from fine derivatives; `sigma` turns each
// derivative from the quad's first pixel's direction to this pixel's.
float4 quadValues(float a, float2 sigma)
{
    float dx = ddx_fine(a);
    float dy = ddy_fine(a);
    float dxy = ddx_fine(dy);
    return float4(a, a + sigma.x * dx, a + sigma.y * dy,
                  a + sigma.x * dx + sigma.y * dy + sigma.x * sigma.y * dxy);
}

SamplerState pointSampler : register(s0);   // nearest, clamped (off-screen is tested)

// The cosine of the highest horizon on one side, starting from the tangent limit.
// `uv`, `ray`: the centre's full-resolution uv and view ray (xy / z); `uvStep`, `rayStep`
// the same for one AO texel along x and y.
float horizonCosine(float2 uv, float2 ray, float2 uvStep, float2 rayStep, float2 direction,
                    float radiusPixels, float jitter, float3 p, float3 v, float limit)
{
    float best = limit;
    float radius2 = aoRadius.x * aoRadius.x;
    [unroll]
    for (int j = 0; j < STEPS; ++j)
    {
        float t = (float(j) + jitter) * (1.0f / float(STEPS));   // no per-pixel division
        float2 offset = round(direction * max(t * t * radiusPixels, float(j + 1)));
        float2 at = uv + offset * uvStep;
        float depth = depthTexture.SampleLevel(pointSampler, at, 0.0f);
        float w = depthToView.y - depth;
        float3 d = float3(ray + offset * rayStep, 1.0f) * depthToView.x - p * w;
        float distance2 = dot(d, d);
        float c = dot(d, v) * rsqrt(max(distance2, 1e-24f));
        float2 edge = abs(at - 0.5f);
        bool inside = depth < 1.0f && distance2 < radius2 * w * w && max(edge.x, edge.y) < 0.5f;
        best = inside ? max(best, c) : best;
    }
    return best;
}

float2 main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    int2 texel = int2(uv * aoSize.xy);
    float2 source = float2(sourceTexel(texel));
    float2 sourceUv = (source + 0.5f) * sourceSize.zw;
    float depth = depthTexture.SampleLevel(pointSampler, sourceUv, 0.0f);
    float2 ray = source * texelToView.xy + texelToView.zw;
    float3 p = float3(ray, 1.0f) * viewDepth(depth);   // finite off geometry too (depth 1)
#if DEPTH_NORMALS
    // the tangent plane from the position's screen derivatives (the 2x2 quad's
    // neighbours), taken before any branch, where derivatives are defined
    float3 n = normalize(cross(ddy(p), ddx(p)));
#endif
#if !QUAD_AVERAGE
    if (depth >= 1.0f)
        return float2(1.0f, 0.0f);
#endif
    float2 uvStep = float(AO_SCALE) * sourceSize.zw;
    float2 rayStep = float(AO_SCALE) * texelToView.xy;
    float3 v = normalize(-p);
#if DEPTH_NORMALS
    n = dot(n, v) < 0.0f ? -n : n;
#else
    float3 n = aoNormal(texel);
#endif
    float radiusPixels = radiusInPixels(p.z);
    float index = fmod(bayerIndex(texel), float(ROTATIONS));
    float rotation = index / float(ROTATIONS);
    float jitter = frac(0.5f + 0.618034f * index);
    float visibility = 0.0f;
    float2 direction = halfTurn(rotation / float(SLICES));
    float2 turn = float2(cos(PI / float(SLICES)), sin(PI / float(SLICES)));
    [unroll]
    for (int s = 0; s < SLICES; ++s)
    {
        // the normal projected onto the slice plane (spanned by v and `side`, which are
        // orthonormal): its length and its angle from v, by two dot products
        float3 side = float3(direction, 0.0f) - v * dot(float3(direction, 0.0f), v);
        side *= rsqrt(max(dot(side, side), 1e-12f));
        float alongV = dot(n, v);
        float alongSide = dot(n, side);
        float length2 = max(alongV * alongV + alongSide * alongSide, 1e-12f);
        float inverse = rsqrt(length2);
        float length = length2 * inverse;
        float cosN = saturate(alongV * inverse);
        // (a normal facing away from v is clamped to the slice's edge, as gtao.ps.hlsl does)
        float sinN = alongV >= 0.0f ? clamp(alongSide * inverse, -1.0f, 1.0f)
                                    : (alongSide >= 0.0f ? 1.0f : -1.0f);
        float plus = clamp(horizonCosine(sourceUv, ray, uvStep, rayStep, direction,
                                         radiusPixels, jitter, p, v, -sinN), -1.0f, 1.0f);
        float minus = clamp(horizonCosine(sourceUv, ray, uvStep, rayStep, -direction,
                                          radiusPixels, jitter, p, v, sinN), -1.0f, 1.0f);
        visibility += length * 0.25f * sliceArcs(plus, minus, cosN, sinN);
        direction = float2(direction.x * turn.x - direction.y * turn.y,
                           direction.x * turn.y + direction.y * turn.x);
    }
#if QUAD_AVERAGE
    // the depth-weighted mean over the 2x2 quad, out of the quad's own lanes (no texel
    // read; blur_quads.ps.hlsl does the rest of the 4x4 box); off geometry z is 0
    bool covered = depth < 1.0f;
    float z = covered ? p.z : 0.0f;
    float own = covered ? max(visibility / float(SLICES), 0.0f) : 1.0f;
    float2 parity = float2(texel & 1);
    float2 sigma = float2(ddx_fine(uv.x) > 0.0f ? 1.0f : -1.0f,
                          ddy_fine(uv.y) > 0.0f ? 1.0f : -1.0f) * (1.0f - 2.0f * parity);
    float4 zs = quadValues(z, sigma);
    float4 values = quadValues(own, sigma);
    float4 weight = saturate(1.0f - abs(zs - z) / (blurParams.x * max(z, 1e-30f)))
                  * step(1e-30f, zs);
    float weights = dot(weight, float4(1.0f, 1.0f, 1.0f, 1.0f));
    return float2(covered && weights > 0.0f ? dot(weight, values) / weights : 1.0f, z);
#elif CLAMP_VISIBILITY
    return float2(saturate(visibility / float(SLICES)), p.z);
#else
    return float2(max(visibility / float(SLICES), 0.0f), p.z);
#endif
}
