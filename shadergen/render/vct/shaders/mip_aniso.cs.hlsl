// The optimised anisotropic mip-map: one dispatch per level writes all six directions.
// FROM_BASE (the first level): the eight children are loaded once from the isotropic
// base and shared by the six directions (8 loads per voxel instead of 48); above it
// each direction reads its own previous level (sourcePX..sourceNZ), still in one
// dispatch instead of six.  (Making the next levels from group-shared memory in the
// same dispatch was tried and is 2-8x slower on llvmpipe: its barriers are costly.)
#include "aniso.hlsli"

#ifndef FROM_BASE
#define FROM_BASE 1
#endif

cbuffer MipConstants : register(b0)
{
    float4 mipInfo;  // x the target level's size, y the source level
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

[numthreads(4, 4, 4)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint n = (uint)mipInfo.x;
    if (id.x >= n || id.y >= n || id.z >= n)
        return;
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
}
