// The optimised anisotropic mip-map: one dispatch per level writes all six directions,
// and only for the blocks that hold something -- a thread per entry of the level's
// list of non-empty 2x2x2 blocks (blocks.hlsli; injection lists the first level's, each
// level the next one's), so llvmpipe's lanes work on occupied voxels only; an empty
// block's six values are zero, and stay zero from before.
// FROM_BASE (the first level): the eight children are loaded once from the isotropic
// base and shared by the six directions (8 loads per voxel instead of 48); above it
// each direction reads its own previous level (sourcePX..sourceNZ), still in one
// dispatch instead of six.  (Making the next levels from group-shared memory in the
// same dispatch was tried and is 2-8x slower on llvmpipe: its barriers are costly.)
// STALE: instead, zero the voxels of the previous generation's list that are empty now
// (a scene that changed), so that what the lists skip reads as zero.
#include "aniso.hlsli"
#include "blocks.hlsli"

#ifndef FROM_BASE
#define FROM_BASE 1
#endif
#ifndef STALE
#define STALE 0
#endif

cbuffer MipConstants : register(b0)
{
    float4 mipInfo;  // x the list's length, y the source level, z 1 if a level follows
                     // (the next list is written), w the generation
    float4 mipLevel; // x this level's index in `counts`
};

Texture3D<float4> sourcePX : register(t0);
#if !FROM_BASE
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
RWTexture3D<uint> stamp : register(u6);       // this level's blocks
RWTexture3D<uint> stampNext : register(u7);   // the next level's
RWStructuredBuffer<uint> blockList : register(u8);
RWStructuredBuffer<uint> nextList : register(u9);
RWStructuredBuffer<uint> counts : register(u10);

#if !FROM_BASE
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

[numthreads(64, 1, 1)]
void main(uint3 thread : SV_DispatchThreadID)
{
    if (thread.x >= (uint)mipInfo.x)
        return;
    uint3 id = unpackBlock(blockList[thread.x]);
    uint generation = (uint)mipInfo.w;
#if STALE
    if (stamp[id] != generation)
    {
        float4 zero = float4(0.0f, 0.0f, 0.0f, 0.0f);
        targetPX[id] = zero;
        targetNX[id] = zero;
        targetPY[id] = zero;
        targetNY[id] = zero;
        targetPZ[id] = zero;
        targetNZ[id] = zero;
    }
#else
    int from = int(mipInfo.y);
    int3 base = int3(id) * 2;
#if FROM_BASE
    float4 children[8];
    for (int i = 0; i < 8; ++i)
        children[i] = sourcePX.Load(int4(base + int3(i & 1, (i >> 1) & 1, i >> 2), from));
    targetPX[id] = directional(children, 0);
    targetNX[id] = directional(children, 1);
    targetPY[id] = directional(children, 2);
    targetNY[id] = directional(children, 3);
    targetPZ[id] = directional(children, 4);
    targetNZ[id] = directional(children, 5);
#else
    targetPX[id] = level(base, from, 0);
    targetNX[id] = level(base, from, 1);
    targetPY[id] = level(base, from, 2);
    targetNY[id] = level(base, from, 3);
    targetPZ[id] = level(base, from, 4);
    targetNZ[id] = level(base, from, 5);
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
