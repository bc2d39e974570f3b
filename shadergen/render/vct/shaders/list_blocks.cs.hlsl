// The lists of the non-empty 2x2x2 blocks and 4x4x4 bricks of the voxelize pass's
// output (blocks.hlsli: the first two levels'): a thread per brick (64 voxels: on
// llvmpipe a thread's overhead costs more than its loads, so a thread per voxel was 7x
// slower) stamps each of its non-empty blocks, and itself if one is, with this
// generation and appends them.  Injection (blocks) and the optimised anisotropic mips
// (bricks) then work on those lists instead of the whole volume.
#include "blocks.hlsli"

cbuffer ListConstants : register(b0)
{
    float4 listInfo;  // x N, y the generation
};

RWTexture3D<uint> voxelData : register(u0);  // N x N x 3N: albedo (a counts fragments) first
RWTexture3D<uint> stamp : register(u1);      // (N/2)^3 blocks
RWTexture3D<uint> brickStamp : register(u2); // (N/4)^3 bricks
RWStructuredBuffer<uint> blockList : register(u3);
RWStructuredBuffer<uint> brickList : register(u4);
RWStructuredBuffer<uint> counts : register(u5);  // [0], [1]: the lists' lengths

[numthreads(4, 4, 4)]
void main(uint3 brick : SV_DispatchThreadID)
{
    uint n = (uint)listInfo.x / 4u;
    if (brick.x >= n || brick.y >= n || brick.z >= n)
        return;
    uint generation = (uint)listInfo.y;
    uint index;
    bool any = false;
    for (uint b = 0u; b < 8u; ++b)
    {
        uint3 block = brick * 2u + uint3(b & 1u, (b >> 1) & 1u, b >> 2);
        uint occupied = 0u;
        for (uint i = 0u; i < 8u; ++i)
            occupied |= voxelData[block * 2u + uint3(i & 1u, (i >> 1) & 1u, i >> 2)] >> 24;
        if (occupied != 0u)
        {
            stamp[block] = generation;
            InterlockedAdd(counts[0], 1u, index);
            blockList[index] = packBlock(block);
            any = true;
        }
    }
    if (any)
    {
        brickStamp[brick] = generation;
        InterlockedAdd(counts[1], 1u, index);
        brickList[index] = packBlock(brick);
    }
}
