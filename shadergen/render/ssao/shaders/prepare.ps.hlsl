// prepare.ps.hlsl -- depth -> view position (and G-buffer normal -> view normal) at
// the AO resolution.  An AO texel reads the full-resolution texel at its lower-left
// corner of its block (aoRadius.w texels wide), so positions stay exact, not averaged.

#include "common.hlsli"

Texture2D<float> depthTexture : register(t0);
Texture2D<float4> gbufferTexture : register(t1);

struct PrepareOutput
{
    float4 position : SV_Target0;   // xyz view position, w = 1 on geometry
    float4 normal : SV_Target1;     // xyz view normal
};

PrepareOutput main(float4 screen : SV_Position, float2 uv : TEXCOORD0)
{
    PrepareOutput output;
    int2 texel = min(int2(uv * aoSize.xy) * int(aoRadius.w), int2(sourceSize.xy) - 1);
    float depth = depthTexture.Load(int3(texel, 0));
    float3 worldNormal = gbufferTexture.Load(int3(texel, 0)).xyz * 2.0f - 1.0f;
    float3 n = float3(dot(worldNormal, viewX.xyz), dot(worldNormal, viewY.xyz),
                      dot(worldNormal, viewZ.xyz));
    float covered = depth < 1.0f ? 1.0f : 0.0f;
    output.position = float4(viewPosition(texel, depth), covered);
    output.normal = float4(normalize(n + float3(0.0f, 0.0f, -1e-6f)), 0.0f);
    return output;
}
