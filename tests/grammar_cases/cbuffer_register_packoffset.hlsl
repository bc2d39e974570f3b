// cbuffer with and without register(), with packoffset on members.
cbuffer PerFrame : register(b0)
{
    float4x4 viewProj      : packoffset(c0);
    float3   cameraPos     : packoffset(c4);
    float    time          : packoffset(c4.w);
    float2   screenSize    : packoffset(c5.x);
    float2   invScreenSize : packoffset(c5.z);
    float    a             : packoffset(c6.y);
};

cbuffer PerObject : register(b1)
{
    float4x4 world;
    float4   params[4];
};

cbuffer NoRegister
{
    float x, y;
    int2 z;
}
