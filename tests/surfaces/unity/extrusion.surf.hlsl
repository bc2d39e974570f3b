// extrusion.surf.hlsl: Unity's normal-extrusion example: vtxFunc pushes every vertex out
// along its normal ("fat" or "thin" models), so every pass, depth included, moves it.

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float amount : ui_slider_m0p5_0p5_Extrusion;
};

TextureResource { Texture2D mainTex; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 p = input.position + input.normal * amount;
    output.position = mul(float4(p, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.diffuse = mainTex.Sample(samplerLinear, input.uv0).rgb;
    output.glossiness = glossiness;
    return output;
}
