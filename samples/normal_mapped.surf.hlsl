// normal_mapped.surf.hlsl — tangent-space normal mapping.
// Shows: a tangent frame built in vtxFunc from input.tangent (xyz = tangent, w = bitangent
// handedness, +1 or -1), three world-space frame interpolants (worldNormal, worldTangent,
// worldBitangent) that sufFunc re-orthonormalises, a two-channel normal map decoded by a
// helper from a shared include, a specular/gloss map, and both UI annotation forms.
#include "include/surface_common.hlsli"

RenderType { opaque; };

ShaderConstant
{
    float  glossiness   : ui_slider_0_255_Glossiness;
    float3 tint         : ui_color_Tint;
    float  bumpStrength <string UIName = "Bump Strength"; float UIMin = 0.0; float UIMax = 2.0;> = 1.0;
    float2 uvScale      <string UIName = "UV Scale"; float UIMin = 0.25; float UIMax = 16.0;> = float2(1.0, 1.0);
};

TextureResource
{
    Texture2D diffuseTex;
    Texture2D normalTex;     // RG = tangent-space normal xy (BC5)
    Texture2D specularTex;   // RGB = specular colour, A = gloss scale
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1.0f), worldViewProj);

    // Normals go through the inverse transpose, tangents through the world matrix.
    float3 n = normalize(mul(worldInv, float4(input.normal, 0.0f)).xyz);
    float3 t = normalize(mul(float4(input.tangent.xyz, 0.0f), world).xyz);
    t = normalize(t - n * dot(n, t));                       // Gram-Schmidt
    float handedness = input.tangent.w < 0.0f ? -1.0f : 1.0f;

    output.worldNormal    = n;
    output.worldTangent   = t;
    output.worldBitangent = cross(n, t) * handedness;
    output.uv0 = input.uv0 * uvScale;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;

    float3 tn = unpackNormalRG(normalTex.Sample(samplerLinear, input.uv0).rg);
    tn.xy *= bumpStrength;

    // Rows are T, B, N: mul(row vector, tbn) takes tangent space to world space.
    float3x3 tbn = float3x3(normalize(input.worldTangent),
                            normalize(input.worldBitangent),
                            normalize(input.worldNormal));
    output.normal = normalize(mul(tn, tbn));

    float4 albedo = diffuseTex.Sample(samplerLinear, input.uv0);
    float4 spec   = specularTex.Sample(samplerLinear, input.uv0);
    output.diffuse    = albedo.rgb * tint;
    output.specular   = spec.rgb;
    output.glossiness = glossiness * spec.a;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    // Light buffer: rgb = accumulated diffuse light, a = specular intensity (luminance).
    float4 light = lightBuffer.Sample(samplerPoint, input.pxPos.xy * renderTargetSizeInv);
    float3 specLight = light.rgb * (light.a / max(luminance(light.rgb), 1e-3));
    output.color = float4(input.diffuse * light.rgb + input.specular * specLight, 1.0f);
    return output;
}
