// A full-screen pass in the shape of an SSAO/deferred-lighting pixel shader: depth and
// normals from textures, a sample kernel from a cbuffer array, two render targets and a
// struct of interpolants.
cbuffer Pass : register(b0)
{
    float4x4 projection;
    float4 kernel[8];
    float2 noiseScale;
    float radius;
    int sampleCount;
};

Texture2D<float4> Normals : register(t0);
Texture2D<float> Depth : register(t1);
SamplerState pointClamp : register(s0);
SamplerState linearWrap : register(s1);

struct Interpolants
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
    nointerpolation uint tag : TAG;
};

struct Targets
{
    float4 occlusion : SV_Target0;
    float2 moments : SV_Target1;
};

float3 view_position(float2 uv, float depth)
{
    return float3(uv * 2.0f - 1.0f, depth);
}

Targets main(Interpolants input)
{
    float depth = Depth.SampleLevel(pointClamp, input.uv, 0);
    float3 origin = view_position(input.uv, depth);
    float3 normal = normalize(Normals.Sample(linearWrap, input.uv * noiseScale).xyz * 2.0f - 1.0f);
    float occlusion = 0.0f;
    [unroll]
    for (int i = 0; i < 8; ++i)
    {
        if (i >= sampleCount)
            break;
        float3 direction = kernel[i].xyz * sign(dot(kernel[i].xyz, normal));
        float3 sample_point = origin + direction * radius;
        float4 offset = mul(projection, float4(sample_point, 1.0f));
        float2 tap = offset.xy / max(abs(offset.w), 0.5f) * 0.5f + 0.5f;
        float scene = Depth.SampleLevel(pointClamp, tap, 0);
        occlusion += scene >= sample_point.z + 0.025f ? 1.0f : 0.0f;
    }
    Targets result;
    result.occlusion = float4(1.0f - occlusion / 8.0f, input.position.xy / 64.0f, input.tag);
    result.moments = float2(depth, depth * depth);
    return result;
}
