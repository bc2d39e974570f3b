// A luminance histogram: per-group bins in groupshared memory, merged into a byte-address
// buffer with atomics; the group's maximum into an integer image.
Texture2D<float4> Image : register(t0);
RWByteAddressBuffer Histogram : register(u0);
RWTexture2D<uint> GroupMax : register(u1);

groupshared uint bins[16];
groupshared uint peak;

uint bin_of(float3 rgb)
{
    float luminance = dot(rgb, float3(0.2126f, 0.7152f, 0.0722f));
    return min((uint)(saturate(luminance) * 16.0f), 15u);
}

[numthreads(4, 4, 1)]
void histogram(uint3 id : SV_DispatchThreadID, uint gi : SV_GroupIndex, uint3 group : SV_GroupID)
{
    if (gi < 16)
        bins[gi] = 0;
    if (gi == 0)
        peak = 0;
    GroupMemoryBarrierWithGroupSync();
    uint b = bin_of(Image.Load(int3(id.xy, 0)).rgb);
    InterlockedAdd(bins[b], 1);
    InterlockedMax(peak, b);
    GroupMemoryBarrierWithGroupSync();
    if (gi < 16)
    {
        uint before;
        Histogram.InterlockedAdd(gi * 4, bins[gi], before);
    }
    if (gi == 0)
        GroupMax[group.xy] = peak;
}
