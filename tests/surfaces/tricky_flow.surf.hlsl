// Data flow that pruning must get right: out parameters read back inside the callee,
// inout parameters, nested struct fields, arrays of structs, multiple declarators,
// a do-while with continue, switch fall-through, sincos with one output used,
// GetDimensions, swizzled compound writes, a helper called with different demands,
// an early return from a helper, a local struct and a ternary.
RenderType { alphatest; };

ShaderConstant
{
    float  glossiness : ui_slider_0_255_Glossiness;
    float  cutoff     : ui_slider_0_1_Cutoff;
    float4 params     <string UIName = "Params";>;
    int    mode       : ui_drag_0_3_Mode;
};

TextureResource
{
    Texture2D albedoTex;
    Texture2D detailTex;
};

struct Inner { float3 color; float weight; };
struct Outer { Inner a; Inner b; float mixFactor; };

void accumulate(inout float3 sum, float3 value, out float weight)
{
    weight = saturate(dot(value, 1.0f / 3.0f));
    sum += value * weight;
    weight = weight * 0.5f + 0.25f;   // the out parameter is read back before returning
}

Inner shade(float2 uv, float scale)
{
    Inner result;
    result.color = albedoTex.Sample(samplerLinear, uv).rgb * scale;
    result.weight = scale;
    if (scale <= 0.0f)
        return result;                 // early return
    result.weight = scale * params.x;
    return result;
}

float waveOf(float t)
{
    float s, c;
    sincos(t, s, c);
    return s;
}

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    float3 p = input.position, n = input.normal * 2.0f - 0.0f;
    output.position = mul(float4(p, 1), worldViewProj);
    output.normal = mul(worldInv, float4(n, 0)).xyz;
    output.uv0 = input.uv0;
    output.uv1 = input.uv1 + waveOf(time) * 0.01f;
    output.tint = input.color;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;
    struct Local { float value; };
    Local local;
    local.value = params.y;

    Outer o;
    o.a = shade(input.uv0, 1.0f);
    o.b = shade(input.uv1, params.z);
    o.mixFactor = saturate(local.value);
    Inner layers[2];
    layers[0] = o.a;
    layers[1] = o.b;

    clip(o.a.weight - cutoff);

    float3 sum = 0;
    float w0, w1;
    accumulate(sum, layers[0].color, w0);
    accumulate(sum, layers[1].color, w1);

    uint width, height;
    detailTex.GetDimensions(width, height);
    float2 texel = 1.0f / float2(width, height);
    float3 detail = detailTex.Sample(samplerLinear, input.uv0 + texel).rgb;
    detail.rg *= 0.5f;

    int i = 0;
    float gloss = glossiness;
    do
    {
        i++;
        if (i == 2)
            continue;
        gloss *= 0.9f;
    } while (i < 4);

    switch (mode)
    {
    case 0:
        gloss += 1.0f;
    case 1:
        gloss += 2.0f;
        break;
    default:
        gloss = mode > 2 ? gloss * 0.5f : gloss;
        break;
    }

    output.normal = normalize(input.normal);
    output.diffuse = lerp(sum, detail, o.mixFactor) * input.tint.rgb;
    output.glossiness = gloss + w0 * 0.0f;
    output.alpha = o.a.weight;
    output.occlusion = input.tint.a * (w0 + w1);
    return output;
}
