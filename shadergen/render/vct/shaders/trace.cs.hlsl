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

#ifndef ANISO
#define ANISO 1
#endif

cbuffer TraceConstants : register(b0)
{
    float4 volumeMin;    // xyz the volume's lowest corner, w voxel size
    float4 volumeInfo;   // x N, y aniso levels above the base (0: isotropic chain), z levels, w unused
    float4 traceInfo;    // x trace width, y trace height, z full width, w full height
    float4 coneInfo;     // x cones, y tan(half aperture), z largest distance, w AO distance
    float4 marchInfo;    // x step (of the footprint), y start offset (voxels), z resolution divisor, w footprint limit
    float4 inverseRow0;  // viewProjInv, rows
    float4 inverseRow1;
    float4 inverseRow2;
    float4 inverseRow3;
    float4 coneAxis[MAX_CONES];  // xyz tangent-space axes (z along the normal)
};

Texture2D<float> depthTex : register(t0);
Texture2D<float4> gbufferTex : register(t1);
Texture3D<float4> baseVolume : register(t2);
#if ANISO
Texture3D<float4> packedX : register(t3);  // +x beside -x along x (pack.cs.hlsl)
Texture3D<float4> packedY : register(t4);
Texture3D<float4> packedZ : register(t5);
#endif
SamplerState samplerVolume : register(s0);
RWTexture2D<float4> traced : register(u0);

#if ANISO
// The three directional volumes facing a cone; `side` is 0 (+) or 0.5 (-) per axis: the
// half of each packed texture.  x is clamped to the half's outer texel centres at the
// coarser of the two levels blended, so filtering never reaches into the other half (the
// clamp to edge of separate volumes).  The three are combined as a union of occluders
// (1 - prod(1 - w a)), `weight` the direction's squared components over the largest: a
// plain weighted sum (weights summing to 1) sees a one-voxel wall crossed at 45 degrees as
// half transparent, more so the finer the voxels, and the light behind it is lost (the
// error grew with resolution: bias -15 % at 128^3).  Colour: the weighted mean of the
// three, premultiplied by the union's opacity.
float4 anisotropic(float3 uvw, float3 weight, float3 side, float lod)
{
    float size = max(volumeInfo.x * 0.5f * exp2(-ceil(lod)), 1.0f);
    float edge = 0.5f / size;
    float u = clamp(uvw.x, edge, 1.0f - edge) * 0.5f;
    float4 x = packedX.SampleLevel(samplerVolume, float3(u + side.x, uvw.yz), lod);
    float4 y = packedY.SampleLevel(samplerVolume, float3(u + side.y, uvw.yz), lod);
    float4 z = packedZ.SampleLevel(samplerVolume, float3(u + side.z, uvw.yz), lod);
    x *= weight.x;
    y *= weight.y;
    z *= weight.z;
    float alpha = 1.0f - (1.0f - x.a) * (1.0f - y.a) * (1.0f - z.a);
    return float4((x.rgb + y.rgb + z.rgb) * (alpha / max(x.a + y.a + z.a, 1e-6f)), alpha);
}
#endif

// The mip level of the sample at distance `t` and its footprint (the step follows it):
// the cone's diameter, kept below `footprint` times the sample's height over the surface.
// A coarser one filters in the surface's own voxels (self-illumination, the classic VCT
// artefact): trilinear filtering reaches 1.5 cells of the coarser level blended, up to
// twice the footprint, so 1/3 keeps a lone floor dark (tested) where 1/2 lit it by 0.13.
float levelAt(float t, float rise, out float footprint)
{
    float voxel = volumeMin.w;
    float height = voxel * marchInfo.y + t * rise;
    footprint = max(voxel, min(2.0f * t * coneInfo.y, height * marchInfo.w));
    return log2(footprint / voxel);
}

float3 volumeCoordinate(float3 origin, float3 direction, float t)
{
    return (origin + direction * t - volumeMin.xyz) / (volumeInfo.x * volumeMin.w);
}

bool outside(float3 uvw)
{
    return any(uvw < 0.0f) || any(uvw > 1.0f);
}

// Front-to-back compositing of one premultiplied sample at distance t.  A sample stands
// for a footprint's length of the cone and the step is `step` footprints: its opacity is
// corrected to the step's length (1 - (1 - a)^step), so the result does not depend on the
// step (without it, half-footprint steps counted each surface twice: bias +12 %).
void composite(float4 s, float t, inout float3 light, inout float alpha, inout float occlusion)
{
    float a = 1.0f - pow(max(1.0f - s.a, 0.0f), marchInfo.x);
    s *= a / max(s.a, 1e-6f);
    light += (1.0f - alpha) * s.rgb;
    if (t < coneInfo.w)
        occlusion += (1.0f - alpha) * s.a;
    alpha += (1.0f - alpha) * s.a;
}

// (rgb light, a occlusion) of one cone from `origin` along unit `direction`, `rise` its
// cosine to the normal.  Marching is branch-free per step: llvmpipe runs both sides of
// every branch, so the steps below level 1 (the base volume blended into the directional
// ones) have a loop of their own and the rest sample only the directional volumes.
float4 cone(float3 origin, float3 direction, float rise)
{
    float maxLod = volumeInfo.z - 1.0f;
    float3 light = float3(0.0f, 0.0f, 0.0f);
    float alpha = 0.0f;
    float occlusion = 0.0f;
    float t = volumeMin.w;
    float footprint = 0.0f;
    bool inside = true;
    int step = 0;
#if ANISO
    float3 weight = direction * direction;
    weight /= max(max(weight.x, weight.y), weight.z);
    float3 side = float3(direction.x < 0.0f ? 0.5f : 0.0f, direction.y < 0.0f ? 0.5f : 0.0f,
                         direction.z < 0.0f ? 0.5f : 0.0f);
    for (; step < 256; ++step)
    {
        float lod = levelAt(t, rise, footprint);
        if (lod >= 1.0f || alpha >= 0.98f || t > coneInfo.z)
            break;
        float3 uvw = volumeCoordinate(origin, direction, t);
        if (outside(uvw))
        {
            inside = false;
            break;
        }
        float4 s = lerp(baseVolume.SampleLevel(samplerVolume, uvw, 0.0f),
                        anisotropic(uvw, weight, side, 0.0f), lod);
        composite(s, t, light, alpha, occlusion);
        t += footprint * marchInfo.x;
    }
#endif
    for (; step < 256 && inside; ++step)
    {
        float lod = levelAt(t, rise, footprint);
        if (alpha >= 0.98f || t > coneInfo.z || lod > maxLod)
            break;
        float3 uvw = volumeCoordinate(origin, direction, t);
        if (outside(uvw))
            break;
#if ANISO
        float4 s = anisotropic(uvw, weight, side, lod - 1.0f);
#else
        float4 s = baseVolume.SampleLevel(samplerVolume, uvw, lod);
#endif
        composite(s, t, light, alpha, occlusion);
        t += footprint * marchInfo.x;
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
    float normalLength = length(normal);  // 0 where the surface had no normal (G-buffer guard)
    normal = normalLength > 1e-6f ? normal / normalLength : float3(0.0f, 1.0f, 0.0f);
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
