// glslang: -S vert -e main -I include -DWAVE_COUNT=4
// Gerstner ocean waves: a static const wave table, sincos/modf, a float4x4 world matrix
// applied to a float3 with mul(float3, float4x4) (implicit matrix truncation to float3x4),
// single-element matrix swizzles and float4x4 -> float3x3 casts.
#include "common.hlsli"

#ifndef WAVE_COUNT
#define WAVE_COUNT 3
#endif

struct Wave
{
    float2 direction;
    float  steepness;
    float  wavelength;
};

static const Wave kWaves[4] =
{
    { float2(1.0f, 0.0f),    0.25f, 60.0f },
    { float2(0.0f, 1.0f),    0.25f, 31.0f },
    { float2(0.7f, 0.7f),    0.15f, 18.0f },
    { float2(-0.6f, 0.8f),   0.10f, 9.0f  },
};

cbuffer OceanFrame : register(b0)
{
    row_major float4x4 world;
    row_major float4x4 viewProj;
    float    time;
    float    gravity;
    float2   tileOffset;
};

struct VSOut
{
    float4 position : SV_Position;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD0;
    float  foam     : TEXCOORD1;
};

float3 gerstner(Wave w, float2 p, inout float3 tangent, inout float3 binormal)
{
    float k = TWO_PI / w.wavelength;
    float c = sqrt(gravity / k);
    float2 d = normalize(w.direction);
    float f = k * (dot(d, p) - c * time);
    float a = w.steepness / k;
    float s, co;
    sincos(f, s, co);
    tangent  += float3(-d.x * d.x * w.steepness * s, d.x * w.steepness * co, -d.x * d.y * w.steepness * s);
    binormal += float3(-d.x * d.y * w.steepness * s, d.y * w.steepness * co, -d.y * d.y * w.steepness * s);
    return float3(d.x * a * co, a * s, d.y * a * co);
}

VSOut main(float3 position : POSITION, uint vid : SV_VertexID)
{
    VSOut o;
    float2 grid = position.xz + tileOffset;
    float3 tangent = float3(1, 0, 0);
    float3 binormal = float3(0, 0, 1);
    float3 p = position;
    [unroll] for (uint i = 0; i < WAVE_COUNT; i++)
        p += gerstner(kWaves[i], grid, tangent, binormal);

    float4 wp = mul(p, world);               // float3 * float4x4: matrix truncated to float3x4
    wp.xyz += world[3].xyz;
    o.position = mul(wp, viewProj);

    float3x3 rot = (float3x3)world;
    o.normal = normalize(mul(cross(binormal, tangent), rot));

    float whole;
    float cycle = modf(time * 0.05f + vid * 1e-4f, whole);
    o.uv = grid / 64.0f + cycle;
    float scaleX = world._m00;
    o.foam = saturate((p.y - position.y) * scaleX * (whole >= 0));
    return o;
}
