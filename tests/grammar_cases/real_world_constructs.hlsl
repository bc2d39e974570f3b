// Constructs public D3D11/D3D12 code uses (issue 19): adjacent string literals, structs
// inside a cbuffer and with declarators, anonymous typedef struct, FX sampler state,
// integer-literal swizzles, stray top-level semicolons.
cbuffer PerFrame : register(b0)
{
    struct Light { float4 dir; } light;
    float time;
};
typedef struct { float a; } Anon;
typedef struct Tagged { float b; } Named, Other[2];
SamplerState samp[2] { Filter = ANISOTROPIC; MaxAnisotropy = 8; } : register(s1);
;
[[vk::binding(0, 1)]] Texture2D tex;
[RootSignature("RootFlags(0), " "CBV(b0)")]
float4 main() : SV_Target
{
    struct Inner { float c; } inner, second;
    inner.c = 3.xx.y + 1.r;
    return light.dir * time;
};
