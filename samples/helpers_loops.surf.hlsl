// helpers_loops.surf.hlsl — parallax occlusion mapping plus a small multi-tap AO filter.
// Shows: user structs (TangentFrame, ParallaxResult), several helper functions calling each
// other, `static const` tables, a [loop] while loop (the POM ray march, with SampleGrad so
// that gradients stay valid inside flow control), an [unroll] for loop over a 5-tap
// kernel, (Struct)0, casts, compound assignment, ++, literal suffixes (1.0f, 0.5h, 5u,
// 0x1F, 1e-3), mul in both orders and a tangent-space view vector interpolant.
#include "include/surface_common.hlsli"

#define POM_MIN_STEPS 8
#define POM_MAX_STEPS 0x1F

RenderType { opaque; };

ShaderConstant
{
    float glossiness    : ui_slider_0_255_Glossiness;
    float parallaxScale <string UIName = "Parallax Depth"; float UIMin = 0.0; float UIMax = 0.15;> = 0.04;
    float aoStrength    : ui_slider_0_1_AOStrength;
    bool  enableParallax : ui_checkbox_Parallax;
};

TextureResource
{
    Texture2D diffuseTex;
    Texture2D normalTex;
    Texture2D heightTex;     // 1 = top surface, 0 = deepest point
    Texture2D occlusionTex;
};

struct TangentFrame
{
    float3 t;
    float3 b;
    float3 n;
};

struct ParallaxResult
{
    float2 uv;
    float  depth;
    uint   steps;
};

// 5-tap binomial kernel, offsets in texels along a diagonal cross.
static const uint   kTapCount = 5u;
static const float  kTapWeights[5] = { 0.0625f, 0.25f, 0.375f, 0.25f, 0.0625f };
static const float2 kTapOffsets[5] =
{
    float2(-2.0f, -1.0f), float2(-1.0f, 1.0f), float2(0.0f, 0.0f), float2(1.0f, -1.0f), float2(2.0f, 1.0f)
};

TangentFrame buildFrame(float3 normal, float4 tangent)
{
    TangentFrame f;
    f.n = normalize(mul(worldInv, float4(normal, 0.0f)).xyz);
    f.t = normalize(mul(float4(tangent.xyz, 0.0f), world).xyz);
    f.b = cross(f.n, f.t) * tangent.w;
    return f;
}

float3 toTangentSpace(TangentFrame f, float3 v)
{
    float3x3 tbn = float3x3(f.t, f.b, f.n);
    return mul(tbn, v);          // matrix * column vector: dot with each row
}

ParallaxResult parallaxOcclusion(float2 uv, float3 viewTS, float scale)
{
    ParallaxResult r = (ParallaxResult)0;
    r.uv = uv;
    float3 v = normalize(viewTS);
    uint maxSteps = (uint)lerp((float)POM_MAX_STEPS, (float)POM_MIN_STEPS, saturate(v.z));
    float stepSize = 1.0f / (float)maxSteps;
    float2 delta = v.xy / max(v.z, 0.1f) * scale * stepSize;

    float2 dx = ddx(uv);
    float2 dy = ddy(uv);
    float rayHeight = 1.0f;
    float surface = heightTex.SampleGrad(samplerLinear, uv, dx, dy).r;
    float prevSurface = surface;

    [loop]
    while (surface < rayHeight && r.steps < maxSteps)
    {
        prevSurface = surface;
        r.uv -= delta;
        rayHeight -= stepSize;
        surface = heightTex.SampleGrad(samplerLinear, r.uv, dx, dy).r;
        r.steps++;
    }

    // Intersect the ray with the segment between the last two height samples.
    float after  = surface - rayHeight;
    float before = prevSurface - (rayHeight + stepSize);
    float w = after / min(after - before, -1e-3);
    r.uv = lerp(r.uv, r.uv + delta, w);
    r.depth = 1.0f - (rayHeight + stepSize * w);
    return r;
}

float filteredOcclusion(float2 uv)
{
    uint width, height;
    occlusionTex.GetDimensions(width, height);
    float2 texel = 1.0f / float2(width, height);
    float ao = 0.0f;
    [unroll]
    for (uint i = 0; i < kTapCount; ++i)
    {
        ao += kTapWeights[i] * occlusionTex.SampleLevel(samplerLinear, uv + kTapOffsets[i] * texel, 0).r;
    }
    return ao;
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float4 worldPos = mul(float4(input.position, 1.0f), world);
    output.position = mul(worldPos, viewProj);

    TangentFrame f = buildFrame(input.normal, input.tangent);
    output.worldNormal    = f.n;
    output.worldTangent   = f.t;
    output.worldBitangent = f.b;
    output.viewTS = toTangentSpace(f, cameraPos - worldPos.xyz);
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;

    float2 uv = input.uv0;
    float depth = 0.0f;
    if (enableParallax)
    {
        ParallaxResult pr = parallaxOcclusion(uv, input.viewTS, parallaxScale);
        uv = pr.uv;
        depth = pr.depth;
    }

    float3 tn = unpackNormalRG(normalTex.Sample(samplerLinear, uv).rg);
    float3x3 tbn = float3x3(input.worldTangent, input.worldBitangent, input.worldNormal);
    output.normal = normalize(mul(tn, tbn));

    float ao = lerp(1.0f, filteredOcclusion(uv), aoStrength);
    ao *= 1.0f - 0.5h * depth;                  // deeper is darker
    output.diffuse    = diffuseTex.Sample(samplerLinear, uv).rgb;
    output.occlusion  = ao;
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerPoint, input.pxPos.xy * renderTargetSizeInv);
    output.color = float4(input.diffuse * light.rgb * input.occlusion, 1.0f);
    return output;
}
