// What the `lightmap` pass's geometry stage computes, as HLSL that shadergen translates
// like any other code (registers reserved for passes: b4-b7, t64-t127, s12-s15, u4-u7;
// this pass declares no resources).  Texel space: x = u R, y = v R for an R x R target.
static const float LIGHTMAP_SKIRT = 0.70710678f;  // half a texel diagonal, in texels
static const float LIGHTMAP_NEAR = 0.1f;          // depth of the triangle itself
static const float LIGHTMAP_FAR = 0.9f;           // depth at the skirt's outer edge

// Clip position of a texel-space point (x = 2u - 1, y = 1 - 2v) at `depth`.
float4 lightmapTexelToClip(float2 texel, float depth)
{
    float2 ndc = texel * renderTargetSizeInv * 2.0f;
    return float4(ndc.x - 1.0f, 1.0f - ndc.y, depth, 1.0f);
}

// The texel-space position of a uv.
float2 lightmapTexel(float2 uv)
{
    return uv / renderTargetSizeInv;
}

// +1 or -1 by the winding of the texel-space triangle abc, 0 when it has no area.
float lightmapWinding(float2 a, float2 b, float2 c)
{
    float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    return abs(area) < 1e-8f ? 0.0f : sign(area);
}

// The corner `at` moved outwards so that both its edges (from `before`, to `after`) move
// LIGHTMAP_SKIRT texels out; the miter is at most three times that.
float2 lightmapOuterCorner(float2 before, float2 at, float2 after, float winding)
{
    float2 e0 = at - before;
    float2 e1 = after - at;
    float2 n0 = normalize(float2(e0.y, -e0.x) * winding);
    float2 n1 = normalize(float2(e1.y, -e1.x) * winding);
    float2 offset = (n0 + n1) * (LIGHTMAP_SKIRT / max(1.0f + dot(n0, n1), 1e-3f));
    return at + offset * min(1.0f, 3.0f * LIGHTMAP_SKIRT / max(length(offset), 1e-6f));
}

// World position of vtxFunc's clip position (xyz) and the triangle's number + 1 (w).
float4 lightmapWorldPosition(float4 clip, uint triangleId)
{
    float4 world = mul(clip, viewProjInv);
    return float4(world.xyz / world.w, float(triangleId) + 1.0f);
}
