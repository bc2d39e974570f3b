// glslang: -S vert -e main -I include
// Normal-matrix vertex shader: (float3x3) casts of a float4x4, transpose, determinant
// for handedness, clamp with mixed int/float arguments, lerp(float3, float3, float),
// bool vectors with any/all, and a struct returned from a helper and passed inout.
#include "common.hlsli"

cbuffer Object : register(b0)
{
    float4x4 worldMatrix;
    float4x4 worldInvTranspose;
    float4x4 viewProjection;
    float3   morphWeights;
    int      lodLevel;
    float    bendAmount;
    float3   windDir;
};

struct VSIn
{
    float3 position : POSITION;
    float3 normal   : NORMAL;
    float4 tangent  : TANGENT;
    float2 uv       : TEXCOORD0;
    float3 morph    : TEXCOORD1;
};

struct VSOut
{
    float4 position  : SV_Position;
    float3 normal    : NORMAL;
    float3 tangent   : TANGENT;
    float3 bitangent : BINORMAL;
    float2 uv        : TEXCOORD0;
    float  lod       : TEXCOORD1;
};

struct Frame
{
    float3 t;
    float3 b;
    float3 n;
};

Frame buildFrame(float3x3 normalMatrix, float3 n, float4 t)
{
    Frame f;
    f.n = normalize(mul(n, normalMatrix));
    f.t = normalize(mul(t.xyz, (float3x3)worldMatrix));
    float handedness = determinant((float3x3)worldMatrix) < 0.0f ? -t.w : t.w;
    f.b = cross(f.n, f.t) * handedness;
    return f;
}

void orthonormalize(inout Frame f)
{
    f.t = normalize(f.t - f.n * dot(f.n, f.t));
    bool3 degenerate = abs(f.t) < EPSILON;
    if (all(degenerate))
    {
        f.t = abs(f.n.x) > 0.9f ? float3(0, 1, 0) : float3(1, 0, 0);
        f.t = normalize(cross(f.n, f.t));
    }
    bool3 flipped = f.b * cross(f.n, f.t) < 0.0f;
    f.b = any(flipped) ? -cross(f.n, f.t) : cross(f.n, f.t);
}

float3 bend(float3 p)
{
    float height = clamp(p.y, 0, 10.0f);
    float k = clamp(bendAmount * height, -1, 1);
    return lerp(p, p + windDir * SQUARE(height) * 0.01f, k);
}

VSOut main(VSIn input)
{
    VSOut output;
    float3 morphed = input.position + input.morph * morphWeights;
    float3 bent = bend(morphed);
    float4 world = mul(float4(bent, 1.0f), worldMatrix);
    output.position = mul(world, viewProjection);

    float3x3 normalMatrix = (float3x3)transpose(worldInvTranspose);
    normalMatrix = transpose(normalMatrix);
    Frame f = buildFrame(normalMatrix, input.normal, input.tangent);
    orthonormalize(f);

    output.normal = f.n;
    output.tangent = f.t;
    output.bitangent = f.b;
    output.uv = input.uv;
    output.lod = clamp(lodLevel, 0, 4) + clamp(float(lodLevel) * 0.5f, 0, 2);
    float3x3 inv = transpose(normalMatrix) * (1.0f / max(abs(determinant(normalMatrix)), EPSILON));
    output.normal = lerp(output.normal, normalize(mul(inv, f.n)), 0.0f);
    return output;
}
