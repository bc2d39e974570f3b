// glslang: -S frag -e main -I include
// Lightmap evaluation with L1 spherical harmonics: 4 coefficients per colour channel stored
// in three fp16 RGBA textures (one per channel), evaluated in the direction of the
// normal-mapped normal, with a diffuse convolution and a dominant-direction specular.
#include "common.hlsli"

#pragma pack_matrix(row_major)

cbuffer LightmapMaterial : register(b2)
{
    float4   lightmapScaleBias;
    float3x3 tangentToWorld;      // for meshes without per-vertex frames
    float    specularIntensity;
    float    glossExponent;
};

Texture2D<float4> shRed      : register(t0);   // (L0, L1 y, L1 z, L1 x) of red
Texture2D<float4> shGreen    : register(t1);
Texture2D<float4> shBlue     : register(t2);
Texture2D<float4> albedoTex  : register(t3);
Texture2D<float2> normalTex  : register(t4);
SamplerState      bilinear   : register(s0);

struct PSInput
{
    float4 position   : SV_Position;
    float2 uv         : TEXCOORD0;
    float2 lightmapUV : TEXCOORD1;
    float3 viewDir    : TEXCOORD2;
};

// Band-0 and band-1 basis constants times the clamped-cosine convolution (π, 2π/3).
static const float kSH[4] = { 0.282095f * PI, 0.488603f * (2.0f * PI / 3.0f),
                              0.488603f * (2.0f * PI / 3.0f), 0.488603f * (2.0f * PI / 3.0f) };

float evalSH(float4 coeffs, float3 n)
{
    float4 basis = float4(1.0f, n.y, n.z, n.x);
    float result = 0.0f;
    [unroll(4)]
    for (int i = 0; i < 4; i++)
        result += coeffs[i] * basis[i] * kSH[i];
    return max(result, 0.0f);
}

float3 dominantDirection(float4 r, float4 g, float4 b)
{
    float3 lumL1 = float3(r.w, r.y, r.z) * 0.2126f + float3(g.w, g.y, g.z) * 0.7152f
                 + float3(b.w, b.y, b.z) * 0.0722f;
    return lumL1 / max(length(lumL1), EPSILON);
}

float4 main(PSInput input) : SV_Target
{
    float2 lmUV = input.lightmapUV * lightmapScaleBias.xy + lightmapScaleBias.zw;
    float4 r = shRed.Sample(bilinear, lmUV);
    float4 g = shGreen.Sample(bilinear, lmUV);
    float4 b = shBlue.Sample(bilinear, lmUV);

    float2 nxy = normalTex.Sample(bilinear, input.uv) * 2.0f - 1.0f;
    float3 nTS = float3(nxy, sqrt(saturate(1.0f - dot(nxy, nxy))));
    float3 N = normalize(mul(nTS, tangentToWorld));

    float3 irradiance = float3(evalSH(r, N), evalSH(g, N), evalSH(b, N));
    float3 L = dominantDirection(r, g, b);
    float3 H = normalize(L + normalize(input.viewDir));
    float3 lightColor = float3(r.x, g.x, b.x) * (0.282095f * PI);
    float3 specular = lightColor * pow(saturate(dot(N, H)), glossExponent) * specularIntensity;

    float3 albedo = albedoTex.Sample(bilinear, input.uv).rgb;
    return float4(albedo * irradiance * INV_PI + specular, 1.0f);
}
