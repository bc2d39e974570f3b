// A blur in compute: a groupshared cache, a barrier, weights from a structured buffer,
// a bilinear tap, an image store and an atomic counter.
cbuffer Params : register(b0)
{
    float2 invSize;
    int radius;
    float weight;
};

Texture2D<float4> Source : register(t0);
SamplerState linearClamp : register(s0);
RWTexture2D<float4> Result : register(u0);
RWStructuredBuffer<uint> Counter : register(u1);
StructuredBuffer<float> Weights : register(t1);

groupshared float4 cache[64];

float4 fetch(int2 p)
{
    return Source.Load(int3(p, 0));
}

float4 unused(float4 x)
{
    return x * 2.0f;
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID, uint3 gtid : SV_GroupThreadID, uint gi : SV_GroupIndex)
{
    cache[gi] = fetch(int2(id.xy));
    GroupMemoryBarrierWithGroupSync();
    float4 sum = 0;
    for (int i = -radius; i <= radius; ++i)
        sum += cache[(gi + 64 + i) % 64] * Weights[abs(i)];
    float2 uv = (float2(id.xy) + 0.5f) * invSize;
    sum += Source.SampleLevel(linearClamp, uv, 0) * weight;
    Result[id.xy] = sum;
    InterlockedAdd(Counter[0], 1u);
}
