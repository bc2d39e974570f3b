// unity_triplanar.surf.hlsl: triplanar mapping as Unity's surface-shader examples do it,
// ported without workarounds. A helper carries the world position and normal together, so
// `explain` must tell apart what feeds each (worldInv feeds the normal only).

RenderType { opaque; };

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
    float tiling : ui_slider_0_8_Tiling;
};

TextureResource { Texture2D diffuseTex; };

struct WorldVertex
{
    float3 position;
    float3 normal;
};

WorldVertex toWorld(float3 p, float3 n)
{
    WorldVertex wv;
    wv.position = mul(float4(p, 1), world).xyz;
    wv.normal = normalize(mul(worldInv, float4(n, 0)).xyz);
    return wv;
}

float3 triplanar(float3 p, float3 n)
{
    float3 w = abs(n);
    w = w / (w.x + w.y + w.z);
    return diffuseTex.Sample(samplerLinear, p.yz).rgb * w.x
         + diffuseTex.Sample(samplerLinear, p.xz).rgb * w.y
         + diffuseTex.Sample(samplerLinear, p.xy).rgb * w.z;
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    WorldVertex wv = toWorld(input.position, input.normal);
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.worldPos = wv.position;
    output.normal = wv.normal;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = triplanar(input.worldPos * tiling, input.normal);
    output.normal = input.normal;
    output.glossiness = glossiness;
    return output;
}
