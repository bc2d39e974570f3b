// seed.surf.hlsl — the reference surface shader from "Extending the surface shader syntax".
// An opaque surface with one material constant (a UI slider for glossiness), one diffuse
// texture, the vertex and surface functions, and the light pre-pass lighting function.

RenderType
{
    opaque;
};

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
};

TextureResource
{
    Texture2D diffuseTex;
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
    output.normal = input.normal;
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb;
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 lightColor = lightBuffer.Sample(samplerLinear, input.pxPos.xy * renderTargetSizeInv.xy);
    output.color = float4(input.diffuse * lightColor.rgb, 1);
    return output;
}
