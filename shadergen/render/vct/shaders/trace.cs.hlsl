// Cone tracing: at each trace texel (the full-resolution pixel at its block's corner,
// position rebuilt from window depth through viewProjInv, normal from the G-buffer)
// `cones` cones about the normal, their axes spread over the hemisphere with a cosine
// weighting (so every cone weighs the same and their mean is irradiance / pi), each
// marched front to back through the pre-filtered radiance: the mip level follows the
// cone's diameter, premultiplied samples are composited until opaque.  AO: the
// opacity the cones meet within `aoDistance` (what the ray-traced AO truth counts:
// the share of cosine-weighted rays blocked within the radius).  Out: rgb indirect
// light (the light buffer's units), a ambient visibility.
#include "common.hlsli"

#define MAX_CONES 32

cbuffer TraceConstants : register(b0)
{
    float4 volumeMin;    // xyz the volume's lowest corner, w voxel size
    float4 volumeInfo;   // x N, y aniso levels above the base (0: isotropic chain), z levels, w anisotropic (1) or not
    float4 traceInfo;    // x trace width, y trace height, z full width, w full height
    float4 coneInfo;     // x cones, y tan(half aperture), z largest distance, w AO distance
    float4 marchInfo;    // x step (of the diameter), y start offset (voxels), z resolution divisor, w footprint limit
    float4 inverseRow0;  // viewProjInv, rows
    float4 inverseRow1;
    float4 inverseRow2;
    float4 inverseRow3;
    float4 coneAxis[MAX_CONES];  // xyz tangent-space axes (z along the normal)
};

Texture2D<float> depthTex : register(t0);
Texture2D<float4> gbufferTex : register(t1);
Texture3D<float4> baseVolume : register(t2);
Texture3D<float4> volumePX : register(t3);
Texture3D<float4> volumeNX : register(t4);
Texture3D<float4> volumePY : register(t5);
Texture3D<float4> volumeNY : register(t6);
Texture3D<float4> volumePZ : register(t7);
Texture3D<float4> volumeNZ : register(t8);
SamplerState samplerVolume : register(s0);
RWTexture2D<float4> traced : register(u0);

float4 anisotropic(float3 uvw, float3 direction, float lod)
{
    float3 weight = direction * direction;
    float4 x = direction.x > 0.0f ? volumePX.SampleLevel(samplerVolume, uvw, lod)
                                  : volumeNX.SampleLevel(samplerVolume, uvw, lod);
    float4 y = direction.y > 0.0f ? volumePY.SampleLevel(samplerVolume, uvw, lod)
                                  : volumeNY.SampleLevel(samplerVolume, uvw, lod);
    float4 z = direction.z > 0.0f ? volumePZ.SampleLevel(samplerVolume, uvw, lod)
                                  : volumeNZ.SampleLevel(samplerVolume, uvw, lod);
    return weight.x * x + weight.y * y + weight.z * z;
}

float4 sampleVolume(float3 uvw, float3 direction, float lod)
{
    if (volumeInfo.w < 0.5f || lod <= 0.0f)
        return baseVolume.SampleLevel(samplerVolume, uvw, lod);
    if (lod < 1.0f)
        return lerp(baseVolume.SampleLevel(samplerVolume, uvw, 0.0f),
                    anisotropic(uvw, direction, 0.0f), lod);
    return anisotropic(uvw, direction, lod - 1.0f);
}

// (rgb light, a occlusion) of one cone from `origin` along unit `direction`, `rise` its
// cosine to the normal.  The footprint (mip level) is also kept below `footprint` times
// the sample's height over the surface: a coarser one would filter in the surface's own
// voxels (self-illumination, the classic VCT artefact on the floor under a cone).
float4 cone(float3 origin, float3 direction, float rise)
{
    float voxel = volumeMin.w;
    float extent = volumeInfo.x * voxel;
    float maxLod = volumeInfo.z - 1.0f;
    float3 light = float3(0.0f, 0.0f, 0.0f);
    float alpha = 0.0f;
    float occlusion = 0.0f;
    float t = voxel;
    for (int step = 0; step < 256; ++step)
    {
        if (alpha >= 0.98f || t > coneInfo.z)
            break;
        float diameter = max(voxel, 2.0f * t * coneInfo.y);
        float height = voxel * marchInfo.y + t * rise;
        float lod = log2(max(voxel, min(diameter, height * marchInfo.w)) / voxel);
        if (lod > maxLod)
            break;
        float3 uvw = (origin + direction * t - volumeMin.xyz) / extent;
        if (any(uvw < 0.0f) || any(uvw > 1.0f))
            break;
        float4 s = sampleVolume(uvw, direction, lod);
        light += (1.0f - alpha) * s.rgb;
        if (t < coneInfo.w)
            occlusion += (1.0f - alpha) * s.a;
        alpha += (1.0f - alpha) * s.a;
        t += diameter * marchInfo.x;
    }
    return float4(light, occlusion);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    if (id.x >= (uint)traceInfo.x || id.y >= (uint)traceInfo.y)
        return;
    int2 pixel = min(int2(id.xy) * int(marchInfo.z), int2(traceInfo.zw) - 1);
    float depth = depthTex.Load(int3(pixel, 0));
    if (depth >= 1.0f)
    {
        traced[id.xy] = float4(0.0f, 0.0f, 0.0f, 1.0f);
        return;
    }
    float2 ndc = float2((pixel.x + 0.5f) / traceInfo.z * 2.0f - 1.0f,
                        1.0f - (pixel.y + 0.5f) / traceInfo.w * 2.0f);
    float4 world = mulRows(float4(ndc, 2.0f * depth - 1.0f, 1.0f),
                           inverseRow0, inverseRow1, inverseRow2, inverseRow3);
    float3 position = world.xyz / world.w;
    float3 normal = gbufferTex.Load(int3(pixel, 0)).xyz * 2.0f - 1.0f;
    normal = normal / max(length(normal), 1e-6f);
    float3 helper = abs(normal.y) < 0.99f ? float3(0.0f, 1.0f, 0.0f) : float3(1.0f, 0.0f, 0.0f);
    float3 tangent = normalize(cross(helper, normal));
    float3 bitangent = cross(normal, tangent);
    float3 origin = position + normal * (volumeMin.w * marchInfo.y);
    float4 sum = float4(0.0f, 0.0f, 0.0f, 0.0f);
    int cones = int(coneInfo.x);
    for (int i = 0; i < cones; ++i)
    {
        float3 axis = coneAxis[i].x * tangent + coneAxis[i].y * bitangent + coneAxis[i].z * normal;
        sum += cone(origin, axis, coneAxis[i].z);
    }
    sum /= float(cones);
    traced[id.xy] = float4(sum.rgb, saturate(1.0f - sum.a));
}
