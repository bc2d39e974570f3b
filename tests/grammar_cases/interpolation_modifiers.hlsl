// Interpolation modifiers on struct members and on entry-point parameters, alone and
// combined (linear centroid, noperspective sample, ...).
struct PSIn
{
    float4                      pos   : SV_Position;
    linear float3               n     : NORMAL;
    centroid float2             uv    : TEXCOORD0;
    linear centroid float2      uv1   : TEXCOORD1;
    nointerpolation uint        id    : TEXCOORD2;
    noperspective float2        sp    : TEXCOORD3;
    noperspective centroid float2 spc : TEXCOORD4;
    sample float4               col   : COLOR0;
    linear noperspective sample float w : TEXCOORD5;
};

float4 main(PSIn i, nointerpolation uint prim : PRIMID, centroid float4 extra : TEXCOORD6,
            noperspective float depth : TEXCOORD7) : SV_Target
{
    return i.col * extra + float4(i.uv, i.sp) + (float)(i.id + prim) + depth + i.w;
}
