// A surface with no lighting functions of its own: the light pre-pass uses the material
// pass's default lightFuncLPP and the forward pass its built-in Blinn-Phong, which model
// the same light, so the two renderers must agree on it (tests/test_lpp_renderer.py).
RenderType { opaque; };

ShaderConstant
{
    float3 tint       : ui_color_Tint;
    float  glossiness : ui_slider_1_255_Glossiness;
    float  shine      : ui_slider_0_1_Specular;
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
    output.normal = normalize(input.normal);
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb * tint;
    output.specular = shine;
    output.glossiness = glossiness;
    return output;
}
