// glslang: -S vert -e main -I include -DMAX_BONES=128
// Skinned-mesh vertex shader: 4 bone influences from a bone palette in a cbuffer bound to
// register(b1), row_major palette matrices, optional normal/tangent skinning via #ifdef.
#include "common.hlsli"

#ifndef MAX_BONES
#define MAX_BONES 64
#endif
#define SKIN_TANGENTS

cbuffer PerFrame : register(b0)
{
    row_major float4x4 viewProj   : packoffset(c0);
    float3             cameraPos  : packoffset(c4);
    float              time       : packoffset(c4.w);
};

cbuffer BonePalette : register(b1)
{
    row_major float4x3 bones[MAX_BONES];
};

struct VSInput
{
    float3 position    : POSITION;
    float3 normal      : NORMAL;
    float4 tangent     : TANGENT;
    float2 uv          : TEXCOORD0;
    uint4  boneIndices : BLENDINDICES;
    float4 boneWeights : BLENDWEIGHT;
};

struct VSOutput
{
    float4 position         : SV_Position;
    float3 worldPos         : TEXCOORD0;
    float3 normal           : NORMAL;
    float4 tangent          : TANGENT;
    float2 uv               : TEXCOORD1;
    nointerpolation uint id : TEXCOORD2;
};

typedef row_major float4x3 BoneMatrix;

BoneMatrix blendBones(uint4 indices, float4 weights)
{
    BoneMatrix m = bones[indices.x] * weights.x;
    [unroll(3)]
    for (uint i = 1; i < 4; ++i)
    {
        if (weights[i] > 0.0f)
            m += bones[indices[i]] * weights[i];
    }
    return m;
}

void skinVertex(in VSInput v, BoneMatrix m, out float3 pos, inout float3 nrm, inout float3 tan)
{
    pos = mul(float4(v.position, 1.0f), m);
    // Palette matrices are rigid plus uniform scale, so the upper 3x3 is fine for normals.
    float3x3 r = (float3x3)m;
    nrm = normalize(mul(nrm, r));
#ifdef SKIN_TANGENTS
    tan = normalize(mul(tan, r));
#endif
}

VSOutput main(VSInput input, uint vertexId : SV_VertexID)
{
    VSOutput o = (VSOutput)0;
    float4 w = input.boneWeights;
    w /= max(dot(w, 1.0f.xxxx), EPSILON);          // renormalise

    BoneMatrix m = blendBones(input.boneIndices, w);
    float3 pos;
    float3 nrm = input.normal;
    float3 tan = input.tangent.xyz;
    skinVertex(input, m, pos, nrm, tan);

    o.position = mul(float4(pos, 1.0f), viewProj);
    o.worldPos = pos;
    o.normal   = nrm;
    o.tangent  = float4(tan, input.tangent.w);
    o.uv       = input.uv;
    o.id       = vertexId & 0xFFFFu;
    return o;
}
