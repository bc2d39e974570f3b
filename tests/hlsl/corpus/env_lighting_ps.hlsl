// glslang: -S frag -e main -I include
// Image-based lighting with a prefiltered specular TextureCube (mip by roughness), an
// irradiance cube sampled with SampleBias, a split-sum BRDF LUT, screen-door fade with
// discard, a 2x2 Gather for a soft occlusion term, and a do/while search over mips.
#include "common.hlsli"

cbuffer IBLParams : register(b1)
{
    float3 cameraPos;
    float  specularMipCount;
    float  fadeAmount;      // 0 = opaque, 1 = fully dithered out
    float  irradianceBias;
    float2 aoTexelSize;
};

TextureCube<float4> specularEnv    : register(t10);
TextureCube<float4> irradianceEnv  : register(t11);
Texture2D<float2>   brdfLut        : register(t12);
Texture2D<float>    aoTex          : register(t13);
SamplerState        trilinearClamp : register(s1);
SamplerState        pointClamp     : register(s3);

struct PSInput
{
    float4          position  : SV_Position;
    centroid float3 normal    : NORMAL;
    float3          worldPos  : TEXCOORD0;
    centroid float2 uv        : TEXCOORD1;
    float4          material  : TEXCOORD2;   // rgb = albedo, a = roughness
};

static const float4x4 kBayer4 =
{
     0.0f,  8.0f,  2.0f, 10.0f,
    12.0f,  4.0f, 14.0f,  6.0f,
     3.0f, 11.0f,  1.0f,  9.0f,
    15.0f,  7.0f, 13.0f,  5.0f
};

float softOcclusion(float2 uv)
{
    // Four neighbouring texels at once; keep the darkest pair's average.
    float4 q = aoTex.Gather(pointClamp, uv);
    float2 m = min(q.xy, q.zw);
    return 0.5f * (m.x + m.y);
}

float specularMip(float roughness, float3 R)
{
    // Walk down from the coarsest mip until the cube's footprint is sharp enough.
    float mip = specularMipCount - 1.0f;
    float target = roughness * (specularMipCount - 1.0f);
    do
    {
        mip -= 1.0f;
    } while (mip > target && mip > 0.0f);
    return max(mip, 0.0f);
}

float4 main(PSInput input) : SV_Target
{
    uint2 p = (uint2)input.position.xy & 3u;
    if (fadeAmount * 16.0f > kBayer4[p.y][p.x])
        discard;

    float3 N = normalize(input.normal);
    float3 V = normalize(cameraPos - input.worldPos);
    float3 R = reflect(-V, N);
    float roughness = input.material.a;
    float ndv = saturate(dot(N, V));

    float3 prefiltered = specularEnv.SampleLevel(trilinearClamp, R, specularMip(roughness, R)).rgb;
    float3 irradiance  = irradianceEnv.SampleBias(trilinearClamp, N, irradianceBias).rgb;
    float2 envBrdf = brdfLut.SampleLevel(trilinearClamp, float2(ndv, roughness), 0);

    // Gradients from the unperturbed uv keep the AO lookup stable across the quad.
    float2 dx = ddx(input.uv), dy = ddy(input.uv);
    float ao = aoTex.SampleGrad(trilinearClamp, input.uv, dx, dy) * softOcclusion(input.uv + aoTexelSize * 0.5f);

    float3 F0 = 0.04f;
    float3 specular = prefiltered * (F0 * envBrdf.x + envBrdf.y);
    float3 diffuse  = irradiance * input.material.rgb * INV_PI;
    return float4((diffuse + specular) * ao, 1.0f);
}
