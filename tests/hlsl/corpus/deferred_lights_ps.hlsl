// glslang: -S frag -e main -I include
// Deferred point/spot light accumulation: nested light structs in a cbuffer, array of
// structs, static const tables, float4x4 -> float3x3 casts, mul in several shapes.
#include "common.hlsli"

#define MAX_LIGHTS 8

struct Attenuation
{
    float range;
    float falloff;
};

struct SpotCone
{
    float3 direction;
    float  cosOuter;
    float  cosInner;
    float3 pad;
};

struct Light
{
    float3      position;
    uint        type;       // 0 = point, 1 = spot
    float3      color;
    float       intensity;
    Attenuation atten;
    float2      pad0;
    SpotCone    cone;
};

cbuffer LightData : register(b0)
{
    float4x4 invViewProj;
    float4x4 view;
    Light    lights[MAX_LIGHTS];
    uint     lightCount;
    float3   cameraPos;
};

Texture2D<float4> gAlbedo : register(t0);
Texture2D<float4> gNormal : register(t1);
Texture2D<float>  gDepth  : register(t2);
SamplerState      pointClamp : register(s0);

static const float kTypeScale[2] = { 1.0f, 1.25f };
static const int2  kOffsets[4] = { int2(0, 0), int2(1, 0), int2(0, 1), int2(1, 1) };

float attenuate(Attenuation a, float dist)
{
    float x = saturate(1 - pow(dist / a.range, 4));
    return x * x / (dist * dist + 1);
}

float spotFactor(SpotCone c, float3 L)
{
    float cd = dot(-L, c.direction);
    return smoothstep(c.cosOuter, c.cosInner, cd);
}

float3 reconstruct(float2 uv, float depth)
{
    float4 clip = float4(uv * 2 - 1, depth, 1);
    clip.y = -clip.y;
    float4 world = mul(invViewProj, clip);
    return world.xyz / world.w;
}

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0) : SV_Target
{
    int2 pixel = int2(pos.xy);
    uint w, h;
    gDepth.GetDimensions(w, h);
    float depth = 0;
    [unroll] for (int k = 0; k < 4; ++k)
        depth = max(depth, gDepth.Load(int3(min(pixel + kOffsets[k], int2(w, h) - 1), 0)));

    float3 albedo = gAlbedo.Sample(pointClamp, uv).rgb;
    float3 N = decodeOctahedral(gNormal.SampleLevel(pointClamp, uv, 0).xy);
    float3 P = reconstruct(uv, depth);
    float3 V = normalize(cameraPos - P);
    float3x3 view3 = (float3x3)view;
    float3 Nv = mul(view3, N);

    float3 result = 0;
    for (uint i = 0; i < lightCount; i++)
    {
        Light li = lights[i];
        float3 L = li.position - P;
        float dist = length(L);
        L /= dist;
        float ndl = saturate(dot(N, L));
        float a = attenuate(li.atten, dist) * kTypeScale[li.type];
        if (li.type == 1)
            a *= spotFactor(li.cone, L);
        float3 H = normalize(L + V);
        float spec = pow(saturate(dot(N, H)), 32) * (ndl > 0);
        result += (albedo * INV_PI * ndl + spec) * li.color * li.intensity * a;
    }
    return float4(result + 0.001f * Nv.z, 1);
}
