// raw_clear.surf.hlsl -- the transparent twin of raw.surf.hlsl (half see-through), so
// the transparent objects' forward pass meets the same degenerate normals.
RenderType { transparent; };

ShaderConstant
{
    float glossiness : ui_slider_1_255_Glossiness;
    float3 tint      : ui_color_Tint;
};

TextureResource { Texture2D diffuseTex; };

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
    output.normal = input.normal;
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb * tint;
    output.specular = float3(0.5f, 0.5f, 0.5f);
    output.glossiness = glossiness;
    output.alpha = 0.5f;
    return output;
}
