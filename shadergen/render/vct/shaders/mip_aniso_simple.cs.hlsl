// The straightforward anisotropic mip-map: one dispatch per direction (DIRECTION 0..5)
// and level; each voxel loads its eight children from the source level -- the
// isotropic base for the first level (so the base is read six times), else the same
// direction's previous level -- and composites them (aniso.hlsli).
#include "aniso.hlsli"

#ifndef DIRECTION
#define DIRECTION 0
#endif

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
    int axis = DIRECTION / 2;
    int first = DIRECTION % 2 == 0 ? 0 : 1;
    int3 base = int3(id) * 2;
    float4 sum = float4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int a = 0; a < 2; ++a)
    {
        for (int b = 0; b < 2; ++b)
        {
            float4 near = source.Load(int4(base + child(axis, first, a, b), level));
            float4 far = source.Load(int4(base + child(axis, 1 - first, a, b), level));
            sum += composite(near, far);
        }
    }
    target[id] = sum * 0.25f;
}
