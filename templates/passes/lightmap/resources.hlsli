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

// The outward unit normal of the edge from `a` to `b` of a triangle of `winding`.
float2 lightmapEdgeNormal(float2 a, float2 b, float winding)
{
    float2 edge = b - a;
    return normalize(float2(edge.y, -edge.x) * winding);
}

// The point LIGHTMAP_SKIRT texels from `at` along the unit direction `direction`.
float2 lightmapOut(float2 at, float2 direction)
{
    return at + direction * LIGHTMAP_SKIRT;
}

// How far out a corner wedge's rim points go (in LIGHTMAP_SKIRTs) for the wedge's two
// chords to enclose the arc of radius LIGHTMAP_SKIRT between edge normals a and b:
// 1 / cos(phi / 4), phi the angle between them.
float lightmapWedgeScale(float2 a, float2 b)
{
    float halfCosine = sqrt(0.5f * (1.0f + dot(a, b)));
    return 1.0f / sqrt(0.5f * (1.0f + halfCosine));
}

// World position of vtxFunc's clip position (xyz) and the triangle's number + 1 (w).
float4 lightmapWorldPosition(float4 clip, uint triangleId)
{
    float4 world = mul(clip, viewProjInv);
    return float4(world.xyz / world.w, float(triangleId) + 1.0f);
}
