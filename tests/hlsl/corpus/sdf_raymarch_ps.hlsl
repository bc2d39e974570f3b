// glslang: -S frag -e main -I include
// Signed-distance-field ray marcher: the march loop is `for (; true; )` whose only
// exits are returns, so the non-void function returns on every path. Also exercises
// static const tables, smoothstep with scalar edges on vectors and bool2 masks.
#include "common.hlsli"

cbuffer Camera : register(b0)
{
    float4x4 invViewProj;
    float3   eyePos;
    float    maxDistance;
    float2   viewport;
    uint     maxSteps;
    float    hitEpsilon;
};

Texture3D<float>  sdfVolume : register(t0);
SamplerState      volumeSampler : register(s0);

struct PSIn
{
    float4 position : SV_Position;
    float2 uv       : TEXCOORD0;
};

struct Hit
{
    float  distance;
    float3 position;
    uint   steps;
};

float sceneDistance(float3 p)
{
    float3 uvw = saturate(p * 0.05f + 0.5f);
    float volume = sdfVolume.SampleLevel(volumeSampler, uvw, 0.0f);
    float sphere = length(p - float3(0.0f, 1.0f, 0.0f)) - 1.0f;
    float plane = p.y;
    return min(min(sphere, plane), volume * 20.0f);
}

Hit march(float3 origin, float3 dir)
{
    Hit hit;
    hit.distance = 0.0f;
    hit.steps = 0u;
    hit.position = origin;
    for (; true; )
    {
        float d = sceneDistance(hit.position);
        if (d < hitEpsilon * hit.distance || hit.steps >= maxSteps)
        {
            return hit;
        }
        hit.distance += d;
        if (hit.distance > maxDistance)
        {
            hit.distance = -1.0f;
            return hit;
        }
        hit.position = origin + dir * hit.distance;
        hit.steps += 1u;
    }
}

float3 estimateNormal(float3 p)
{
    const float2 k = float2(1.0f, -1.0f) * 0.001f;
    return normalize(k.xyy * sceneDistance(p + k.xyy) +
                     k.yyx * sceneDistance(p + k.yyx) +
                     k.yxy * sceneDistance(p + k.yxy) +
                     k.xxx * sceneDistance(p + k.xxx));
}

float4 main(PSIn input) : SV_Target0
{
    float2 ndc = input.uv * float2(2.0f, -2.0f) + float2(-1.0f, 1.0f);
    float4 farPoint = mul(float4(ndc, 1.0f, 1.0f), invViewProj);
    float3 dir = normalize(farPoint.xyz / farPoint.w - eyePos);

    Hit hit = march(eyePos, dir);
    float3 sky = lerp(float3(0.6f, 0.7f, 0.9f), float3(0.1f, 0.2f, 0.5f), saturate(dir.y));
    if (hit.distance < 0.0f)
    {
        return float4(sky, 1.0f);
    }
    float3 n = estimateNormal(hit.position);
    float diffuse = saturate(dot(n, normalize(float3(0.4f, 0.8f, 0.3f))));
    float3 fog = smoothstep(0.0f, maxDistance, hit.distance.xxx);
    float3 color = lerp(diffuse * float3(0.9f, 0.8f, 0.7f), sky, fog);
    bool2 border = abs(ndc) > 0.98f;
    color = any(border) ? color * 0.5f : color;
    color *= 1.0f - (float)hit.steps / (float)max(maxSteps, 1u) * 0.3f;
    return float4(linearToSrgb(color), 1.0f);
}
