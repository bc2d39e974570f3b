// glslang: -S frag -e main -I include -DUSE_CLEARCOAT=1
// Material dispatch: a big switch over material IDs returning from inside cases,
// function-like macros building expressions, functions returning structs and taking
// inout structs, const parameters, min16float/half math mixed with float.
#include "common.hlsli"

#define MAT_DEFAULT   0
#define MAT_METAL     1
#define MAT_CLOTH     2
#define MAT_SKIN      3
#define MAT_EMISSIVE  4
#define MAT_GLASS     5
#define MAT_UNLIT     6

#define LERP3(a, b, t)        lerp((a), (b), (t))
#define FRESNEL(f0, c)        ((f0) + (1.0f - (f0)) * pow(1.0f - saturate(c), 5.0f))
#define WRAP_DIFFUSE(nl, w)   saturate(((nl) + (w)) / SQUARE(1.0f + (w)))
#define MAD(a, b, c)          ((a) * (b) + (c))

Texture2D<float4> albedoMap : register(t0);
Texture2D<float2> materialMap : register(t1);
Texture2D<uint>   materialIds : register(t2);
SamplerState      aniso : register(s0);

cbuffer LightingParams : register(b0)
{
    float3 lightDir;
    float  lightIntensity;
    float3 lightColor;
    float  time;
    float3 cameraPos;
    uint   debugMode;
};

struct Surface
{
    float3 albedo;
    float3 normal;
    float  roughness;
    float  metalness;
    float3 emissive;
};

struct Lighting
{
    float3 diffuse;
    float3 specular;
};

struct PSIn
{
    float4 position : SV_Position;
    float3 worldPos : POSITION0;
    float3 normal   : NORMAL0;
    float2 uv       : TEXCOORD0;
};

Lighting zeroLighting()
{
    Lighting l;
    l.diffuse = 0.0f;
    l.specular = (float3)0;
    return l;
}

Surface makeSurface(const float2 uv, const float3 n)
{
    Surface s;
    float4 a = albedoMap.Sample(aniso, uv);
    float2 rm = materialMap.Sample(aniso, uv);
    s.albedo = srgbToLinear(a.rgb);
    s.normal = normalize(n);
    s.roughness = clamp(rm.x, 0.045f, 1);
    s.metalness = rm.y;
    s.emissive = float3(0, 0, 0);
    return s;
}

void addDirectional(inout Lighting lighting, const Surface s, float3 v, float wrap)
{
    float3 l = -lightDir;
    float3 h = normalize(l + v);
    float nl = dot(s.normal, l);
    float nh = saturate(dot(s.normal, h));
    float a2 = SQUARE(SQUARE(s.roughness));
    float denom = MAD(nh * nh, a2 - 1.0f, 1.0f);
    float d = a2 / (PI * denom * denom);
    float3 f0 = LERP3(0.04f.xxx, s.albedo, s.metalness);
    float3 f = FRESNEL(f0, dot(h, v));
    float3 radiance = lightColor * lightIntensity;
    lighting.diffuse += WRAP_DIFFUSE(nl, wrap) * radiance * (1.0f - s.metalness);
    lighting.specular += d * f * saturate(nl) * radiance;
}

half3 halfTint(half3 c, min16float amount)
{
    half3 gray = (half3)dot(c, half3(0.3h, 0.59h, 0.11h));
    return lerp(gray, c, (half)amount);
}

float3 shadeMaterial(uint id, Surface s, float3 v)
{
    Lighting lighting = zeroLighting();
    switch (id)
    {
    case MAT_METAL:
        s.metalness = 1.0f;
        addDirectional(lighting, s, v, 0.0f);
        return lighting.specular;
    case MAT_CLOTH:
    {
        addDirectional(lighting, s, v, 0.5f);
        float sheen = pow(1.0f - saturate(dot(s.normal, v)), 4.0f);
        return lighting.diffuse * s.albedo + sheen * 0.2f;
    }
    case MAT_SKIN:
    {
        addDirectional(lighting, s, v, 0.3f);
        float3 scatter = float3(1.0f, 0.3f, 0.2f) * saturate(dot(-s.normal, lightDir) * 0.5f + 0.5f);
        return lighting.diffuse * s.albedo + lighting.specular + scatter * 0.1f;
    }
    case MAT_EMISSIVE:
        s.emissive = s.albedo * (2.0f + sin(time * TWO_PI));
        return s.emissive;
    case MAT_GLASS:
    {
        float fres = FRESNEL(0.04f, dot(s.normal, v));
        addDirectional(lighting, s, v, 0.0f);
        return LERP3(s.albedo * 0.1f, lighting.specular, fres);
    }
    case MAT_UNLIT:
    {
        min16float amount = (min16float)0.5f;
        half3 tinted = halfTint((half3)s.albedo, amount);
        return (float3)tinted * 1.0f;
    }
    case MAT_DEFAULT:
    default:
        break;
    }

    addDirectional(lighting, s, v, 0.0f);
    float3 result = lighting.diffuse * s.albedo + lighting.specular;
#if USE_CLEARCOAT
    float coat = FRESNEL(0.04f, dot(s.normal, v)) * 0.25f;
    result = LERP3(result, result + coat, 0.5f);
#endif
    return result;
}

float4 main(PSIn input) : SV_Target0
{
    uint id = materialIds.Load(int3(int2(input.position.xy), 0));
    Surface s = makeSurface(input.uv, input.normal);
    float3 v = normalize(cameraPos - input.worldPos);
    float3 color = shadeMaterial(id & 7u, s, v);

    switch (debugMode)
    {
    case 1u: return float4(s.normal * 0.5f + 0.5f, 1.0f);
    case 2u: return float4(s.roughness.xxx, 1.0f);
    case 3u: return float4((float)id / 7.0f, 0.0f, 0.0f, 1.0f);
    default: break;
    }
    half exposure = 1.5h;
    min16float3 mapped = (min16float3)(color * exposure);
    return float4(mapped / (1.0f + mapped), 1.0f);
}
