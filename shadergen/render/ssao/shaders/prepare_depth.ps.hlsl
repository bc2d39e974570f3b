// prepare_depth.ps.hlsl -- window depth -> view-space z at the AO resolution, one float per
// texel (0 where no geometry is): what the AO kernels read per sample when POSITION_SOURCE
// is VIEW_DEPTH, rebuilding x and y from the texel (common.hlsli aoPosition).  An AO texel
// reads the full-resolution texel at its block's corner, as prepare.ps.hlsl does.

#include "common.hlsli"

float main(float4 screen : SV_Position, float2 uv : TEXCOORD0) : SV_Target0
{
    float depth = depthTexture.Load(int3(sourceTexel(int2(uv * aoSize.xy)), 0));
    return depth < 1.0f ? viewDepth(depth) : 0.0f;
}
