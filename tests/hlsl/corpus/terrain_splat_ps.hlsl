// glslang: -S frag -e main -I include -DLAYER_COUNT=4
// Terrain splatting: four layers from one Texture2DArray, weights from a control map,
// triplanar projection on steep slopes with SampleGrad (world-space gradients), and
// [earlydepthstencil] because the shader neither discards nor writes depth.
#include "common.hlsli"

#ifndef LAYER_COUNT
#define LAYER_COUNT 4
#endif
#define TRIPLANAR_SHARPNESS 8.0f

cbuffer TerrainMaterial : register(b2)
{
    float4 layerTiling;         // per layer uv scale
    float4 layerHeightBias;
    float  triplanarThreshold;
    float3 sunDirection;
    float3 sunColor;
    float  ambient;
};

Texture2DArray<float4> layerAlbedo : register(t0);   // a = height
Texture2D<float4>      controlMap  : register(t1);
SamplerState           anisoWrap   : register(s0);

struct PSInput
{
    float4 position : SV_Position;
    float3 worldPos : TEXCOORD0;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD1;
};

float4 sampleTriplanar(float3 P, float3 blend, float layer, float tiling)
{
    float3 p = P * tiling;
    float3 dpdx = ddx(p), dpdy = ddy(p);
    float4 x = layerAlbedo.SampleGrad(anisoWrap, float3(p.zy, layer), dpdx.zy, dpdy.zy);
    float4 y = layerAlbedo.SampleGrad(anisoWrap, float3(p.xz, layer), dpdx.xz, dpdy.xz);
    float4 z = layerAlbedo.SampleGrad(anisoWrap, float3(p.xy, layer), dpdx.xy, dpdy.xy);
    return x * blend.x + y * blend.y + z * blend.z;
}

[earlydepthstencil]
float4 main(PSInput input) : SV_Target
{
    float3 N = normalize(input.normal);
    float3 blend = pow(abs(N), TRIPLANAR_SHARPNESS);
    blend /= dot(blend, 1.0f.xxx);
    bool steep = N.y < triplanarThreshold;

    float4 weights = controlMap.Sample(anisoWrap, input.uv);
    float4 albedo = 0.0f;
    float totalWeight = 0.0f;

    [unroll(LAYER_COUNT)]
    for (int layer = 0; layer < LAYER_COUNT; ++layer)
    {
        float4 s;
        [branch]
        if (steep)
            s = sampleTriplanar(input.worldPos, blend, layer, layerTiling[layer]);
        else
            s = layerAlbedo.Sample(anisoWrap, float3(input.worldPos.xz * layerTiling[layer], layer));
        float w = weights[layer] * saturate(s.a + layerHeightBias[layer]);
        albedo += s * w;
        totalWeight += w;
    }
    albedo /= max(totalWeight, EPSILON);

    float ndl = saturate(dot(N, -sunDirection));
    return float4(albedo.rgb * (sunColor * ndl + ambient), 1.0f);
}
