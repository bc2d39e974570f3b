// shadergen engine include: the names every surface shader may use (DESIGN §1).
//
// Generated shaders copy from this file only what their live code reads; nothing
// here is meant to be #included by hand.  Matrices follow the seed's convention:
// row vectors on the left, `mul(float4(p, 1), worldViewProj)`; normals go through
// `mul(worldInv, float4(n, 0))`.

cbuffer PerFrame : register(b0)
{
    float4x4 view;
    float4x4 proj;
    float4x4 viewProj;
    float3   cameraPos;
    float    time;
    float2   renderTargetSizeInv;
};

cbuffer PerObject : register(b1)
{
    float4x4 world;
    float4x4 worldInv;
    float4x4 worldViewProj;
};

SamplerState samplerLinear : register(s0);
SamplerState samplerPoint  : register(s1);

// Light pre-pass light accumulation (rgb: diffuse light, a: specular intensity).
Texture2D lightBuffer : register(t0);

// G-buffer encoding of the light pre-pass geometry pass: view-independent normal in
// [0, 1]^3 and glossiness (the seed's 0..255 slider range) in [0, 1].
float4 normalToGBuffer(float3 normal, float glossiness)
{
    return float4(normalize(normal) * 0.5f + 0.5f, saturate(glossiness / 255.0f));
}
