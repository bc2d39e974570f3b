// Every feature a surface may use at once: all vertex inputs, every surface output,
// integer and matrix interpolants, helpers with out parameters, user structs, static
// const arrays, a user cbuffer, texture and sampler outside the surface blocks, several
// texture dimensions, both lighting functions.
RenderType { alphatest; twosided; };

ShaderConstant
{
    float4x4 uvTransform <string UIName = "UV Transform";>;
    float3   tint        : ui_color_Tint;
    float    cutoff      : ui_slider_0_1_Cutoff;
    float2   offsets[3]  <string UIName = "Offsets";>;
    row_major float3x3 colorMatrix <string UIName = "Colour Matrix";>;
    float    glossiness  : ui_slider_0_255_Glossiness;
    uint     layer       : ui_drag_0_7_Layer;
};

TextureResource
{
    Texture2D      albedoTex;
    Texture2DArray layerTex;
    TextureCube    envTex;
    Texture3D      noiseTex;
};

cbuffer Wind
{
    float4 windParams;
    float  windTime;
};

Texture2D detailTex;
SamplerState detailSampler;

struct Layer
{
    float3 color;
    float  weight;
};

static const float kWeights[3] = { 0.25f, 0.5f, 0.25f };

void splitColor(float4 c, out float3 rgb, out float a)
{
    rgb = c.rgb;
    a = c.a;
}

Layer sampleLayer(float2 uv, uint index)
{
    Layer l;
    float4 c = layerTex.Sample(samplerLinear, float3(uv, (float)index));
    splitColor(c, l.color, l.weight);
    return l;
}

float3 blurredDetail(float2 uv)
{
    float3 sum = 0;
    [unroll]
    for (int i = 0; i < 3; ++i)
        sum += kWeights[i] * detailTex.Sample(detailSampler, uv + offsets[i]).rgb;
    return sum;
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 p = input.position + input.normal * windParams.x * sin(windTime + input.color.r);
    output.position = mul(float4(p, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.tbn = float3x3(input.tangent.xyz, cross(input.normal, input.tangent.xyz) * input.tangent.w,
                          input.normal);
    output.uv0 = mul(float4(input.uv0, 0, 1), uvTransform).xy;
    output.uv1 = input.uv1;
    output.color = input.color;
    output.layerIndex = layer;
    output.worldPos = mul(float4(p, 1), world).xyz;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;
    float4 albedo = albedoTex.Sample(samplerLinear, input.uv0);
    if (albedo.a < cutoff)
        discard;
    Layer l = sampleLayer(input.uv1, input.layerIndex);
    float3 base = lerp(albedo.rgb, l.color, l.weight) * tint + blurredDetail(input.uv0);
    float3 n = normalize(mul(float3(0, 0, 1), input.tbn) + input.normal);
    float3 v = normalize(cameraPos - input.worldPos);
    output.normal = n;
    output.diffuse = mul(base, colorMatrix) * input.color.rgb;
    output.glossiness = glossiness;
    output.specular = envTex.SampleLevel(samplerLinear, reflect(-v, n), 0).rgb;
    output.emission = noiseTex.Sample(samplerPoint, input.worldPos * 0.1f).rrr * 0.05f;
    output.alpha = albedo.a;
    output.occlusion = input.color.a;
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncLPP(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float4 light = lightBuffer.Sample(samplerPoint, input.pxPos.xy * renderTargetSizeInv);
    float3 c = input.diffuse * light.rgb + input.specular * light.a * input.glossiness / 255.0f;
    output.color = float4(c * input.occlusion + input.emission, input.alpha);
    return output;
}

LIGHT_FUNC_OUTPUT lightFuncForward(LIGHT_FUNC_INPUT input)
{
    LIGHT_FUNC_OUTPUT output;
    float ndl = saturate(dot(normalize(input.normal), normalize(lightDirection)));
    float3 c = input.diffuse * (ambientColor + lightColor * ndl) + input.specular;
    output.color = float4(c * input.occlusion + input.emission, input.alpha);
    return output;
}
