// two_layer_blend.surf.hlsl — two albedo layers (e.g. rock and moss) blended per pixel.
// Shows: a blend weight from the vertex colour (color.g) or, with USE_MASK_TEXTURE, from a
// mask texture, sharpened by per-layer heights (heightBlendWeight from the shared include),
// lerp/saturate/pow, different tiling per layer (uv0 and uv1), #if/#else in a helper, a
// user struct returned by a helper, and the float3-from-float4 swizzle idiom.
#include "include/surface_common.hlsli"

#define USE_MASK_TEXTURE 1

RenderType { opaque; };

ShaderConstant
{
    float  glossiness     : ui_slider_0_255_Glossiness;
    float3 tint0          : ui_color_BaseTint;
    float3 tint1          : ui_color_TopTint;
    float  blendSharpness : ui_slider_1_32_BlendSharpness;
    float  tiling1        <string UIName = "Top Layer Tiling"; float UIMin = 1; float UIMax = 32;> = 4;
    float  topGlossScale  <string UIName = "Top Layer Gloss"; float UIMin = 0; float UIMax = 1;> = 0.3;
};

TextureResource
{
    Texture2D layer0Tex;   // rgb = albedo, a = height
    Texture2D layer1Tex;   // rgb = albedo, a = height
    Texture2D maskTex;
};

struct LayerSample
{
    float3 albedo;
    float  height;
};

LayerSample sampleLayer(Texture2D tex, float2 uv, float3 tint)
{
    LayerSample s;
    float4 t = tex.Sample(samplerLinear, uv);
    s.albedo = t.rgb * tint;
    s.height = t.a;
    return s;
}

float blendMask(float2 uv, float4 vertexColor)
{
#if USE_MASK_TEXTURE
    return maskTex.Sample(samplerLinear, uv).r * vertexColor.g;
#else
    return vertexColor.g;
#endif
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal   = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0      = input.uv0;
    output.uv1      = input.uv1 * tiling1;
    output.color    = input.color;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    LayerSample base = sampleLayer(layer0Tex, input.uv0, tint0);
    LayerSample top  = sampleLayer(layer1Tex, input.uv1, tint1);

    float mask = blendMask(input.uv0, input.color);
    float w = heightBlendWeight(mask, base.height, top.height, blendSharpness);
    // Moss settles on upward-facing parts: bias by the normal's y.
    float3 n = normalize(input.normal);
    w = saturate(w * pow(saturate(n.y * 0.5f + 0.5f), 0.5f) * 1.25f);

    output.normal     = n;
    output.diffuse    = lerp(base.albedo, top.albedo, w);
    output.glossiness = glossiness * lerp(1.0f, topGlossScale, w);
    output.occlusion  = saturate(lerp(base.height, 1.0f, 0.5f));
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float3 light = lightBuffer.Sample(samplerLinear, input.pxPos.xy * renderTargetSizeInv).rgb;
    output.color = float4(input.diffuse * light * input.occlusion, 1);
    return output;
}
