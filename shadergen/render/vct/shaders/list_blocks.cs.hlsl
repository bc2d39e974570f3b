// The first level's list of non-empty 2x2x2 blocks (blocks.hlsli): a thread per voxel of
// the voxelize pass's output; each occupied one stamps its block with this generation,
// and the first to do so appends the block.  Injection and the optimised anisotropic
// mips then work on that list instead of the whole volume.
#include "blocks.hlsli"

cbuffer ListConstants : register(b0)
{
    float4 listInfo;  // x N, y the generation
};

RWTexture3D<uint> voxelData : register(u0);  // N x N x 3N: albedo (a counts fragments) first
RWTexture3D<uint> stamp : register(u1);      // (N/2)^3 blocks
RWStructuredBuffer<uint> blockList : register(u2);
RWStructuredBuffer<uint> counts : register(u3);  // [0]: this list's length

[numthreads(4, 4, 4)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint n = (uint)listInfo.x;
    if (id.x >= n || id.y >= n || id.z >= n)
        return;
    if ((voxelData[id] >> 24) == 0u)
        return;
    uint generation = (uint)listInfo.y;
    uint before;
    InterlockedMax(stamp[id / 2u], generation, before);
    if (before != generation)
    {
        uint index;
        InterlockedAdd(counts[0], 1u, index);
        blockList[index] = packBlock(id / 2u);
    }
}
