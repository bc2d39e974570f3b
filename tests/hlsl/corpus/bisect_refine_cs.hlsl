// glslang: -S comp -e main
// Height-field intersection refinement: a do/while loop whose body always returns
// (a "run once" block idiom), so the function returns on every path; plus a
// bisection loop with break/continue and uint vector division/modulo for tiling.
#define TILE 8u
#define ITERATIONS 12

Texture2D<float>           heightMap  : register(t0);
RWTexture2D<float4>        outResult  : register(u0);
SamplerState               clampLinear : register(s0);

cbuffer RefineParams : register(b0)
{
    uint2  outputSize;
    float  heightScale;
    float  tolerance;
    float3 rayDir;
    float  pad0;
};

float heightAt(float2 uv)
{
    return heightMap.SampleLevel(clampLinear, uv, 0.0f) * heightScale;
}

float refine(float2 uv, float t0, float t1)
{
    do
    {
        float lo = t0;
        float hi = t1;
        for (int i = 0; i < ITERATIONS; ++i)
        {
            float mid = 0.5f * (lo + hi);
            float2 p = uv + rayDir.xy * mid;
            float h = heightAt(p);
            float rayHeight = heightScale - rayDir.z * mid;
            if (abs(rayHeight - h) < tolerance)
            {
                lo = mid;
                hi = mid;
                break;
            }
            if (rayHeight > h)
            {
                lo = mid;
                continue;
            }
            hi = mid;
        }
        return 0.5f * (lo + hi);
    } while (false);
}

[numthreads(TILE, TILE, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    if (any(id.xy >= outputSize))
    {
        return;
    }
    uint2 tile = id.xy / TILE;
    uint2 inTile = id.xy % uint2(TILE, TILE);
    float2 uv = (float2(id.xy) + 0.5f) / float2(outputSize);
    float t = refine(uv, 0.0f, 1.0f);
    float checker = ((tile.x + tile.y) % 2u) == 0u ? 1.0f : 0.8f;
    float edge = (inTile.x == 0u || inTile.y == 0u) ? 0.5f : 1.0f;
    outResult[id.xy] = float4(t, heightAt(uv + rayDir.xy * t), checker * edge, 1.0f);
}
