// toon_ramp.surf.hlsl: Unity's toon-ramp lighting example: the forward lighting function
// maps the wrapped N.L through a ramp texture (read with the clamping engine sampler, so
// the ramp's ends never wrap into each other); the light pre-pass keeps plain lighting.

RenderType { opaque; };

ShaderConstant { float glossiness : ui_slider_0_255_Glossiness; };

TextureResource
{
    Texture2D mainTex;
    Texture2D rampTex;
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
    output.normal = normalize(input.normal);
    output.diffuse = mainTex.Sample(samplerLinear, input.uv0).rgb;
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float wrapped = dot(normalize(input.normal), normalize(lightDirection)) * 0.5f + 0.5f;
    float3 ramp = rampTex.Sample(samplerLinearClamp, float2(wrapped, 0.5f)).rgb;
    output.color = float4(input.diffuse * (ambientColor + lightColor * ramp), 1.0f);
    return output;
}
