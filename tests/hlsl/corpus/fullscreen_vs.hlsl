// glslang: -S vert -e main
// Full-screen triangle from SV_VertexID with no vertex buffer: the classic
// ((id << 1) & 2, id & 2) trick, plus a view ray for reconstructing world positions.

cbuffer FrameConstants : register(b0)
{
    float4x4 invViewProj;
    float4   viewportScaleBias;   // xy = scale, zw = bias (for sub-rect passes)
    float3   cameraPos;
    uint     frameIndex;
    float2   jitterScale;         // 2 / render target size, or 0 when TAA is off
};

struct VSOutput
{
    float4               position : SV_Position;
    noperspective float2 uv       : TEXCOORD0;
    noperspective float3 viewRay  : TEXCOORD1;
    nointerpolation uint frame    : TEXCOORD2;
};

static const float2 kJitter[8] =
{
    float2( 0.0625f, -0.1875f), float2(-0.0625f,  0.1875f),
    float2( 0.3125f,  0.0625f), float2(-0.1875f, -0.3125f),
    float2(-0.3125f,  0.3125f), float2(-0.4375f, -0.0625f),
    float2( 0.1875f,  0.4375f), float2( 0.4375f, -0.4375f),
};

float2 triangleUV(uint id)
{
    // id 0 -> (0,0), 1 -> (2,0), 2 -> (0,2)
    return float2((id << 1) & 2, id & 2);
}

VSOutput main(uint id : SV_VertexID)
{
    VSOutput o;
    float2 uv = triangleUV(id);
    o.uv = uv * viewportScaleBias.xy + viewportScaleBias.zw;

    float2 ndc = uv * float2(2.0f, -2.0f) + float2(-1.0f, 1.0f);
    ndc += kJitter[frameIndex % 8u] * jitterScale;   // TAA sub-pixel jitter
    o.position = float4(ndc, 0.0f, 1.0f);

    float4 farPoint = mul(float4(ndc, 1.0f, 1.0f), invViewProj);
    o.viewRay = farPoint.xyz / farPoint.w - cameraPos;
    o.frame = frameIndex ^ (frameIndex >> 3);
    return o;
}
