// unity_slices.surf.hlsl: Unity's "slices via clip" example ported: world-space stripes cut
// out of the surface with clip (an alpha-tested render type, so depth and gbuffer keep the
// cut), plus a detail texture read with the engine's clamp and wrap samplers and a
// shadow-map lookup with the comparison sampler.

RenderType { alphatest; twosided };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float sliceCount : ui_intrange_1_16_Slice_Count;
    float useDetail : ui_toggle_Use_Detail;
    float4x4 shadowMatrix : ui_none;
};

TextureResource
{
    Texture2D mainTex;
    Texture2D detailTex;
    Texture2D shadowMap;
};

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float4 worldPos = mul(float4(input.position, 1), world);
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.worldPos = worldPos.xyz;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    clip(frac((input.worldPos.y + input.worldPos.z * 0.1f) * sliceCount) - 0.5f);
    float3 albedo = mainTex.Sample(samplerLinearClamp, input.uv0).rgb;
    if (useDetail > 0.5f)
        albedo *= detailTex.Sample(samplerLinear, input.uv0 * 8).rgb * 2;
    float4 shadowPos = mul(float4(input.worldPos, 1), shadowMatrix);
    float lit = shadowMap.SampleCmpLevelZero(samplerShadow, shadowPos.xy, shadowPos.z);
    output.normal = input.normal;
    output.diffuse = albedo * (0.5f + 0.5f * lit);
    output.glossiness = glossiness;
    output.alpha = 1;
    return output;
}
