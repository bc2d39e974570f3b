// Resources the voxelize pass offers (registers reserved for passes: b4-b7, t64-t127,
// s12-s15, u4-u7).  Each voxel is RGBA8 packed in a uint (x in the low byte); alpha
// counts the fragments averaged so far (Crassin & Green's running average).
// One N x N x 3N volume: z in [0, N) albedo, [N, 2N) normal * 0.5 + 0.5, [2N, 3N) emission
// as a fraction of voxelEmissionScale.
RWTexture3D<uint> voxelData : register(u4);

cbuffer Voxelize : register(b4)
{
    float voxelResolution;      // N: voxels along each axis
    float voxelSlot;            // width in pixels of one projection's slot (N + gap)
    float voxelEmissionScale;   // emission stored as a fraction of this
    float voxelPad;
};

uint voxelPack(float4 value)
{
    uint4 bytes = (uint4)(saturate(value) * 255.0f + 0.5f);
    return bytes.x | (bytes.y << 8) | (bytes.z << 16) | (bytes.w << 24);
}

float4 voxelUnpack(uint value)
{
    return float4(value & 255u, (value >> 8) & 255u, (value >> 16) & 255u, value >> 24) / 255.0f;
}

// The running average of `value` into `voxelData[cell]`: compare-and-swap until no other
// fragment changed the voxel between our read and our write (at most 255 fragments).
void voxelAverage(uint3 cell, float3 value)
{
    uint wanted = voxelPack(float4(value, 1.0f / 255.0f));
    uint expected = 0u;
    uint found = 0u;
    [allow_uav_condition]
    for (uint attempt = 0u; attempt < 64u; ++attempt)
    {
        InterlockedCompareExchange(voxelData[cell], expected, wanted, found);
        if (found == expected)
            break;
        expected = found;
        float4 old = voxelUnpack(found);
        float count = old.w * 255.0f;
        float3 mean = (old.xyz * count + value) / (count + 1.0f);
        wanted = voxelPack(float4(mean, min(count + 1.0f, 255.0f) / 255.0f));
    }
}

// The fragment's voxel from its position in the three side-by-side projections: slot
// 0 looks along x (pixel x, y = voxel z, y), slot 1 along y (x, z), slot 2 along z (x, y);
// window depth is the coordinate along the axis.  Fragments in a slot's gap are dropped.
float4 voxelStore(float4 position, float3 albedo, float3 normal, float3 emission)
{
    float slot = floor(position.x / voxelSlot);
    float3 window = float3(position.x - slot * voxelSlot, position.y, position.z * voxelResolution);
    if (window.x >= voxelResolution || slot > 2.0f)
        return float4(0.0f, 0.0f, 0.0f, 0.0f);
    float3 cell = slot == 0.0f ? window.zyx : (slot == 1.0f ? window.xzy : window.xyz);
    uint3 voxel = (uint3)clamp(cell, 0.0f, voxelResolution - 1.0f);
    uint layer = (uint)voxelResolution;
    voxelAverage(voxel, saturate(albedo));
    voxelAverage(voxel + uint3(0u, 0u, layer), normalize(normal) * 0.5f + 0.5f);
    voxelAverage(voxel + uint3(0u, 0u, 2u * layer), saturate(emission / voxelEmissionScale));
    return float4(albedo, 1.0f);
}
