// fullscreen.vs.hlsl -- one triangle covering the target; uv = 0 at the bottom left
// (GL's texel order, see common.hlsli), so every pass reads texel floor(uv * size).

struct FullscreenVertex
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
};

FullscreenVertex main(uint id : SV_VertexID)
{
    FullscreenVertex output;
    float2 uv = float2((id << 1) & 2, id & 2);
    output.uv = uv;
    output.position = float4(uv * 2.0f - 1.0f, 0.0f, 1.0f);
    return output;
}
