// foliage_alphatest.surf.hlsl — alpha-tested, two-sided foliage with wind sway.
// Shows: RenderType options (alphatest; twosided;), clip(alpha - cutoff) in sufFunc (a side
// effect that keeps the diffuse texture live even in the depth pass), wind sway driven by
// the engine's `time` in world space with sincos, a vertex-colour bend weight and AO,
// a bool checkbox, and a ternary on a material constant.

RenderType
{
    alphatest;
    twosided;
};

ShaderConstant
{
    float  cutoff        : ui_slider_0_1_Cutoff;
    float  glossiness    : ui_slider_0_255_Glossiness;
    float3 tint          : ui_color_Tint;
    bool   useVertexAO   : ui_checkbox_VertexAO;
    float  windStrength  <string UIName = "Wind Strength"; float UIMin = 0.0; float UIMax = 1.0;> = 0.2;
    float  windFrequency <string UIName = "Wind Frequency (Hz)"; float UIMin = 0.0; float UIMax = 4.0;> = 0.8;
    float2 windDirection <string UIName = "Wind Direction (XZ)";> = float2(1.0, 0.0);
}

TextureResource { Texture2D diffuseTex; };

static const float kTwoPi = 6.2831853f;

// Two sines of incommensurate frequencies make a gust that does not look periodic.
float3 windOffset(float3 worldPos, float bend)
{
    float phase = dot(worldPos.xz, float2(0.37f, 0.21f));
    float s, c;
    sincos(kTwoPi * windFrequency * time + phase, s, c);
    float gust = s * 0.7f + sin(kTwoPi * windFrequency * 2.3f * time + phase * 1.7f) * 0.3f;
    float3 dir = float3(windDirection.x, 0.0f, windDirection.y);
    // A little vertical dip with the horizontal push keeps branch length roughly constant.
    return (dir * gust - float3(0.0f, abs(c) * 0.1f, 0.0f)) * (windStrength * bend * bend);
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 worldPos = mul(float4(input.position, 1.0f), world).xyz;
    worldPos += windOffset(worldPos, input.color.r);       // color.r = bend weight
    output.position = mul(float4(worldPos, 1.0f), viewProj);
    output.normal   = mul(worldInv, float4(input.normal, 0.0f)).xyz;
    output.uv0      = input.uv0;
    output.ao       = input.color.a;                        // color.a = baked AO
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float4 albedo = diffuseTex.Sample(samplerLinear, input.uv0);
    clip(albedo.a - cutoff);

    output.normal     = normalize(input.normal);
    output.diffuse    = albedo.rgb * tint;
    output.alpha      = albedo.a;
    output.occlusion  = useVertexAO ? input.ao : 1.0f;
    output.glossiness = glossiness * 0.25f;                 // leaves are mostly rough
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerPoint, input.pxPos.xy * renderTargetSizeInv);
    // Cheap translucency: let some light through from the back side.
    float3 lit = input.diffuse * (light.rgb + 0.25f * light.rgb * input.diffuse);
    output.color = float4(lit * input.occlusion, input.alpha);
    return output;
}
