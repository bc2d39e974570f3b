// glslang: -S comp -e main -I include
// Luminance histogram for auto-exposure: 256 log-luminance bins, accumulated per group in
// groupshared memory with InterlockedAdd, then merged into a RWByteAddressBuffer with its
// InterlockedAdd method. The first group also clears a debug counter with InterlockedExchange.
#include "common.hlsli"

#define NUM_BINS   256
#define GROUP_SIZE 16

cbuffer HistogramParams : register(b0)
{
    uint2 inputSize;
    float minLogLum;
    float invLogLumRange;    // 1 / (maxLogLum - minLogLum)
};

Texture2D<float4>   hdrInput  : register(t0);
RWByteAddressBuffer histogram : register(u0);   // NUM_BINS uints, then a debug counter and flags

groupshared uint localBins[NUM_BINS];

uint binFromColor(float3 c)
{
    float lum = luminance(c);
    if (lum < EPSILON)
        return 0;                                   // bin 0 holds the black pixels
    float t = saturate((log2(lum) - minLogLum) * invLogLumRange);
    return (uint)(t * 254.0f + 1.0f);
}

[numthreads(GROUP_SIZE, GROUP_SIZE, 1)]
void main(uint groupIndex : SV_GroupIndex, uint3 dtid : SV_DispatchThreadID, uint3 gid : SV_GroupID)
{
    localBins[groupIndex] = 0;
    GroupMemoryBarrierWithGroupSync();

    if (dtid.x < inputSize.x && dtid.y < inputSize.y)
    {
        float3 c = hdrInput.Load(int3(dtid.xy, 0)).rgb;
        uint bin = binFromColor(c);
        InterlockedAdd(localBins[bin], 1u);
    }
    GroupMemoryBarrierWithGroupSync();

    uint count = localBins[groupIndex];
    if (count != 0)
        histogram.InterlockedAdd(groupIndex * 4, count);

    if (all(gid.xy == 0) && groupIndex == 0)
    {
        uint previous;
        histogram.InterlockedExchange(NUM_BINS * 4, 0u, previous);
        uint bits = histogram.Load(NUM_BINS * 4 + 4);
        histogram.Store(NUM_BINS * 4 + 4, bits | BIT(0));
    }
}
