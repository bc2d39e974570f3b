// Parameter qualifiers, semantics on parameters and returns, default values, prototypes.
float helper(float x, float scale = 1.0f, float bias = 0.0f);

float helper(float x, float scale, float bias) { return x * scale + bias; }

void split(in float4 v, out float3 xyz, out float w, inout uint count)
{
    xyz = v.xyz;
    w = v.w;
    count++;
}

float accumulate(uniform float k, const float x, in const float y = 2) { return k * x + y; }

void noParams(void) { }
float4 main(float4 pos : SV_Position, in float2 uv : TEXCOORD0, uint id : SV_PrimitiveID,
            out float depth : SV_Depth) : SV_Target0
{
    float3 xyz; float w; uint n = 0;
    split(pos, xyz, w, n);
    depth = helper(w) + helper(w, 2.0f) + helper(w, 2.0f, 1.0f);
    return float4(xyz, accumulate(1.0f, uv.x));
}
