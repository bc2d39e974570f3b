// custom_vertex_data.surf.hlsl: Unity's custom-data example: vtxFunc computes a value per
// vertex (here the absolute object-space normal, tinted by the vertex colour) and the
// surface function reads it back as an interpolant.

RenderType { opaque; };

ShaderConstant { float glossiness : ui_slider_0_255_Glossiness; };

TextureResource { Texture2D mainTex; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.customColor = abs(input.normal) * input.color.rgb;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.diffuse = mainTex.Sample(samplerLinear, input.uv0).rgb * input.customColor;
    output.glossiness = glossiness;
    return output;
}
