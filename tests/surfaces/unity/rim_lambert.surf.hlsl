// rim_lambert.surf.hlsl: Unity's rim-lighting example with the "SimpleLambert" custom
// lighting model, ported with derived inputs only: sufFunc reads viewDir, worldPos, the
// vertex colour and the front-facing flag (two-sided: back faces flip their normal) without
// vtxFunc passing them; lightFuncForward reads lightDir, lightColor and attenuation, so the
// forward pass runs it once per light of the scene.  Two keyword sets (Unity's
// `#pragma multi_compile _ RIM_ON` and `_ VERTEX_COLOR`) switch the rim and the vertex
// colour: a variant without RIM_ON has no view direction at all.

Keywords { _ RIM_ON; _ VERTEX_COLOR; };
RenderType { opaque; twosided; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float3 rimColor : ui_color_Rim_Color;
    float rimPower : ui_slider_0p5_8_Rim_Power;
    float fadeHeight : ui_slider_0_4_Fade_Height;
};

TextureResource { Texture2D mainTex; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 n = normalize(input.normal);
    n = input.isFrontFace ? n : -n;
    float fade = saturate(input.worldPos.y / max(fadeHeight, 0.001f));
    float3 albedo = mainTex.Sample(samplerLinear, input.uv0).rgb * fade;
#ifdef VERTEX_COLOR
    albedo *= input.color.rgb;
#endif
    output.normal = n;
    output.diffuse = albedo;
#if defined(RIM_ON)
    float rim = 1.0f - saturate(dot(input.viewDir, n));
    output.emission = rimColor * pow(rim, rimPower);
#endif
    output.glossiness = glossiness;
    return output;
}

// Unity: half NdotL = dot(s.Normal, lightDir); c.rgb = s.Albedo * _LightColor0.rgb * (NdotL * atten);
LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float ndl = saturate(dot(normalize(input.normal), input.lightDir));
    output.color = float4(input.diffuse * input.lightColor * (ndl * input.attenuation), 1.0f);
    return output;
}
