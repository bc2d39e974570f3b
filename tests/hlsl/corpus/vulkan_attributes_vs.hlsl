// glslang: -S vert -e main
// HLSL written for Vulkan (DXC/glslang): [[vk::...]] attributes on struct fields,
// parameters, globals and cbuffers.  They change the SPIR-V (locations, bindings, push
// constants), so they are kept and printed back.
struct VSInput
{
    [[vk::location(0)]] float3 pos : POSITION0;
    [[vk::location(2)]] float2 uv : TEXCOORD0;
};

struct VSOutput
{
    float4 pos : SV_POSITION;
    [[vk::location(1)]] float2 uv : TEXCOORD0;
    [[vk::location(0)]] float4 tint : COLOR0;
};

struct PushConsts
{
    float4x4 model;
    float4 tint;
};
[[vk::push_constant]] PushConsts push;

[[vk::binding(3, 1)]] cbuffer Camera : register(b0)
{
    float4x4 viewProj;
};

[[vk::binding(0, 2)]] Texture2D<float4> heightMap : register(t0);
[[vk::binding(1, 2)]] SamplerState heightSampler : register(s0);

VSOutput main(VSInput input, [[vk::location(5)]] float height : TEXCOORD5)
{
    VSOutput output;
    float h = heightMap.SampleLevel(heightSampler, input.uv, 0).r * height;
    float4 world = mul(push.model, float4(input.pos + float3(0, h, 0), 1));
    output.pos = mul(viewProj, world);
    output.uv = input.uv;
    output.tint = push.tint;
    return output;
}
