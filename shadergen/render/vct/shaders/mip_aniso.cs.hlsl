// The optimised anisotropic mip-map: all six directions in one dispatch, and only where
// the volume holds something -- a thread per entry of a list of non-empty blocks
// (blocks.hlsli; list_blocks.cs.hlsl lists the first two levels', each level above the
// next one's), so llvmpipe's lanes work beside occupied voxels only; what no list names
// is zero, and stays zero from before.
// FIRST: the first two levels from the isotropic base, a thread per non-empty 4x4x4
// brick of it: its eight 2x2x2 blocks, each loaded once for all six directions (8 loads
// per voxel instead of 48), give the first level's eight voxels per direction, and
// those, still in registers, the second level's one (no loads at all for it).
// Otherwise level `mipLevel.x` >= 2 from each direction's own level below (sourcePX..
// sourceNZ), a thread per listed block.  (Making further levels from group-shared
// memory in the same dispatch was tried and is 2-8x slower on llvmpipe: its barriers
// are costly.)
// STALE: instead, zero what the previous generation's list names and this generation's
// stamps do not (a scene that changed).
#include "aniso.hlsli"
#include "blocks.hlsli"

#ifndef FIRST
#define FIRST 1
#endif
#ifndef STALE
#define STALE 0
#endif

cbuffer MipConstants : register(b0)
{
    float4 mipInfo;  // x the list's length, y the source level, z 1 if a level follows
                     // (the next list is written), w the generation
    float4 mipLevel; // x the level of the listed blocks (FIRST: 1, the bricks), y 0
};

Texture3D<float4> sourcePX : register(t0);
#if !FIRST
Texture3D<float4> sourceNX : register(t1);
Texture3D<float4> sourcePY : register(t2);
Texture3D<float4> sourceNY : register(t3);
Texture3D<float4> sourcePZ : register(t4);
Texture3D<float4> sourceNZ : register(t5);
#endif
RWTexture3D<float4> targetPX : register(u0);
RWTexture3D<float4> targetNX : register(u1);
RWTexture3D<float4> targetPY : register(u2);
RWTexture3D<float4> targetNY : register(u3);
RWTexture3D<float4> targetPZ : register(u4);
RWTexture3D<float4> targetNZ : register(u5);
RWTexture3D<uint> stamp : register(u6);       // the listed blocks' level
RWTexture3D<uint> stampNext : register(u7);   // the next level's
#if FIRST
RWTexture3D<float4> firstPX : register(u8);   // FIRST: the first level (targets: the second)
RWTexture3D<float4> firstNX : register(u9);
RWTexture3D<float4> firstPY : register(u10);
RWTexture3D<float4> firstNY : register(u11);
RWTexture3D<float4> firstPZ : register(u12);
RWTexture3D<float4> firstNZ : register(u13);
#endif
RWStructuredBuffer<uint> blockList : register(u14);
RWStructuredBuffer<uint> nextList : register(u15);
RWStructuredBuffer<uint> counts : register(u16);

#if !FIRST
float4 fetch(int direction, int4 at)
{
    if (direction == 0) return sourcePX.Load(at);
    if (direction == 1) return sourceNX.Load(at);
    if (direction == 2) return sourcePY.Load(at);
    if (direction == 3) return sourceNY.Load(at);
    if (direction == 4) return sourcePZ.Load(at);
    return sourceNZ.Load(at);
}

float4 level(int3 base, int from, int direction)
{
    float4 children[8];
    for (int i = 0; i < 8; ++i)
        children[i] = fetch(direction, int4(base + int3(i & 1, (i >> 1) & 1, i >> 2), from));
    return directional(children, direction);
}
#endif

void storeAll(uint3 id, float4 px, float4 nx, float4 py, float4 ny, float4 pz, float4 nz)
{
    targetPX[id] = px;
    targetNX[id] = nx;
    targetPY[id] = py;
    targetNY[id] = ny;
    targetPZ[id] = pz;
    targetNZ[id] = nz;
}

#if FIRST
// v exactly as stored: an exclusive-or with a constant the compiler cannot see (0) keeps
// it from fusing the next level's arithmetic into this one's, so the second level is
// bit-equal to one made from the stored first (the straightforward kernel's)
float4 asStored(float4 v)
{
    return asfloat(asuint(v) ^ (uint)mipLevel.y);
}

void storeFirst(uint3 id, float4 px, float4 nx, float4 py, float4 ny, float4 pz, float4 nz)
{
    firstPX[id] = px;
    firstNX[id] = nx;
    firstPY[id] = py;
    firstNY[id] = ny;
    firstPZ[id] = pz;
    firstNZ[id] = nz;
}
#endif

[numthreads(64, 1, 1)]
void main(uint3 thread : SV_DispatchThreadID)
{
    uint entry = listEntry(thread);
    if (entry >= (uint)mipInfo.x)
        return;
    uint3 id = unpackBlock(blockList[entry]);
    uint generation = (uint)mipInfo.w;
#if STALE
    if (stamp[id] != generation)
    {
        float4 zero = float4(0.0f, 0.0f, 0.0f, 0.0f);
        storeAll(id, zero, zero, zero, zero, zero, zero);
#if FIRST
        for (int b = 0; b < 8; ++b)
            storeFirst(id * 2u + uint3(b & 1, (b >> 1) & 1, b >> 2), zero, zero, zero, zero,
                       zero, zero);
#endif
    }
#else
#if FIRST
    float4 px[8];
    float4 nx[8];
    float4 py[8];
    float4 ny[8];
    float4 pz[8];
    float4 nz[8];
    for (int b = 0; b < 8; ++b)
    {
        uint3 block = id * 2u + uint3(b & 1, (b >> 1) & 1, b >> 2);
        int3 base = int3(block) * 2;
        float4 children[8];
        for (int i = 0; i < 8; ++i)
            children[i] = sourcePX.Load(int4(base + int3(i & 1, (i >> 1) & 1, i >> 2), 0));
        px[b] = asStored(directional(children, 0));
        nx[b] = asStored(directional(children, 1));
        py[b] = asStored(directional(children, 2));
        ny[b] = asStored(directional(children, 3));
        pz[b] = asStored(directional(children, 4));
        nz[b] = asStored(directional(children, 5));
        storeFirst(block, px[b], nx[b], py[b], ny[b], pz[b], nz[b]);
    }
    storeAll(id, directional(px, 0), directional(nx, 1), directional(py, 2),
             directional(ny, 3), directional(pz, 4), directional(nz, 5));
#else
    int from = int(mipInfo.y);
    int3 base = int3(id) * 2;
    storeAll(id, level(base, from, 0), level(base, from, 1), level(base, from, 2),
             level(base, from, 3), level(base, from, 4), level(base, from, 5));
#endif
    if (mipInfo.z > 0.5f)
    {
        uint3 parent = id / 2u;
        uint before;
        InterlockedMax(stampNext[parent], generation, before);
        if (before != generation)
        {
            uint index;
            InterlockedAdd(counts[(uint)mipLevel.x + 1u], 1u, index);
            nextList[index] = packBlock(parent);
        }
    }
#endif
}
