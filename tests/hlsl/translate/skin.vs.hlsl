// A vertex shader in the shape of an instanced, skinned mesh: attributes, a bone palette
// in a cbuffer, SV_VertexID / SV_InstanceID and interpolants out.
cbuffer Frame : register(b0)
{
    row_major float4x4 viewProjection;
    float4 bones[12];
    float3 lightDirection;
    float time;
};

struct VertexIn
{
    float3 position : POSITION;
    float3 normal : NORMAL;
    float2 uv : TEXCOORD0;
    uint4 joints : BLENDINDICES;
};

struct VertexOut
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
    float3 normal : NORMAL;
    float lighting : COLOR0;
    nointerpolation uint instance : INSTANCE;
};

float3 skin(float3 p, uint joint)
{
    float4 bone = bones[joint % 12];
    return p * bone.w + bone.xyz;
}

VertexOut main(VertexIn input, uint vertexId : SV_VertexID, uint instanceId : SV_InstanceID)
{
    VertexOut output;
    float3 p = skin(input.position, input.joints.x) + float3(instanceId * 0.5f, 0, 0);
    output.position = mul(float4(p, 1.0f), viewProjection);
    output.uv = input.uv + float2(vertexId % 4, time);
    output.normal = normalize(input.normal + 0.01f);
    output.lighting = saturate(dot(output.normal, -lightDirection));
    output.instance = instanceId;
    return output;
}
