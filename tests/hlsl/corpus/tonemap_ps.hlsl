// glslang: -S frag -e main -I include -DTONEMAP=2
// Tonemapping resolve: auto-exposure from a 1-texel Buffer<float4>, bloom add, one of
// three operators chosen at compile time with #if, a Texture3D colour-grading LUT and
// a final sRGB encode with dither.
#include "common.hlsli"

#define TONEMAP_REINHARD 0
#define TONEMAP_ACES     1
#define TONEMAP_FILMIC   2
#ifndef TONEMAP
#define TONEMAP TONEMAP_ACES
#endif

cbuffer TonemapParams : register(b0)
{
    float  exposureBias   : packoffset(c0.x);
    float  bloomIntensity : packoffset(c0.y);
    float  whitePoint     : packoffset(c0.z);
    float  lutScale       : packoffset(c0.w);   // (size - 1) / size
    float  lutOffset      : packoffset(c1.x);   // 0.5 / size
    uint   enableGrading  : packoffset(c1.y);
};

Texture2D<float4> hdrScene   : register(t0);
Texture2D<float4> bloomTex   : register(t1);
Texture3D<float4> gradingLut : register(t2);
Buffer<float4>    exposure   : register(t3);    // x = average log2 luminance
SamplerState      linearClamp : register(s0);

float3 reinhard(float3 c, float white)
{
    float l = luminance(c);
    float mapped = l * (1.0f + l / SQUARE(white)) / (1.0f + l);
    return c * (mapped / max(l, EPSILON));
}

float3 acesFitted(float3 x)
{
    const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
    return saturate((x * (a * x + b)) / (x * (c * x + d) + e));
}

float3 filmicCurve(float3 x)
{
    // Hable's Uncharted 2 curve.
    const float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
    return ((x * (A * x + C * B) + D * E) / (x * (A * x + B) + D * F)) - E / F;
}

float3 tonemap(float3 c)
{
#if TONEMAP == TONEMAP_REINHARD
    return reinhard(c, whitePoint);
#elif TONEMAP == TONEMAP_ACES
    return acesFitted(c * 0.6f);
#else
    float3 w = filmicCurve(whitePoint.xxx);
    return filmicCurve(c * 2.0f) / w;
#endif
}

float4 main(float4 position : SV_Position, noperspective float2 uv : TEXCOORD0) : SV_Target
{
    int2 pixel = int2(position.xy);
    float3 hdr = hdrScene.Load(int3(pixel, 0)).rgb;
    hdr += bloomTex.SampleLevel(linearClamp, uv, 0.0f).rgb * bloomIntensity;

    float avgLog2 = exposure.Load(0).x;
    float ev = exposureBias - avgLog2 - 3.0f;    // key value ~ 0.125
    float3 ldr = tonemap(hdr * exp2(ev));

    [flatten]
    if (enableGrading != 0)
        ldr = gradingLut.SampleLevel(linearClamp, ldr * lutScale + lutOffset, 0).rgb;

    float3 srgb = linearToSrgb(ldr);
    srgb += (interleavedGradientNoise(position.xy) - 0.5f) / 255.0f;
    return float4(srgb, luminance(ldr));        // alpha = luma for FXAA
}
