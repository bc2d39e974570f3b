// vertex_displaced.surf.hlsl — displacement along the normal in the vertex function.
// Shows: a texture read in vtxFunc (SampleLevel with an explicit mip, since vertex shaders
// have no derivatives), helpers that read a texture and a material constant, a travelling
// sine wave driven by `time`, a normal rebuilt from central differences of the height
// field along the tangent frame, and a #define switch around the wave term.

#define ENABLE_WAVE 1
#define HEIGHT_MIP  0

RenderType { opaque; }

ShaderConstant
{
    float  glossiness    : ui_slider_0_255_Glossiness;
    float3 tint          : ui_color_Tint;
    float  heightScale   <string UIName = "Height Scale"; float UIMin = 0.0; float UIMax = 0.5; float UIStep = 0.01;> = 0.05;
    float2 heightTexel   <string UIName = "Height Texel Size";> = float2(1.0 / 256.0, 1.0 / 256.0);
    float  waveAmplitude <string UIName = "Wave Amplitude"; float UIMin = 0.0; float UIMax = 0.2;> = 0.02;
    float  waveLength    <string UIName = "Wave Length"; float UIMin = 0.1; float UIMax = 10.0;> = 2.0;
    float  waveSpeed     : ui_slider_0_10_WaveSpeed;
};

TextureResource
{
    Texture2D heightTex;
    Texture2D diffuseTex;
};

float sampleHeight(float2 uv)
{
    return heightTex.SampleLevel(samplerLinear, uv, HEIGHT_MIP).r * heightScale;
}

float waveHeight(float2 uv)
{
#if ENABLE_WAVE
    float k = 6.2831853f / waveLength;
    return waveAmplitude * sin(k * (uv.x + uv.y) - waveSpeed * time);
#else
    return 0.0f;
#endif
}

float totalHeight(float2 uv)
{
    return sampleHeight(uv) + waveHeight(uv);
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float h = totalHeight(input.uv0);
    float3 p = input.position + input.normal * h;
    output.position = mul(float4(p, 1), worldViewProj);

    // Slope of the height field in uv, then tilt the normal against it.
    float2 du = float2(heightTexel.x, 0.0f);
    float2 dv = float2(0.0f, heightTexel.y);
    float dhdu = (totalHeight(input.uv0 + du) - totalHeight(input.uv0 - du)) / (2.0f * heightTexel.x);
    float dhdv = (totalHeight(input.uv0 + dv) - totalHeight(input.uv0 - dv)) / (2.0f * heightTexel.y);
    float3 b = cross(input.normal, input.tangent.xyz) * input.tangent.w;
    float3 n = normalize(input.normal - dhdu * input.tangent.xyz - dhdv * b);

    output.normal = mul(worldInv, float4(n, 0)).xyz;
    output.uv0    = input.uv0;
    output.height = h;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 albedo = diffuseTex.Sample(samplerLinear, input.uv0).rgb;
    // Darken the valleys a little: a cheap cavity term from the interpolated height.
    float cavity = saturate(0.5f + input.height / max(heightScale + waveAmplitude, 1e-3));
    output.normal     = normalize(input.normal);
    output.diffuse    = albedo * tint;
    output.occlusion  = lerp(0.6f, 1.0f, cavity);
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 lightColor = lightBuffer.Sample(samplerLinear, input.pxPos.xy * renderTargetSizeInv);
    output.color = float4(input.diffuse * lightColor.rgb * input.occlusion, 1.0f);
    return output;
}
