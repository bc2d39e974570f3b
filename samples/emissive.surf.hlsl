// emissive.surf.hlsl — a self-lit surface with a pulsing HDR emission.
// Shows: emission = texture * colour * HDR intensity, modulated by a pulse from `time`
// (smoothstep-shaped, switchable with a checkbox), both lighting functions (lightFuncLPP for
// the light pre-pass material pass and lightFuncForward with a hemisphere ambient and one
// fixed key light), and the emission feeding the lighting functions' output only.

RenderType { opaque; };

ShaderConstant
{
    float  glossiness    : ui_slider_0_255_Glossiness;
    float3 baseColor     : ui_color_BaseColor;
    float3 emissiveColor : ui_color_EmissiveColor;
    float  intensity     <string UIName = "Emission Intensity (HDR)"; float UIMin = 0.0; float UIMax = 64.0;> = 8.0;
    bool   pulse         : ui_checkbox_Pulse;
    float  pulseRate     <string UIName = "Pulse Rate (Hz)"; float UIMin = 0.0; float UIMax = 10.0;> = 1.5;
    float  pulseDepth    : ui_slider_0_1_PulseDepth;
    float3 ambientSky    : ui_color_AmbientSky;
    float3 ambientGround : ui_color_AmbientGround;
};

TextureResource
{
    Texture2D diffuseTex;
    Texture2D emissiveTex;
};

static const float3 kKeyLightDir   = float3(0.3f, 0.8f, 0.52f);  // towards the light
static const float3 kKeyLightColor = float3(1.0f, 0.95f, 0.85f);

float pulseFactor(float t)
{
    float phase = frac(t * pulseRate);
    float wave = 0.5f + 0.5f * cos(phase * 6.2831853f);
    wave = smoothstep(0.0f, 1.0f, wave);
    return pulse ? lerp(1.0f - pulseDepth, 1.0f, wave) : 1.0f;
}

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
    float4 albedo = diffuseTex.Sample(samplerLinear, input.uv0);
    float3 glow   = emissiveTex.Sample(samplerLinear, input.uv0).rgb;

    output.normal     = normalize(input.normal);
    output.diffuse    = albedo.rgb * baseColor;
    output.emission   = glow * emissiveColor * (intensity * pulseFactor(time));
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerLinear, input.pxPos.xy * renderTargetSizeInv);
    output.color = float4(input.diffuse * light.rgb + input.emission, 1.0f);
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float3 n = normalize(input.normal);
    float3 ambient = lerp(ambientGround, ambientSky, n.y * 0.5f + 0.5f);
    float ndl = saturate(dot(n, normalize(kKeyLightDir)));
    float3 lit = input.diffuse * (ambient + kKeyLightColor * ndl);
    output.color = float4(lit + input.emission, 1.0f);
    return output;
}
