// glslang: -S frag -e main -I include
// FXAA-like post-processing chain: luma from many swizzles, edge detection with
// lerp/saturate mixing scalars and vectors, step/smoothstep with scalar edges and
// vector x, and a film-grain + vignette tail.
#include "common.hlsli"

Texture2D<float4> sceneColor : register(t0);
SamplerState linearClamp : register(s0);

cbuffer PostParams : register(b0)
{
    float2 invResolution;
    float  edgeThreshold;
    float  edgeThresholdMin;
    float  subpixQuality;
    float  vignetteStrength;
    float  grainAmount;
    float  frameIndex;
};

struct PSIn
{
    float4 position : SV_Position;
    float2 uv       : TEXCOORD0;
};

float lumaOf(float4 c)
{
    return dot(c.rgb, float3(0.299f, 0.587f, 0.114f));
}

float4 tap(float2 uv, float2 offset)
{
    return sceneColor.SampleLevel(linearClamp, uv + offset * invResolution, 0.0f);
}

float3 fxaa(float2 uv)
{
    float4 center = tap(uv, float2(0.0f, 0.0f));
    float4 n = float4(lumaOf(tap(uv, float2(0.0f, -1.0f))),
                      lumaOf(tap(uv, float2(1.0f, 0.0f))),
                      lumaOf(tap(uv, float2(0.0f, 1.0f))),
                      lumaOf(tap(uv, float2(-1.0f, 0.0f))));
    float4 d = float4(lumaOf(tap(uv, float2(-1.0f, -1.0f))),
                      lumaOf(tap(uv, float2(1.0f, -1.0f))),
                      lumaOf(tap(uv, float2(1.0f, 1.0f))),
                      lumaOf(tap(uv, float2(-1.0f, 1.0f))));
    float lumaC = lumaOf(center);
    float lumaMin = min(lumaC, min(min(n.x, n.y), min(n.z, n.w)));
    float lumaMax = max(lumaC, max(max(n.x, n.y), max(n.z, n.w)));
    float range = lumaMax - lumaMin;
    if (range < max(edgeThresholdMin, lumaMax * edgeThreshold))
    {
        return center.rgb;
    }

    float2 sums = n.xy + n.zw;          // (N+S, E+W) pairing via swizzles
    float4 corners = d.xyzw + d.yzwx;    // adjacent corner pairs
    float horizontal = abs(-2.0f * n.x + corners.x) + abs(-2.0f * lumaC + sums.x) * 2.0f
                     + abs(-2.0f * n.z + corners.z);
    float vertical   = abs(-2.0f * n.w + corners.w) + abs(-2.0f * lumaC + sums.y) * 2.0f
                     + abs(-2.0f * n.y + corners.y);
    bool isHorizontal = horizontal >= vertical;

    float2 gradients = isHorizontal ? n.xz - lumaC : n.wy - lumaC;
    float stepLength = isHorizontal ? invResolution.y : invResolution.x;
    if (abs(gradients.x) < abs(gradients.y))
    {
        stepLength = -stepLength;
    }

    float average = (dot(n, 1.0f.xxxx) * 2.0f + dot(d, float4(1, 1, 1, 1))) / 12.0f;
    float subpix = saturate(abs(average - lumaC) / range);
    subpix = smoothstep(0.0f, 1.0f, subpix);
    subpix = SQUARE(subpix) * subpixQuality;

    float2 offsetUv = uv;
    offsetUv += isHorizontal ? float2(0.0f, stepLength * subpix) : float2(stepLength * subpix, 0.0f);
    float3 blended = sceneColor.SampleLevel(linearClamp, offsetUv, 0).rgb;
    return lerp(center.rgb, blended, saturate(subpix * 2.0f));
}

float4 main(PSIn input) : SV_Target0
{
    float3 color = fxaa(input.uv);

    // vignette: smoothstep with scalar edges, vector x
    float2 centered = input.uv * 2.0f - 1.0f;
    float2 falloff = smoothstep(0.4f, 1.2f, abs(centered));
    float vignette = 1.0f - vignetteStrength * saturate(falloff.x + falloff.y);
    color *= vignette;

    // step with scalar edge and vector x, then lerp with a vector weight
    float3 highlights = step(0.8f, color);
    color = lerp(color, color * 0.9f + 0.1f, highlights * 0.25f);

    // film grain
    float noise = interleavedGradientNoise(input.position.xy + frameIndex * 5.588238f);
    color += (noise - 0.5f) * grainAmount;
    color = saturate(color.bgr).bgr;

    float3 gammaCorrected = linearToSrgb(color);
    return float4(gammaCorrected, lumaOf(float4(color, 1.0f)));
}
