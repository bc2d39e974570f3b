// unity_reflection.surf.hlsl: Unity's cube-map reflection example ported: the world
// reflection vector looks up a TextureCube, which feeds the emission (a mirror-like
// surface lit by its environment), over a dim diffuse base.

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float3 baseColor : ui_color_BaseColor;
    float reflectivity : ui_slider_0_1_Reflectivity;
};

TextureResource { TextureCube envCube; };

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 worldPos = mul(float4(input.position, 1), world).xyz;
    float3 worldNormal = normalize(mul(worldInv, float4(input.normal, 0)).xyz);
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = worldNormal;
    output.worldRefl = reflect(worldPos - cameraPos, worldNormal);
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.diffuse = baseColor;
    output.glossiness = glossiness;
    output.emission = envCube.Sample(samplerLinear, input.worldRefl).rgb * reflectivity;
    return output;
}
