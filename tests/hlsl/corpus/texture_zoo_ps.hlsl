// glslang: -S frag -e main
// Exercises every SM5 texture kind a material debug view might touch: 1D, 1D array,
// 2D (SampleGrad, SampleBias, .mips[][]), 2D MS (Load with sample index), 3D, cube,
// cube array, plus GetDimensions in its various overloads.

Texture1D<float4>        rampTex     : register(t0);
Texture1DArray<float4>   rampArray   : register(t1);
Texture2D<float4>        albedoTex   : register(t2);
Texture2DMS<float4, 4>   msColor     : register(t3);
Texture3D<float>         volumeTex   : register(t4);
TextureCube<float4>      envCube     : register(t5);
TextureCubeArray<float4> probeArray  : register(t6);
Texture2DArray<float2>   flowArray   : register(t7);
SamplerState             linearWrap  : register(s0);

cbuffer Debug : register(b0)
{
    uint   mode;
    float  lod;
    uint   probeIndex;
    float  volumeSlice;
    float4 tint;
};

float4 sampleRamp(float t)
{
    float w;
    rampTex.GetDimensions(w);
    float a = rampTex.Sample(linearWrap, t).x;
    float b = rampArray.SampleLevel(linearWrap, float2(t, 1), 0).y;
    return float4(a, b, w, 1);
}

float4 sampleAlbedo(float2 uv)
{
    float2 dx = ddx(uv), dy = ddy(uv);
    float4 g = albedoTex.SampleGrad(linearWrap, uv, dx * 2, dy * 2);
    float4 b = albedoTex.SampleBias(linearWrap, uv, -0.5f);
    uint mw, mh, levels;
    albedoTex.GetDimensions(1, mw, mh, levels);
    int2 texel = int2(uv * float2(mw, mh));
    float4 m = albedoTex.mips[1][texel];
    float4 l = albedoTex.Load(int3(texel, 1), int2(1, 0));
    return (g + b + m + l) * 0.25f + levels * 0.0f;
}

float4 resolveMS(int2 pixel)
{
    uint w, h, samples;
    msColor.GetDimensions(w, h, samples);
    float4 sum = 0;
    [unroll] for (int s = 0; s < 4; s++)
        sum += msColor.Load(pixel, s);
    return sum / samples;
}

float4 main(float4 pos : SV_Position, float2 uv : TEXCOORD0, float3 dir : TEXCOORD1) : SV_Target
{
    float4 c;
    switch (mode)
    {
    case 0:  c = sampleRamp(uv.x); break;
    case 1:  c = sampleAlbedo(uv); break;
    case 2:  c = resolveMS(int2(pos.xy)); break;
    case 3:  c = volumeTex.SampleLevel(linearWrap, float3(uv, volumeSlice), lod).xxxx; break;
    case 4:  c = envCube.SampleLevel(linearWrap, dir, lod); break;
    case 5:  c = probeArray.Sample(linearWrap, float4(dir, probeIndex)); break;
    default:
    {
        float w, h, e;
        flowArray.GetDimensions(w, h, e);
        float2 f = flowArray.Sample(linearWrap, float3(uv, e - 1));
        c = float4(f, w / h, 1);
        break;
    }
    }
    uint cw, ch;
    envCube.GetDimensions(cw, ch);
    return c * tint + (cw == 0);
}
