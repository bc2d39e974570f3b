// common.hlsli — shared constants, macros and helpers for the corpus shaders.
#ifndef COMMON_HLSLI
#define COMMON_HLSLI

#define PI          3.14159265359f
#define TWO_PI      6.28318530718f
#define INV_PI      0.31830988618f
#define EPSILON     1e-5f

#define SQUARE(x)        ((x) * (x))
#define REMAP(x, a, b)   (((x) - (a)) / ((b) - (a)))
#define BIT(n)           (1u << (n))

typedef float3 Color3;

// sRGB <-> linear, the exact piecewise curve.
float3 srgbToLinear(float3 c)
{
    float3 lo = c / 12.92f;
    float3 hi = pow((c + 0.055f) / 1.055f, 2.4f);
    return float3(c.r <= 0.04045f ? lo.r : hi.r,
                  c.g <= 0.04045f ? lo.g : hi.g,
                  c.b <= 0.04045f ? lo.b : hi.b);
}

float3 linearToSrgb(float3 c)
{
    float3 lo = c * 12.92f;
    float3 hi = 1.055f * pow(abs(c), 1.0f / 2.4f) - 0.055f;
    return lerp(hi, lo, step(c, 0.0031308f));
}

float luminance(Color3 c)
{
    return dot(c, float3(0.2126f, 0.7152f, 0.0722f));
}

// Octahedral normal encoding (unit vector <-> [-1,1]^2).
float2 octWrap(float2 v)
{
    return (1.0f - abs(v.yx)) * (v.xy >= 0.0f ? 1.0f : -1.0f);
}

float2 encodeOctahedral(float3 n)
{
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    n.xy = n.z >= 0.0f ? n.xy : octWrap(n.xy);
    return n.xy;
}

float3 decodeOctahedral(float2 e)
{
    float3 n = float3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
    float t = saturate(-n.z);
    n.xy += n.xy >= 0.0f ? -t : t;
    return normalize(n);
}

// Pack two floats in [0,1] into 16-bit halves of one uint.
uint packUnorm2x16(float2 v)
{
    uint2 u = (uint2)round(saturate(v) * 65535.0f);
    return u.x | (u.y << 16);
}

float2 unpackUnorm2x16(uint p)
{
    return float2(p & 0xFFFFu, p >> 16) / 65535.0f;
}

// Interleaved gradient noise (Jimenez 2014).
float interleavedGradientNoise(float2 pixel)
{
    return frac(52.9829189f * frac(dot(pixel, float2(0.06711056f, 0.00583715f))));
}

#endif // COMMON_HLSLI
