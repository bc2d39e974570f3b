// glslang: -S frag -e main -I include -DMSAA_SAMPLES=4
// Deferred lighting input: decode a packed G-buffer from multisampled targets
// (Texture2DMS<float4>, .Load with a sample index), octahedral normals, 16-bit packed
// material data unpacked with asuint/f16tof32, and a per-pixel edge test that averages
// the samples only where they differ.
#include "common.hlsli"

#ifndef MSAA_SAMPLES
#define MSAA_SAMPLES 1
#endif

Texture2DMS<float4> gbufferAlbedo   : register(t0);   // rgb = albedo, a = AO
Texture2DMS<float4> gbufferNormal   : register(t1);   // xy = octahedral normal, z = packed rough/metal
Texture2DMS<float>  gbufferDepth    : register(t2);
Texture2D<float4>   lightAccum      : register(t3);

cbuffer DeferredParams : register(b0)
{
    float4x4 invProj;
    float    edgeThreshold;
    uint     debugMode;
};

struct GBufferSample
{
    float3 albedo;
    float  ao;
    float3 normal;
    float  roughness;
    float  metalness;
    float  depth;
};

GBufferSample decodeSample(int2 pixel, int s)
{
    GBufferSample g;
    float4 a = gbufferAlbedo.Load(pixel, s);
    float4 n = gbufferNormal.Load(pixel, s);
    g.albedo = a.rgb;
    g.ao     = a.a;
    g.normal = decodeOctahedral(n.xy * 2.0f - 1.0f);
    uint packed = asuint(n.z);
    g.roughness = f16tof32(packed & 0xFFFF);
    g.metalness = f16tof32(packed >> 16);
    g.depth = gbufferDepth.Load(pixel, s);
    return g;
}

float4 main(float4 position : SV_Position) : SV_Target
{
    int2 pixel = int2(position.xy);
    uint width, height, samples;
    gbufferAlbedo.GetDimensions(width, height, samples);

    GBufferSample g0 = decodeSample(pixel, 0);
    float3 albedo = g0.albedo;
    float  ao = g0.ao;
    uint edgeMask = 0u;

    [unroll]
    for (int s = 1; s < MSAA_SAMPLES; ++s)
    {
        GBufferSample gs = decodeSample(pixel, s);
        bool edge = dot(gs.normal, g0.normal) < edgeThreshold || abs(gs.depth - g0.depth) > 1e-3;
        edgeMask |= (edge ? 1u : 0u) << s;
        albedo += gs.albedo;
        ao += gs.ao;
    }
    albedo /= MSAA_SAMPLES;
    ao /= MSAA_SAMPLES;

    uint edgeCount = countbits(edgeMask);
    float3 light = lightAccum.Load(int3(pixel, 0)).rgb;
    float3 color = (edgeCount > 0 ? albedo : g0.albedo) * light * ao;

    switch (debugMode)
    {
    case 1:  color = g0.normal * 0.5f + 0.5f; break;
    case 2:  color = float3(g0.roughness, g0.metalness, 0.0f); break;
    case 3:  color = edgeCount / (float)max(samples - 1, 1u); break;
    default: break;
    }

    // Round-trip check of the half packing, visible only in debug mode 4.
    uint repacked = f32tof16(g0.roughness) | (f32tof16(g0.metalness) << 16);
    if (debugMode == 4 && repacked != asuint(gbufferNormal.Load(pixel, 0).z))
        color = float3(1, 0, 1);
    return float4(color, 1.0f);
}
