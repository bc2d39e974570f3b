// Depth- and normal-aware upsampling of the traced light to full resolution: the four
// trace texels around the pixel, bilinear weights times the similarity of their view
// depth to the pixel's (relative difference, tolerance `tolerance`) and of their normal
// (weight (n.n' - c) / (1 - c) above the cosine c, 0 below: across a crease, where depth
// is continuous, the floor must not take the wall's light); a pixel none of them
// resembles takes the most similar one.
cbuffer UpsampleConstants : register(b0)
{
    float4 sizeInfo;   // x full width, y full height, z trace width, w trace height
    float4 depthInfo;  // x near, y far, z resolution divisor, w depth tolerance
    float4 normalInfo; // x the normals' cosine below which a texel is not used
};

Texture2D<float> depthTex : register(t0);
Texture2D<float4> gbufferTex : register(t1);
Texture2D<float4> traced : register(t2);
RWTexture2D<float4> upsampled : register(u0);

float viewDepth(float window)
{
    float q = depthInfo.y / (depthInfo.y - depthInfo.x);
    return depthInfo.x * q / max(q - (2.0f * window - 1.0f), 1e-6f);
}

float3 normalAt(int2 pixel)
{
    float3 n = gbufferTex.Load(int3(pixel, 0)).xyz * 2.0f - 1.0f;
    return n / max(length(n), 1e-6f);
}

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    if (id.x >= (uint)sizeInfo.x || id.y >= (uint)sizeInfo.y)
        return;
    float window = depthTex.Load(int3(id.xy, 0));
    if (window >= 1.0f)
    {
        upsampled[id.xy] = float4(0.0f, 0.0f, 0.0f, 1.0f);
        return;
    }
    float scale = depthInfo.z;
    float z = viewDepth(window);
    float3 normal = normalAt(int2(id.xy));
    float2 at = float2(id.xy) / scale;
    int2 corner = int2(floor(at));
    float2 f = at - float2(corner);
    float4 sum = float4(0.0f, 0.0f, 0.0f, 0.0f);
    float total = 0.0f;
    float4 nearest = float4(0.0f, 0.0f, 0.0f, 1.0f);
    float closest = 1e30f;
    float crease = normalInfo.x;
    for (int i = 0; i < 4; ++i)
    {
        int2 offset = int2(i & 1, i >> 1);
        int2 texel = min(corner + offset, int2(sizeInfo.zw) - 1);
        int2 pixel = min(texel * int(scale), int2(sizeInfo.xy) - 1);
        float other = depthTex.Load(int3(pixel, 0));
        float difference = abs(viewDepth(other) - z) / z;
        float facing = dot(normal, normalAt(pixel));
        float4 value = traced.Load(int3(texel, 0));
        float unlike = difference / depthInfo.w + (1.0f - facing) / max(1.0f - crease, 1e-3f);
        if (other < 1.0f && unlike < closest)
        {
            closest = unlike;
            nearest = value;
        }
        float bilinear = (offset.x == 1 ? f.x : 1.0f - f.x) * (offset.y == 1 ? f.y : 1.0f - f.y);
        float weight = other < 1.0f ? bilinear / (1.0f + difference / depthInfo.w) : 0.0f;
        weight *= saturate((facing - crease) / max(1.0f - crease, 1e-3f));
        weight = difference < 4.0f * depthInfo.w ? weight : 0.0f;
        sum += value * weight;
        total += weight;
    }
    upsampled[id.xy] = total > 1e-4f ? sum / total : nearest;
}
