// surface_common.hlsli — small helpers shared by several sample surfaces.
// Included as #include "include/surface_common.hlsli" from normal_mapped.surf.hlsl,
// two_layer_blend.surf.hlsl and helpers_loops.surf.hlsl.
#ifndef SURFACE_COMMON_HLSLI
#define SURFACE_COMMON_HLSLI

#define SURF_PI      3.14159265f
#define SURF_EPSILON 1e-4f
#define SQR(x)       ((x) * (x))

// Rec. 709 luma.
float luminance(float3 c)
{
    return dot(c, float3(0.2126f, 0.7152f, 0.0722f));
}

// Two-channel (BC5 / RG) tangent-space normal: rebuild z from x and y.
float3 unpackNormalRG(float2 rg)
{
    float3 n;
    n.xy = rg * 2.0f - 1.0f;
    n.z = sqrt(saturate(1.0f - dot(n.xy, n.xy)));
    return n;
}

// Blend two layers by a mask, sharpened by per-layer heights (a "height lerp").
float heightBlendWeight(float mask, float height0, float height1, float sharpness)
{
    float h = lerp(height0, height1, mask) + (mask - 0.5f);
    return saturate((h - 0.5f) * sharpness + 0.5f);
}

// Schlick's Fresnel approximation with a scalar F0.
float fresnelSchlick(float cosTheta, float f0)
{
    float m = saturate(1.0f - cosTheta);
    float m2 = SQR(m);
    return f0 + (1.0f - f0) * m2 * m2 * m;
}

#endif // SURFACE_COMMON_HLSLI
