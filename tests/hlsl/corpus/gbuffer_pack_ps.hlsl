// glslang: -S frag -e main -I include -DUSE_VELOCITY=1
// G-buffer pack: a surface struct with member functions (SM5 struct methods), a struct
// declared locally inside main, f32tof16/asuint bit packing into uint render targets,
// SampleGrad with explicit derivatives and out parameters of several types.
#include "common.hlsli"

struct Material
{
    float3 albedo;
    float  roughness;
    float  metalness;
    float  ao;

    float3 specularColor() { return lerp(0.04f, albedo, metalness); }
    float3 diffuseColor()  { return albedo * (1 - metalness); }
};

struct PSOut
{
    float4 albedoAo : SV_Target0;
    uint2  normalRM : SV_Target1;
#if USE_VELOCITY
    float2 velocity : SV_Target2;
#endif
};

Texture2D<float4> albedoMap : register(t0);
Texture2D<float2> normalMap : register(t1);
Texture2D<float4> ormMap    : register(t2);
SamplerState      aniso     : register(s0);

cbuffer MaterialParams : register(b1)
{
    float4 albedoTint;
    float  roughnessScale;
    float  normalStrength;
    float2 uvScale;
};

void fetchNormal(float2 uv, float2 dx, float2 dy, float3x3 tbn, out float3 n, out float len)
{
    float2 xy = normalMap.SampleGrad(aniso, uv, dx, dy) * 2 - 1;
    xy *= normalStrength;
    float3 ts = float3(xy, sqrt(saturate(1 - dot(xy, xy))));
    len = length(ts);
    n = normalize(mul(ts, tbn));
}

PSOut main(float4 pos : SV_Position, float2 uv : TEXCOORD0, float3 T : TANGENT, float3 B : BINORMAL,
           float3 N : NORMAL, float4 curClip : TEXCOORD1, float4 prevClip : TEXCOORD2)
{
    struct Derivs { float2 dx; float2 dy; };
    Derivs d;
    float2 suv = uv * uvScale;
    d.dx = ddx(suv);
    d.dy = ddy(suv);

    Material m;
    float4 base = albedoMap.SampleGrad(aniso, suv, d.dx, d.dy) * albedoTint;
    float3 orm = ormMap.SampleGrad(aniso, suv, d.dx, d.dy).rgb;
    m.albedo = base.rgb;
    m.ao = orm.r;
    m.roughness = saturate(orm.g * roughnessScale);
    m.metalness = orm.b;

    float3 n;
    float len;
    fetchNormal(suv, d.dx, d.dy, float3x3(T, B, N), n, len);
    float2 oct = encodeOctahedral(n) * 0.5f + 0.5f;

    PSOut o;
    o.albedoAo = float4(m.diffuseColor(), m.ao);
    uint2 h = f32tof16(float2(m.roughness, m.metalness));
    uint spec = f32tof16(luminance(m.specularColor()));
    o.normalRM.x = packUnorm2x16(oct);
    o.normalRM.y = h.x | (h.y << 16);
    o.normalRM.y ^= (spec & 0x1u) << 31 | (asuint(len) >> 31);
#if USE_VELOCITY
    o.velocity = curClip.xy / curClip.w - prevClip.xy / prevClip.w;
#endif
    return o;
}
