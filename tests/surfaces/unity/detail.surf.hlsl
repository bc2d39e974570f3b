// detail.surf.hlsl: Unity's detail-texture example: the albedo multiplied by a tiled detail
// texture (times 2, so mid-grey detail leaves it unchanged), switched by a float toggle.

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float detailTiling : ui_slider_1_32_Detail_Tiling;
    float useDetail : ui_toggle_Detail;
};

TextureResource
{
    Texture2D mainTex;
    Texture2D detailTex;
};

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
    float3 albedo = mainTex.Sample(samplerLinear, input.uv0).rgb;
    float3 detail = detailTex.Sample(samplerLinear, input.uv0 * detailTiling).rgb * 2;
    output.diffuse = useDetail > 0.5f ? albedo * detail : albedo;
    output.normal = input.normal;
    output.glossiness = glossiness;
    return output;
}
