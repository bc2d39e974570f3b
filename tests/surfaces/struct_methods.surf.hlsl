// Struct member functions and typedefs in a surface: both targets print them (GLSL has
// neither: member functions become functions of an inout object, typedefs are spelled
// out where used). A field read through `this`, a sibling call, a static member
// function, a plain typedef, an array typedef with an initializer list.
RenderType { opaque; };

ShaderConstant
{
    float  glossiness : ui_slider_0_255_Glossiness;
    float3 baseColor  : ui_color_BaseColor;
    float  rate       : ui_slider_0_10_Rate;
};

TextureResource
{
    Texture2D albedoTex;
};

typedef float3 Color;
typedef float2 Ramp[2];

struct Pulse
{
    float speed;
    float offset;

    float phase(float t) { return frac(t * speed + this.offset); }
    float wave(float t) { return 0.5f + 0.5f * cos(phase(t) * 6.2831853f); }
    void slow(float by) { speed *= by; }
    static float shaped(float x) { return smoothstep(0.0f, 1.0f, x); }
};

Color tint(Color c, float amount)
{
    Ramp ramp = { float2(0.25f, 1.0f), float2(0.75f, 0.5f) };
    float k = lerp(ramp[0].x, ramp[1].x, amount) * ramp[0].y + ramp[1].y * 0.0f;
    return c * k;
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
    Pulse pulse;
    pulse.speed = rate;
    pulse.offset = input.uv0.x;
    pulse.slow(0.5f);
    float amount = Pulse::shaped(pulse.wave(input.uv0.y * 4.0f));
    Color albedo = albedoTex.Sample(samplerLinear, input.uv0).rgb;
    output.normal     = normalize(input.normal);
    output.diffuse    = tint(albedo * baseColor, amount);
    output.glossiness = glossiness;
    return output;
}
