// glslang: -S frag -e PS_Scene
// D3D10/11 FX-file style: a struct declared inside a cbuffer (with its variable), an
// anonymous `typedef struct`, a struct with declarators, FX immediate sampler state
// (glslang and the D3D11 runtime ignore it; it is kept and printed back) and a stray
// `;` after a function body.
cbuffer cbPerFrame : register(b0)
{
    struct LightData
    {
        float4 direction;
        float4 color;
    } g_light;
    float4x4 g_worldViewProj;
};

typedef struct
{
    float3 albedo;
    float roughness;
} Material;

typedef struct SurfaceTag
{
    float3 normal;
    float3 view;
} Surface, SurfaceAlias;

struct ShadowParams { float bias; } g_shadow;

Texture2D g_diffuse : register(t0);
SamplerState g_samLinear
{
    Filter = MIN_MAG_MIP_LINEAR;
    AddressU = Wrap;
    AddressV = Clamp;
    MaxAnisotropy = 4;
};

float3 Shade(Material m, Surface s)
{
    float ndotl = saturate(dot(s.normal, -g_light.direction.xyz));
    return m.albedo * g_light.color.rgb * ndotl * (1 - m.roughness * 0.5);
};

float4 PS_Scene(float4 pos : SV_Position, float3 normal : NORMAL, float2 uv : TEXCOORD0)
    : SV_Target
{
    Material m;
    m.albedo = g_diffuse.Sample(g_samLinear, uv).rgb;
    m.roughness = 0.5;
    SurfaceAlias s;
    s.normal = normalize(normal);
    s.view = float3(0, 0, 1);
    struct Local { float weight; } local;
    local.weight = 1.0 - g_shadow.bias;
    return float4(Shade(m, s) * local.weight, 1);
};
