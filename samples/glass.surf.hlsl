// glass.surf.hlsl — transparent, tinted glass with a Fresnel-weighted reflection.
// Shows: RenderType transparent (with the twosided option), a TextureCube in the
// TextureResource block, a world-space view vector interpolant, reflect() and a cube map
// lookup with a gloss-driven mip (SampleLevel), Fresnel from the shared include driving
// alpha (more opaque at grazing angles), and a forward-only lighting function.
#include "include/surface_common.hlsli"

RenderType { transparent; twosided; };

ShaderConstant
{
    float3 glassTint  : ui_color_Tint;
    float  opacity    : ui_slider_0_1_Opacity;
    float  glossiness : ui_slider_0_255_Glossiness;
    float  ior        <string UIName = "Index of Refraction"; float UIMin = 1.0; float UIMax = 2.5;> = 1.5;
    float  envMipCount <string UIName = "Environment Mip Count"; int UIMin = 1; int UIMax = 12;> = 8;
}

TextureResource
{
    TextureCube envTex;
    Texture2D   dirtTex;    // rgb = dirt colour, a = dirt coverage
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 worldPos = mul(float4(input.position, 1.0f), world).xyz;
    output.position = mul(float4(worldPos, 1.0f), viewProj);
    output.normal   = mul(worldInv, float4(input.normal, 0.0f)).xyz;
    output.viewDir  = cameraPos - worldPos;
    output.uv0      = input.uv0;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 n = normalize(input.normal);
    float3 v = normalize(input.viewDir);
    float f0 = SQR((ior - 1.0f) / (ior + 1.0f));
    float fresnel = fresnelSchlick(saturate(dot(n, v)), f0);

    float roughMip = (1.0f - glossiness / 255.0f) * (envMipCount - 1.0f);
    float3 r = reflect(-v, n);
    float3 env = envTex.SampleLevel(samplerLinear, r, roughMip).rgb;

    float4 dirt = dirtTex.Sample(samplerLinear, input.uv0);
    output.normal     = n;
    output.diffuse    = lerp(glassTint, dirt.rgb, dirt.a);
    output.specular   = env * fresnel;
    output.alpha      = saturate(lerp(opacity, 1.0f, fresnel) + dirt.a);
    output.glossiness = glossiness;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    // Premultiplied: the transmitted tint is the blend's job, add the reflection on top.
    output.color = float4(input.diffuse * input.alpha + input.specular, input.alpha);
    return output;
}
