// rim.surf.hlsl: Unity's rim-lighting example: a diffuse texture plus an emissive rim where
// the view grazes the surface. Unity's Input gives viewDir; here vtxFunc passes the world
// position and sufFunc forms the view direction from cameraPos.

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float3 rimColor : ui_color_Rim_Color;
    float rimPower : ui_powerslider_2_0p5_8_Rim_Power;
};

TextureResource { Texture2D mainTex; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.worldPos = mul(float4(input.position, 1), world).xyz;
    output.uv0 = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 n = normalize(input.normal);
    float3 viewDir = normalize(cameraPos - input.worldPos);
    float rim = 1.0f - saturate(dot(viewDir, n));
    output.normal = n;
    output.diffuse = mainTex.Sample(samplerLinear, input.uv0).rgb;
    output.emission = rimColor * pow(rim, rimPower);
    output.glossiness = glossiness;
    return output;
}
