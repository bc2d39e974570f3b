// Built-in forward lighting for surfaces without their own lightFuncForward: Blinn-Phong
// with one directional light and a constant ambient term.  The world-space position comes
// from the pixel position and depth through viewProjInv, so it works for any vtxFunc.
// Glossiness is the seed's 0..255 range, used as the specular exponent (at least 1, so
// pow(0, g) stays 0).  Normals with no direction (degenerate geometry) and a half vector
// of a light straight behind the view are zero, not NaN: such a pixel gets ambient only.
LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float2 ndc = input.pxPos.xy * renderTargetSizeInv * float2(2.0f, -2.0f) + float2(-1.0f, 1.0f);
    float4 world = mul(float4(ndc, input.pxPos.z, 1.0f), viewProjInv);
    float3 v = normalizeOrZero(cameraPos - world.xyz / world.w);
    float3 n = normalizeOrZero(input.normal);
    float3 l = normalizeOrZero(lightDirection);
    float3 h = normalizeOrZero(l + v);
    float ndl = saturate(dot(n, l));
    float spec = pow(saturate(dot(n, h)), max(input.glossiness, 1.0f)) * ndl;
    float3 lit = input.diffuse * (ambientColor + lightColor * ndl) + input.specular * lightColor * spec;
    output.color = float4(lit * input.occlusion + input.emission, input.alpha);
    return output;
}
