// lambert.surf.hlsl — a plain Lambertian surface: albedo = tint * texture, no specular,
// optional emission.  What the voxel cone tracing ground truth assumes of a scene
// (render/truth/indirect.py: diffuse reflection only), so its scenes use it.

RenderType { opaque; };

ShaderConstant
{
    float3 tint          : ui_color_Tint;
    float3 emissiveColor : ui_color_EmissiveColor;
    float  intensity     <string UIName = "Emission Intensity (HDR)"; float UIMin = 0.0; float UIMax = 16.0;> = 0.0;
};

TextureResource
{
    Texture2D diffuseTex;
};

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal   = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0      = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal     = normalize(input.normal);
    output.diffuse    = diffuseTex.Sample(samplerLinear, input.uv0).rgb * tint;
    output.emission   = emissiveColor * intensity;
    output.glossiness = 0.0f;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerLinear, input.pxPos.xy * renderTargetSizeInv);
    output.color = float4(input.diffuse * light.rgb + input.emission, 1.0f);
    return output;
}
