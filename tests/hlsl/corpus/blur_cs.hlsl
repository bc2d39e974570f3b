// glslang: -S comp -e main -DBLUR_RADIUS=4
// Separable Gaussian blur, one direction per dispatch: an 8x8 tile plus an apron is
// loaded into groupshared memory, GroupMemoryBarrierWithGroupSync, then each thread
// filters from shared memory and writes a RWTexture2D<float4>.

#ifndef BLUR_RADIUS
#define BLUR_RADIUS 3
#endif
#define TILE 8
#define CACHE_SIZE (TILE + 2 * BLUR_RADIUS)

cbuffer BlurParams : register(b0)
{
    int2   direction;      // (1,0) horizontal or (0,1) vertical
    uint2  imageSize;
    float  sigma;
};

Texture2D<float4>   source      : register(t0);
RWTexture2D<float4> destination : register(u0);

groupshared float4 cache[CACHE_SIZE][TILE];

float gaussian(float x, float s)
{
    return exp(-(x * x) / (2.0f * s * s));
}

int2 clampToImage(int2 p)
{
    return clamp(p, int2(0, 0), int2(imageSize) - 1);
}

[numthreads(8, 8, 1)]
void main(uint3 dtid : SV_DispatchThreadID, uint3 gtid : SV_GroupThreadID, uint3 gid : SV_GroupID)
{
    // The tile is square, so its origin is the same for both directions; inside it,
    // gtid.x runs along the blur and gtid.y across it.
    int2 tileOrigin = int2(gid.xy) * TILE;
    int2 along = direction;
    int2 across = int2(direction.y, direction.x);

    // Each thread loads one or two texels of the (TILE + apron) x TILE strip.
    for (int i = (int)gtid.x; i < CACHE_SIZE; i += TILE)
    {
        int2 p = tileOrigin + along * (i - BLUR_RADIUS) + across * (int)gtid.y;
        cache[i][gtid.y] = source.Load(int3(clampToImage(p), 0));
    }
    GroupMemoryBarrierWithGroupSync();

    float4 sum = 0.0f;
    float weightSum = 0.0f;
    [unroll]
    for (int k = -BLUR_RADIUS, j = 0; k <= BLUR_RADIUS; ++k, ++j)
    {
        float w = gaussian((float)k, sigma);
        sum += cache[gtid.x + j][gtid.y] * w;
        weightSum += w;
    }

    int2 outPos = tileOrigin + along * (int)gtid.x + across * (int)gtid.y;
    if (all(outPos < int2(imageSize)))
        destination[outPos] = sum / weightSum;
}
