// prepare.ps.hlsl -- depth -> view position (and G-buffer normal -> view normal) at
// the AO resolution.  An AO texel reads the full-resolution texel at its lower-left
// corner of its block (AO_SCALE texels wide), so positions stay exact, not averaged.

#include "common.hlsli"

struct PrepareOutput
{
    float4 position : SV_Target0;   // xyz view position, w = 1 on geometry
    float4 normal : SV_Target1;     // xyz view normal
};

PrepareOutput main(float4 screen : SV_Position, float2 uv : TEXCOORD0)
{
    PrepareOutput output;
    int2 texel = sourceTexel(int2(uv * aoSize.xy));
    float depth = depthTexture.Load(int3(texel, 0));
    float covered = depth < 1.0f ? 1.0f : 0.0f;
    output.position = float4(viewPosition(texel, depth), covered);
    output.normal = float4(gbufferViewNormal(texel), 0.0f);
    return output;
}
