// prepare_depth.ps.hlsl -- window depth -> view-space z at the AO resolution, one float per
// texel (0 where no geometry is), and the view normal: what the AO kernels read when
// POSITION_SOURCE is VIEW_DEPTH, rebuilding x and y from the texel (common.hlsli
// aoPosition), so a sample is one single-channel read.  An AO texel reads the
// full-resolution texel at its block's corner, as prepare.ps.hlsl does.

#include "common.hlsli"

struct PrepareOutput
{
    float z : SV_Target0;           // view z, 0 off geometry
    float4 normal : SV_Target1;     // xyz view normal
};

PrepareOutput main(float4 screen : SV_Position, float2 uv : TEXCOORD0)
{
    PrepareOutput output;
    int2 texel = sourceTexel(int2(uv * aoSize.xy));
    float depth = depthTexture.Load(int3(texel, 0));
    output.z = depth < 1.0f ? viewDepth(depth) : 0.0f;
    output.normal = float4(gbufferViewNormal(texel), 0.0f);
    return output;
}
