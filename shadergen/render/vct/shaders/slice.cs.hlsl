// Inspection: one horizontal slice (constant y) of a volume's mip level as a 2D image
// (rgb premultiplied radiance, a opacity); texel (x, z) of the image is voxel (x, y, z).
cbuffer SliceConstants : register(b0)
{
    float4 sliceInfo;  // x the level's size, y the level, z the slice's y
};

Texture3D<float4> volume : register(t0);
RWTexture2D<float4> slice : register(u0);

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint n = (uint)sliceInfo.x;
    if (id.x >= n || id.y >= n)
        return;
    slice[id.xy] = volume.Load(int4(int(id.x), int(sliceInfo.z), int(id.y), int(sliceInfo.y)));
}
