// Light injection: each voxel's direct light, by the light pre-pass's own model
// (directional lights with the shadow map of the generated depth pass, 3x3 PCF; point
// lights with (1 - d / range)^2, unshadowed), times its albedo, plus its emission ->
// the radiance volume (rgb radiance, a = 1 where the voxelize pass wrote a fragment).
// A thread per voxel of the listed non-empty 2x2x2 blocks (list_blocks.cs.hlsl), eight
// to a block, so llvmpipe's lanes work beside occupied voxels only; every other voxel
// is zero from before.  STALE: instead, zero the voxels of the previous generation's
// blocks that are empty now (a scene that changed).
#include "common.hlsli"
#include "blocks.hlsli"

#define MAX_LIGHTS 8
#ifndef STALE
#define STALE 0
#endif

cbuffer InjectConstants : register(b0)
{
    float4 volumeMin;    // xyz the volume's lowest corner (world), w the voxel size
    float4 volumeInfo;   // x N, y emission scale, z light count, w shadow map size (0: none)
    float4 shadowInfo;   // x depth bias per voxel, y normal offset in voxels, z generation,
                         // w the blocks listed
    float4 shadowRow0;   // the shadow light's view-projection, rows
    float4 shadowRow1;
    float4 shadowRow2;
    float4 shadowRow3;
    float4 lightVector[MAX_LIGHTS];  // xyz towards a directional light (w 0) or a point's position (w 1)
    float4 lightColor[MAX_LIGHTS];   // rgb colour; a: range of a point, 1 if a directional one is shadowed
};

RWTexture3D<uint> voxelData : register(u0);
RWTexture3D<float4> radiance : register(u1);
RWTexture3D<uint> stamp : register(u2);      // (N/2)^3 blocks
RWStructuredBuffer<uint> blockList : register(u3);
Texture2D<float> shadowMap : register(t0);

float lit(float3 world, float3 normal)
{
    float size = volumeInfo.w;
    float3 p = world + normal * volumeMin.w * shadowInfo.y;
    float4 clip = mulRows(float4(p, 1.0f), shadowRow0, shadowRow1, shadowRow2, shadowRow3);
    float3 ndc = clip.xyz / clip.w;
    float u = (ndc.x * 0.5f + 0.5f) * size;
    float v = (0.5f - ndc.y * 0.5f) * size;
    if (u < 0.0f || v < 0.0f || u >= size || v >= size)
        return 1.0f;
    float depth = 0.5f * ndc.z + 0.5f - shadowInfo.x;
    float sum = 0.0f;
    for (int dy = -1; dy <= 1; ++dy)
    {
        for (int dx = -1; dx <= 1; ++dx)
        {
            int2 texel = clamp(int2(int(u) + dx, int(v) + dy), int2(0, 0), int2(int(size) - 1, int(size) - 1));
            sum += depth <= shadowMap.Load(int3(texel, 0)) ? 1.0f : 0.0f;
        }
    }
    return sum / 9.0f;
}

[numthreads(64, 1, 1)]
void main(uint3 thread : SV_DispatchThreadID)
{
    uint entry = listEntry(thread);
    if (entry >= 8u * (uint)shadowInfo.w)
        return;
    uint3 block = unpackBlock(blockList[entry / 8u]);
    uint child = entry % 8u;
    uint3 id = block * 2u + uint3(child & 1u, (child >> 1) & 1u, child >> 2);
#if STALE
    if (stamp[block] != (uint)shadowInfo.z)
        radiance[id] = float4(0.0f, 0.0f, 0.0f, 0.0f);
#else
    uint n = (uint)volumeInfo.x;
    float4 albedo = unpackVoxel(voxelData[id]);
    if (albedo.w == 0.0f)
    {
        radiance[id] = float4(0.0f, 0.0f, 0.0f, 0.0f);
        return;
    }
    float3 normal = unpackVoxel(voxelData[id + uint3(0u, 0u, n)]).xyz * 2.0f - 1.0f;
    normal = normal / max(length(normal), 1e-6f);
    float3 emission = unpackVoxel(voxelData[id + uint3(0u, 0u, 2u * n)]).xyz * volumeInfo.y;
    float3 world = volumeMin.xyz + (float3(id) + 0.5f) * volumeMin.w;
    float3 direct = float3(0.0f, 0.0f, 0.0f);
    for (int i = 0; i < int(volumeInfo.z); ++i)
    {
        float3 toLight;
        float weight = 1.0f;
        if (lightVector[i].w > 0.5f)
        {
            float3 offset = lightVector[i].xyz - world;
            float distance = length(offset);
            toLight = offset / max(distance, 1e-6f);
            float falloff = saturate(1.0f - distance / lightColor[i].w);
            weight = falloff * falloff;
        }
        else
        {
            toLight = lightVector[i].xyz;
            if (lightColor[i].w > 0.5f && volumeInfo.w > 0.0f)
                weight = lit(world, normal);
        }
        direct += lightColor[i].rgb * (saturate(dot(normal, toLight)) * weight);
    }
    radiance[id] = float4(albedo.rgb * direct + emission, 1.0f);
#endif
}
