// glslang: -S frag -e main -I include
// Decal / reflection atlas: Texture2DArray and TextureCubeArray sampled with
// SampleLevel, Load with constant offsets on Texture2D and Texture2DArray,
// GetDimensions, integer modulo on uint vectors and static const tables.
#include "common.hlsli"

Texture2DArray<float4>  decalAtlas   : register(t0);
TextureCubeArray<float4> probes      : register(t1);
Texture2D<float4>       sceneDepthNormal : register(t2);
Texture2DArray<float>   layerMasks   : register(t3);
SamplerState            trilinear    : register(s0);
SamplerState            pointClamp   : register(s1);

cbuffer DecalParams : register(b0)
{
    float4 decalRects[8];
    uint4  decalLayers[2];
    uint   decalCount;
    uint   probeIndex;
    float  probeMip;
    float  maskLayer;
};

struct PSIn
{
    float4 position : SV_Position;
    float2 uv       : TEXCOORD0;
    float3 normal   : NORMAL;
    float3 viewDir  : TEXCOORD1;
};

static const float2 kKernel[4] =
{
    float2(-0.5f, -0.5f), float2(0.5f, -0.5f), float2(-0.5f, 0.5f), float2(0.5f, 0.5f)
};

uint decalLayer(uint i)
{
    uint4 packed = decalLayers[i / 4u];
    uint4 lanes = uint4(0u, 1u, 2u, 3u);
    uint4 pick = (lanes == (i % 4u).xxxx) ? packed : uint4(0u, 0u, 0u, 0u);
    return pick.x + pick.y + pick.z + pick.w;
}

float4 edgeAwareLoad(int2 pixel)
{
    float4 c = sceneDepthNormal.Load(int3(pixel, 0));
    float4 r = sceneDepthNormal.Load(int3(pixel, 0), int2(1, 0));
    float4 u = sceneDepthNormal.Load(int3(pixel, 0), int2(0, -1));
    float4 l = sceneDepthNormal.Load(int3(pixel, 0), int2(-1, 0));
    float4 d = sceneDepthNormal.Load(int3(pixel, 0), int2(0, 1));
    float4 weights = saturate(1.0f - abs(float4(r.w, u.w, l.w, d.w) - c.w) * 10.0f);
    float total = 1.0f + dot(weights, 1.0f.xxxx);
    return (c + r * weights.x + u * weights.y + l * weights.z + d * weights.w) / total;
}

float4 main(PSIn input) : SV_Target0
{
    int2 pixel = int2(input.position.xy);
    float4 scene = edgeAwareLoad(pixel);
    float3 color = scene.rgb;

    uint width, height, elements;
    decalAtlas.GetDimensions(width, height, elements);
    float2 texel = 1.0f / float2(width, height);

    [loop]
    for (uint i = 0u; i < min(decalCount, 8u); ++i)
    {
        float4 rect = decalRects[i];
        float2 local = (input.uv - rect.xy) / rect.zw;
        if (any(local < 0.0f) || any(local > 1.0f))
        {
            continue;
        }
        uint layer = decalLayer(i) % max(elements, 1u);
        float4 accum = 0.0f;
        [unroll]
        for (int k = 0; k < 4; ++k)
        {
            float3 coord = float3(local + kKernel[k] * texel, (float)layer);
            accum += decalAtlas.SampleLevel(trilinear, coord, 0.0f);
        }
        accum *= 0.25f;
        color = lerp(color, accum.rgb, accum.a);
    }

    float mask = layerMasks.SampleLevel(pointClamp, float3(input.uv, maskLayer), 0);
    int4 maskLoad = int4(pixel, (int)maskLayer, 0);
    mask *= layerMasks.Load(maskLoad, int2(0, 0));

    float3 r = reflect(-normalize(input.viewDir), normalize(input.normal));
    float4 env = probes.SampleLevel(trilinear, float4(r, (float)probeIndex), probeMip);
    color += env.rgb * mask * 0.2f;

    uint2 checker = uint2(pixel) / uint2(8u, 8u) % 2u;
    color *= (checker.x ^ checker.y) != 0u ? 0.98f : 1.0f;
    return float4(color, 1.0f);
}
