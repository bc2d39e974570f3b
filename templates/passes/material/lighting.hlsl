// The light pre-pass material lighting for surfaces without their own lightFuncLPP:
// diffuse times the accumulated diffuse light, specular times its specular intensity
// (lightBuffer.a), plus emission; occlusion darkens the lit part.
LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerPoint, input.pxPos.xy * renderTargetSizeInv);
    float3 lit = input.diffuse * light.rgb + input.specular * light.a;
    output.color = float4(lit * input.occlusion + input.emission, input.alpha);
    return output;
}
