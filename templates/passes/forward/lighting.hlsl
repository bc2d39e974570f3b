// Built-in forward lighting for surfaces without their own lightFuncForward: Blinn-Phong
// of one light.  It reads the per-light inputs, so the forward frame runs it once per light
// of the scene (ForwardLights) and adds the ambient term and the emission once
// (shadergenAmbient).  Occlusion darkens the ambient and the direct light, as in the light
// pre-pass.  Glossiness is the seed's 0..255 range, used as the specular exponent (at
// least 1, so pow(0, g) stays 0).  Normals with no direction (degenerate geometry) and a
// half vector of a light straight behind the view are zero, not NaN: such a pixel gets
// ambient only.
LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float3 n = normalizeOrZero(input.normal);
    float3 h = normalizeOrZero(input.lightDir + input.viewDir);
    float ndl = saturate(dot(n, input.lightDir));
    float spec = pow(saturate(dot(n, h)), max(input.glossiness, 1.0f)) * ndl;
    float3 lit = (input.diffuse * ndl + input.specular * spec) * input.lightColor;
    output.color = float4(lit * (input.attenuation * input.occlusion), input.alpha);
    return output;
}
