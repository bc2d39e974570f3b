// Isotropic mip-map: each voxel of level L + 1 is the mean of its eight children in
// level L (premultiplied radiance and opacity, so empty children thin the light).
cbuffer MipConstants : register(b0)
{
    float4 mipInfo;  // x the target level's size, y the source level
};

Texture3D<float4> source : register(t0);
RWTexture3D<float4> target : register(u0);

[numthreads(4, 4, 4)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint n = (uint)mipInfo.x;
    if (id.x >= n || id.y >= n || id.z >= n)
        return;
    int level = int(mipInfo.y);
    int3 base = int3(id) * 2;
    float4 sum = float4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int i = 0; i < 8; ++i)
        sum += source.Load(int4(base + int3(i & 1, (i >> 1) & 1, i >> 2), level));
    target[id] = sum * 0.125f;
}
