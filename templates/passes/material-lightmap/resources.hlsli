// Resources of the lightmapped passes (`material-lightmap`; `forward-lightmap` offers them
// too), in the registers reserved for passes (b4-b7, t64-t127, s12-s15, u4-u7).
// The drawn object's L1 SH lightmap (format shadergen-lightmap-1): one texture per colour
// channel, RGBA = (c0, cx, cy, cz) of the indirect incoming radiance against
// Y00 = 1 / (2 sqrt(pi)) and Y1 = sqrt(3 / (4 pi)) (x, y, z).
Texture2D lightmapR : register(t96);
Texture2D lightmapG : register(t97);
Texture2D lightmapB : register(t98);

cbuffer LightmapParameters : register(b6)
{
    float lightmapReconstruction;  // 0 linear, 1 Geomerics, 2 ZH3
};

static const float LIGHTMAP_PI = 3.14159265f;
static const float LIGHTMAP_Y00 = 0.28209479f;
static const float LIGHTMAP_Y1 = 0.48860251f;

// The exact clamped-cosine convolution of the L1 radiance (negative opposite a bright lobe).
float lightmapLinear(float4 c, float3 n)
{
    return LIGHTMAP_PI * LIGHTMAP_Y00 * c.x + 2.0f * LIGHTMAP_PI / 3.0f * LIGHTMAP_Y1 * dot(c.yzw, n);
}

// Hazel's non-linear reconstruction (Geomerics): a q^p lobe along the L1 direction.
float lightmapGeomerics(float4 c, float3 n)
{
    float mean = LIGHTMAP_Y00 * c.x;
    if (mean <= 0.0f)
        return 0.0f;
    float len = length(c.yzw);
    float cosine = dot(c.yzw / max(len, 1e-20f), n);
    float ratio = saturate(LIGHTMAP_Y1 * len / 3.0f / mean);
    float q = 0.5f * (1.0f + cosine);
    float p = 1.0f + 2.0f * ratio;
    float a = (1.0f - ratio) / (1.0f + ratio);
    return LIGHTMAP_PI * mean * (a + (1.0f - a) * (p + 1.0f) * pow(max(q, 0.0f), p));
}

// Roughton's ZH3: a quadratic zonal harmonic along the L1 direction, hallucinated from it.
float lightmapZH3(float4 c, float3 n)
{
    float len = length(c.yzw);
    float cosine = dot(c.yzw / max(len, 1e-20f), n);
    float ratio = len / max(abs(c.x), 1e-20f);
    float c2 = c.x * (0.08f * ratio + 0.6f * ratio * ratio);
    float y20 = 0.31539157f * (3.0f * cosine * cosine - 1.0f);
    return lightmapLinear(c, n) + LIGHTMAP_PI / 4.0f * c2 * y20;
}

float lightmapChannel(float4 c, float3 n)
{
    if (lightmapReconstruction > 1.5f)
        return lightmapZH3(c, n);
    if (lightmapReconstruction > 0.5f)
        return lightmapGeomerics(c, n);
    return lightmapLinear(c, n);
}

// Indirect irradiance at `uv` (uv1) for the world-space normal `normal`, never negative.
float3 lightmapIrradiance(float2 uv, float3 normal)
{
    float3 n = normalize(normal);
    float3 e = float3(lightmapChannel(lightmapR.Sample(samplerLinearClamp, uv), n),
                      lightmapChannel(lightmapG.Sample(samplerLinearClamp, uv), n),
                      lightmapChannel(lightmapB.Sample(samplerLinearClamp, uv), n));
    return max(e, 0.0f);
}
