// Methods on resource objects and resource indexing.
Texture2D<float4> tex;            Texture2DArray texArr;
TextureCube cube;                 SamplerState s;
SamplerComparisonState cmp;       Texture2DMS<float4> ms;
RWTexture2D<float4> rw;           StructuredBuffer<float4> sb;
ByteAddressBuffer bab;            RWByteAddressBuffer rwbab;
RWStructuredBuffer<uint> rwsb;    AppendStructuredBuffer<uint> app;

float4 calls(float2 uv, uint x, uint y, uint idx)
{
    float4 a = tex.Sample(s, uv) + tex.Sample(s, uv, int2(1, 0));
    a += tex.SampleLevel(s, uv, 2.0f) + tex.SampleBias(s, uv, -1) + tex.SampleGrad(s, uv, ddx(uv), ddy(uv));
    a += tex.Load(int3(x, y, 0)) + tex.Gather(s, uv) + tex.GatherRed(s, uv);
    a.x += tex.SampleCmpLevelZero(cmp, uv, 0.5f) + texArr.Sample(s, float3(uv, 1)).x;
    a += cube.Sample(s, float3(uv, 1)) + ms.Load(int2(x, y), 3);
    uint w, h, levels; tex.GetDimensions(0, w, h, levels); tex.GetDimensions(w, h);
    a += sb[idx] + sb.Load(idx + 1) + tex[uint2(x, y)] + tex.mips[1][uint2(x, y)];
    rw[uint2(x, y)] = a;
    uint4 raw = bab.Load4(idx * 16) + bab.Load(0).xxxx + uint4(bab.Load2(8), bab.Load3(4).xy);
    rwbab.Store(idx * 4, raw.x); rwbab.Store4(0, raw);
    uint old; rwbab.InterlockedAdd(0, 1u, old);
    rwsb[idx] = rwsb.IncrementCounter();
    app.Append(old);
    return a + (float)raw.w;
}
