// prepare_depth.ps.hlsl -- window depth -> view-space z at the AO resolution, one float per
// texel (0 where no geometry is), and the view normal (PREPARE_NORMALS): what the AO kernels read when
// POSITION_SOURCE is VIEW_DEPTH, rebuilding x and y from the texel (common.hlsli
// aoPosition), so a sample is one single-channel read.  An AO texel reads the
// full-resolution texel at its block's corner, as prepare.ps.hlsl does.

#include "common.hlsli"

#ifndef PREPARE_NORMALS
#define PREPARE_NORMALS 1   // 0: the chain reads no normals (depth-only kernel and blur)
#endif

struct PrepareOutput
{
    float z : SV_Target0;           // view z, 0 off geometry
#if PREPARE_NORMALS
    float4 normal : SV_Target1;     // xyz view normal
#endif
};

PrepareOutput main(float4 screen : SV_Position, float2 uv : TEXCOORD0)
{
    PrepareOutput output;
    int2 texel = sourceTexel(int2(uv * aoSize.xy));
    float depth = depthTexture.Load(int3(texel, 0));
    output.z = depth < 1.0f ? viewDepth(depth) : 0.0f;
#if PREPARE_NORMALS
    output.normal = float4(gbufferViewNormal(texel), 0.0f);
#endif
    return output;
}
