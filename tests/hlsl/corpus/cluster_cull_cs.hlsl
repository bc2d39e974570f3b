// glslang: -S comp -e main -I include
// Cluster light culling: groupshared arrays of structs, nested loops with break and
// continue, uint vector division/modulo, static locals, bool3 with any/all and
// select-like ternaries on vectors.
#include "common.hlsli"

#define GROUP_SIZE 64
#define MAX_LIGHTS_PER_CLUSTER 32
#define CLUSTER_DIMS uint3(16u, 8u, 24u)

struct PointLight
{
    float3 position;
    float  radius;
    float3 color;
    uint   flags;
};

struct SharedLight
{
    float4 sphere;
    uint   index;
    uint   enabled;
};

StructuredBuffer<PointLight> lights : register(t0);
RWStructuredBuffer<uint> clusterLightIndices : register(u0);
RWStructuredBuffer<uint2> clusterRanges : register(u1);

cbuffer CullParams : register(b0)
{
    float4x4 view;
    float3   clusterMin;
    uint     lightCount;
    float3   clusterSize;
    uint     batchSize;
};

groupshared SharedLight gsLights[GROUP_SIZE];
groupshared uint gsVisibleCount;
groupshared uint gsVisible[MAX_LIGHTS_PER_CLUSTER];

bool sphereIntersectsBox(float4 sphere, float3 boxMin, float3 boxMax)
{
    float3 closest = clamp(sphere.xyz, boxMin, boxMax);
    float3 delta = closest - sphere.xyz;
    return dot(delta, delta) <= sphere.w * sphere.w;
}

uint3 clusterCoord(uint flatIndex)
{
    uint3 dims = CLUSTER_DIMS;
    uint3 linear3 = uint3(flatIndex, flatIndex, flatIndex);
    uint3 divisors = uint3(1u, dims.x, dims.x * dims.y);
    return (linear3 / divisors) % dims;
}

uint nextBatch()
{
    static uint counter = 0u;
    counter += 1u;
    return counter;
}

[numthreads(GROUP_SIZE, 1, 1)]
void main(uint3 groupId : SV_GroupID, uint groupIndex : SV_GroupIndex)
{
    uint clusterIndex = groupId.x;
    uint3 coord = clusterCoord(clusterIndex);
    float3 boxMin = clusterMin + float3(coord) * clusterSize;
    float3 boxMax = boxMin + clusterSize;

    if (groupIndex == 0u)
    {
        gsVisibleCount = 0u;
    }
    GroupMemoryBarrierWithGroupSync();

    uint batches = (lightCount + GROUP_SIZE - 1u) / GROUP_SIZE;
    for (uint batchIdx = 0u; batchIdx < batches; ++batchIdx)
    {
        uint lightIndex = batchIdx * GROUP_SIZE + groupIndex;
        SharedLight entry;
        entry.index = lightIndex;
        entry.enabled = 0u;
        entry.sphere = float4(0.0f, 0.0f, 0.0f, 0.0f);
        if (lightIndex < lightCount)
        {
            PointLight light = lights[lightIndex];
            float3 viewPos = mul(float4(light.position, 1.0f), view).xyz;
            entry.sphere = float4(viewPos, light.radius);
            entry.enabled = (light.flags & BIT(0)) != 0u ? 1u : 0u;
        }
        gsLights[groupIndex] = entry;
        GroupMemoryBarrierWithGroupSync();

        if (groupIndex == 0u)
        {
            for (uint i = 0u; i < GROUP_SIZE; ++i)
            {
                if (gsLights[i].index >= lightCount)
                {
                    break;
                }
                if (gsLights[i].enabled == 0u)
                {
                    continue;
                }
                bool3 inside = gsLights[i].sphere.xyz >= boxMin && gsLights[i].sphere.xyz <= boxMax;
                bool hit = all(inside);
                if (!hit)
                {
                    for (uint k = 0u; k < 3u; ++k)
                    {
                        hit = sphereIntersectsBox(gsLights[i].sphere, boxMin, boxMax);
                        if (hit)
                        {
                            break;
                        }
                    }
                }
                if (!hit)
                {
                    continue;
                }
                if (gsVisibleCount >= MAX_LIGHTS_PER_CLUSTER)
                {
                    break;
                }
                gsVisible[gsVisibleCount] = gsLights[i].index;
                gsVisibleCount += 1u;
            }
        }
        GroupMemoryBarrierWithGroupSync();
    }

    uint count = gsVisibleCount;
    uint base = clusterIndex * MAX_LIGHTS_PER_CLUSTER;
    if (groupIndex < count)
    {
        clusterLightIndices[base + groupIndex] = gsVisible[groupIndex];
    }
    if (groupIndex == 0u)
    {
        bool3 edge = coord == (CLUSTER_DIMS - 1u);
        uint3 flagged = edge ? uint3(1u, 2u, 4u) : uint3(0u, 0u, 0u);
        uint edgeBits = flagged.x | flagged.y | flagged.z;
        uint2 range = uint2(base, count);
        range.y |= any(edge) ? (edgeBits << 16) : 0u;
        range.x += nextBatch() % 2u;
        uint2 halves = range / uint2(2u, 1u) + range % 2u;
        clusterRanges[clusterIndex] = halves;
    }
}
