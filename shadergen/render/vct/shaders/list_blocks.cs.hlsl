// The lists of the non-empty 2x2x2 blocks and 4x4x4 bricks of the voxelize pass's
// output (blocks.hlsli: the first two levels'): a thread per voxel; each occupied one
// stamps its block and its brick with this generation, and the first to stamp one
// appends it.  Injection (blocks) and the optimised anisotropic mips (bricks) then work
// on those lists instead of the whole volume.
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
        InterlockedMax(brickStamp[id / 4u], generation, before);
        if (before != generation)
        {
            InterlockedAdd(counts[1], 1u, index);
            brickList[index] = packBlock(id / 4u);
        }
    }
}
