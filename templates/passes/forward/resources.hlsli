// Resources the forward pass offers (registers reserved for passes: b4-b7, t64-t127,
// s12-s15, u4-u7).  The constant ambient term, and the scene's first directional light for
// lighting functions that light with one light only.
cbuffer Lighting : register(b4)
{
    float3 lightDirection;  // world space, pointing towards the light
    float3 lightColor;
    float3 ambientColor;
};

// Every light of the scene, for lighting functions that read LIGHT_FUNC_INPUT's lightDir,
// lightColor or attenuation (the built-in lighting.hlsl does): the frame calls those once
// per light and sums the colours (README "Derived inputs").
cbuffer ForwardLights : register(b5)
{
    float4 lightVectors[8];  // xyz: direction towards a directional light, or a point light's
                             // world position; w: 0 directional, 1 point
    float4 lightColors[8];   // rgb: colour; a: a point light's range
    int lightCount;
};

int shadergenLightCount()
{
    return min(lightCount, 8);
}

// World space, normalized, from the surface towards light `index`.
float3 shadergenLightDirection(int index, float3 worldPos)
{
    float4 v = lightVectors[index];
    return v.w > 0.5f ? normalize(v.xyz - worldPos) : normalize(v.xyz);
}

// 1 for a directional light; a point light fades as (1 - distance / range)^2, as in the
// light pre-pass renderer's light buffer.
float shadergenLightAttenuation(int index, float3 worldPos)
{
    float4 v = lightVectors[index];
    float fade = saturate(1.0f - length(v.xyz - worldPos) / max(lightColors[index].a, 0.0001f));
    return v.w > 0.5f ? fade * fade : 1.0f;
}

float3 shadergenLightColor(int index)
{
    return lightColors[index].rgb;
}

// What the frame adds once besides the lights: the ambient term on the diffuse colour.
float3 shadergenAmbient(float3 diffuse, float occlusion)
{
    return diffuse * ambientColor * occlusion;
}
