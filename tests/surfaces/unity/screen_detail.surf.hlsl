// screen_detail.surf.hlsl: Unity's screen-space detail example: the detail texture is
// looked up by the pixel's position on screen (here SV_Position times the render target's
// inverse size), so it stays fixed on screen while the object moves.

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float screenTiling : ui_slider_1_16_Screen_Tiling;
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
    float2 screenUV = input.position.xy * renderTargetSizeInv * screenTiling;
    float3 detail = detailTex.Sample(samplerLinear, screenUV).rgb * 2;
    output.normal = input.normal;
    output.diffuse = mainTex.Sample(samplerLinear, input.uv0).rgb * detail;
    output.glossiness = glossiness;
    return output;
}
