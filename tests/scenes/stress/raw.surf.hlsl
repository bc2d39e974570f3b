// raw.surf.hlsl -- the stress suite's opaque surface: it hands the interpolated normal to
// the engine as it arrives (zero, flipped or unnormalized on degenerate geometry), with
// specular and a high glossiness, so that only the engine's and the renderers' own code
// (normalToGBuffer, the passes' lighting, the light buffer, AO) stands between a
// degenerate input and a NaN.  A surface that normalizes a zero normal itself gets the
// NaN any GPU gives it: that is the surface's business.
RenderType { opaque; };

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
    return output;
}
