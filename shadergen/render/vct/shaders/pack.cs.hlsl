// One level of the six directional volumes packed in pairs for the cone tracer: packedX
// holds +x beside -x along its x axis (2m x m x m at a level of m^3), packedY +y beside
// -y, packedZ +z beside -z.  A cone's direction is fixed, so it reads one texture per
// axis at an x offset of 0 or 1/2 chosen without a branch: on llvmpipe both sides of a
// branch are executed, so choosing between two textures cost both samples.
cbuffer PackConstants : register(b0)
{
    float4 packInfo;  // x the level's size m, y the level
};

Texture3D<float4> volumePX : register(t0);
Texture3D<float4> volumeNX : register(t1);
Texture3D<float4> volumePY : register(t2);
Texture3D<float4> volumeNY : register(t3);
Texture3D<float4> volumePZ : register(t4);
Texture3D<float4> volumeNZ : register(t5);
RWTexture3D<float4> packedX : register(u0);
RWTexture3D<float4> packedY : register(u1);
RWTexture3D<float4> packedZ : register(u2);

[numthreads(4, 4, 4)]
void main(uint3 id : SV_DispatchThreadID)
{
    int size = int(packInfo.x);
    if (any(id >= (uint)size))
        return;
    int4 at = int4(int3(id), int(packInfo.y));
    int3 other = int3(int(id.x) + size, int(id.y), int(id.z));
    packedX[int3(id)] = volumePX.Load(at);
    packedX[other] = volumeNX.Load(at);
    packedY[int3(id)] = volumePY.Load(at);
    packedY[other] = volumeNY.Load(at);
    packedZ[int3(id)] = volumePZ.Load(at);
    packedZ[other] = volumeNZ.Load(at);
}
