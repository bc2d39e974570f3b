// glslang: -S frag -e PSMain -DTEX_SLOT=2
// D3D12-sample style: the root signature is a macro made of adjacent string literals,
// registers are spelled through a token-pasting macro whose argument is itself a macro
// (fxc and glslang expand it before pasting), and the constants use ConstantBuffer<T>.
#define Tonemap_RootSig \
    "RootFlags(0), " \
    "CBV(b0), " \
    "DescriptorTable(SRV(t0, numDescriptors = 3)), " \
    "StaticSampler(s0, filter = FILTER_MIN_MAG_MIP_LINEAR)"

#define REG_T(x) t##x
#define REG_B(x) b##x
#define CONSTANTS_SLOT 1

struct TonemapConstants
{
    float exposure;
    float whitePoint;
    float2 invSize;
};

ConstantBuffer<TonemapConstants> tonemap : register(REG_B(CONSTANTS_SLOT));
Texture2D<float4> hdrColor : register(REG_T(TEX_SLOT));
SamplerState linearClamp : register(s0);

float Luma(float3 c)
{
    return dot(c, float3(0.2126, 0.7152, 0.0722));
}

[RootSignature(Tonemap_RootSig)]
float4 PSMain(float4 position : SV_Position, float2 uv : TEXCOORD0) : SV_Target
{
    float3 hdr = hdrColor.Sample(linearClamp, uv + 0.5 * tonemap.invSize).rgb;
    hdr *= tonemap.exposure;
    float l = Luma(hdr);
    float mapped = l * (1 + l / (tonemap.whitePoint * tonemap.whitePoint)) / (1 + l);
    return float4(hdr * (mapped / max(l, 1e-4)), 1);
}
