// glslang: -S frag -e main -I include -DMAX_LIGHTS=32
// Forward Blinn-Phong pixel shader looping over a StructuredBuffer of lights with a
// switch on the light type (directional / point / spot), range culling with continue and
// an early break at the light count.
#include "common.hlsli"

#define LIGHT_DIRECTIONAL 0
#define LIGHT_POINT       1
#define LIGHT_SPOT        2
#ifndef MAX_LIGHTS
#define MAX_LIGHTS 16
#endif

struct Light
{
    float3 position;
    float  range;
    float3 direction;
    float  spotCosOuter;
    float3 color;
    float  spotCosInner;
    uint   type;
    uint3  pad;
};

cbuffer Material : register(b2)
{
    float4 diffuseColor;
    float3 specularColor;
    float  specularPower;
    float3 cameraPos;
    uint   lightCount;
};

StructuredBuffer<Light> lights      : register(t4);
Texture2D<float4>       diffuseMap  : register(t0);
Texture2D<float4>       specularMap : register(t1);
SamplerState            linearWrap  : register(s0);

struct PSInput
{
    float4 position : SV_Position;
    float3 worldPos : TEXCOORD0;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD1;
};

float distanceAttenuation(float dist, float range)
{
    // Smooth window so that a light reaches exactly zero at its range.
    float r = saturate(1.0f - SQUARE(SQUARE(dist / range)));
    return SQUARE(r) / (SQUARE(dist) + 1.0f);
}

void accumulateLight(Light light, float3 P, float3 N, float3 V, inout float3 diffuse, inout float3 specular)
{
    float3 L;
    float atten = 1.0f;
    switch (light.type)
    {
    case LIGHT_DIRECTIONAL:
        L = -light.direction;
        break;
    case LIGHT_SPOT:
    {
        float3 toLight = light.position - P;
        L = normalize(toLight);
        float cd = dot(-L, light.direction);
        atten = smoothstep(light.spotCosOuter, light.spotCosInner, cd);
        atten *= distanceAttenuation(length(toLight), light.range);
        break;
    }
    case LIGHT_POINT:
    default:
    {
        float3 toLight = light.position - P;
        float d = length(toLight);
        L = toLight / d;
        atten = distanceAttenuation(d, light.range);
        break;
    }
    }

    float ndl = saturate(dot(N, L));
    float3 H = normalize(L + V);
    float ndh = saturate(dot(N, H));
    float normalization = (specularPower + 8.0f) / (8.0f * PI);
    diffuse  += light.color * (ndl * atten);
    specular += light.color * (pow(ndh, specularPower) * normalization * ndl * atten);
}

float4 main(PSInput input) : SV_Target0
{
    float3 N = normalize(input.normal);
    float3 V = normalize(cameraPos - input.worldPos);
    float3 diffuse = 0.0f;
    float3 specular = (float3)0;

    [loop]
    for (uint i = 0; i < MAX_LIGHTS; i++)
    {
        if (i >= lightCount)
            break;
        Light light = lights[i];
        if (light.type != LIGHT_DIRECTIONAL && distance(light.position, input.worldPos) > light.range)
            continue;
        accumulateLight(light, input.worldPos, N, V, diffuse, specular);
    }

    float4 albedo = diffuseMap.Sample(linearWrap, input.uv) * diffuseColor;
    float3 specTex = specularMap.Sample(linearWrap, input.uv).rgb;
    float3 color = albedo.rgb * (diffuse + 0.03f) + specTex * specularColor * specular;
    return float4(color, albedo.a);
}
