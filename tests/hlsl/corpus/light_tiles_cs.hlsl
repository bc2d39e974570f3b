// glslang: -S comp -e main -DTILE_SIZE=16 -DMAX_TILE_LIGHTS=64
// Tiled light culling: min/max depth per tile with InterlockedMin/Max on groupshared uints,
// a light list built with InterlockedAdd, frustum planes as an array of structs, signed
// GetDimensions outputs and a loop index used after its [unroll] loop (legacy scope).

#ifndef TILE_SIZE
#define TILE_SIZE 16
#endif
#ifndef MAX_TILE_LIGHTS
#define MAX_TILE_LIGHTS 32
#endif

struct Plane  { float3 n; float d; };
struct Sphere { float3 c; float r; };

cbuffer CullParams : register(b0)
{
    float4x4 invProj;
    float4x4 view;
    uint     lightCount;
    uint3    pad;
};

Texture2D<float>           depthTex   : register(t0);
StructuredBuffer<Sphere>   lightBounds : register(t1);
RWBuffer<uint>             tileLights : register(u0);
RWTexture2D<float4>        heatmap    : register(u1);

groupshared uint gsMinZ;
groupshared uint gsMaxZ;
groupshared uint gsCount;
groupshared uint gsList[MAX_TILE_LIGHTS];

float3 viewFromNdc(float2 ndc, float z)
{
    float4 v = mul(invProj, float4(ndc, z, 1));
    return v.xyz / v.w;
}

bool sphereInside(Sphere s, Plane planes[4], float minZ, float maxZ)
{
    bool inside = s.c.z + s.r >= minZ && s.c.z - s.r <= maxZ;
    [unroll] for (int i = 0; i < 4; i++)
        inside = inside && dot(planes[i].n, s.c) + planes[i].d >= -s.r;
    return inside;
}

[numthreads(TILE_SIZE, TILE_SIZE, 1)]
void main(uint3 dtid : SV_DispatchThreadID, uint3 gid : SV_GroupID, uint gi : SV_GroupIndex)
{
    int width, height;
    depthTex.GetDimensions(width, height);
    if (gi == 0)
    {
        gsMinZ = 0x7f7fffff;
        gsMaxZ = 0;
        gsCount = 0;
    }
    GroupMemoryBarrierWithGroupSync();

    int2 pixel = min(int2(dtid.xy), int2(width, height) - 1);
    float depth = depthTex.Load(int3(pixel, 0));
    float vz = viewFromNdc(0, depth).z;
    InterlockedMin(gsMinZ, asuint(vz));
    InterlockedMax(gsMaxZ, asuint(vz));
    GroupMemoryBarrierWithGroupSync();

    float minZ = asfloat(gsMinZ), maxZ = asfloat(gsMaxZ);
    float2 tiles = float2(width, height) / TILE_SIZE;
    float2 lo = gid.xy / tiles * 2 - 1, hi = (gid.xy + 1) / tiles * 2 - 1;
    float3 corners[4] = { viewFromNdc(lo, 1), viewFromNdc(float2(hi.x, lo.y), 1),
                          viewFromNdc(hi, 1), viewFromNdc(float2(lo.x, hi.y), 1) };
    Plane planes[4];
    int c;
    [unroll] for (c = 0; c < 4; c++)
    {
        planes[c].n = normalize(cross(corners[c], corners[(c + 1) & 3]));
        planes[c].d = 0;
    }

    for (uint l = gi; l < lightCount; l += TILE_SIZE * TILE_SIZE)
    {
        Sphere s = lightBounds[l];
        s.c = mul((float3x3)view, s.c) + view._m03;
        if (sphereInside(s, planes, minZ, maxZ))
        {
            uint slot;
            InterlockedAdd(gsCount, 1, slot);
            if (slot < MAX_TILE_LIGHTS)
                gsList[slot] = l;
        }
    }
    GroupMemoryBarrierWithGroupSync();

    uint tileIndex = gid.y * (uint)ceil(tiles.x) + gid.x;
    uint n = min(gsCount, (uint)MAX_TILE_LIGHTS);
    for (uint k = gi; k < n; k += TILE_SIZE * TILE_SIZE)
        tileLights[tileIndex * (MAX_TILE_LIGHTS + 1) + 1 + k] = gsList[k];
    if (gi == 0)
        tileLights[tileIndex * (MAX_TILE_LIGHTS + 1)] = n;
    heatmap[pixel] = float4(n / (float)MAX_TILE_LIGHTS, c == 4, 0, 1);
}
