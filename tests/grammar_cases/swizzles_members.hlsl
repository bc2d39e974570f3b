// Vector swizzles (xyzw and rgba sets, repeats, write masks), matrix swizzles (_mRC and
// _RC forms, multi-element), scalar swizzle, and chained member/index access.
struct Leaf { float4 c; };
struct Node { Leaf b[4]; float3x3 m; };
struct Root { Node a; };

float4 swizzles(Root r, float4 v, float4x4 m, float s)
{
    float3 p = v.xyz;
    float4 q = v.rgba + v.wzyx + v.xxyy + v.bgra;
    float2 t = v.ww;
    p.xz = v.yw;                 // write mask
    q.w = p.y;
    q.ar = t;
    float2 d0 = m._m00_m11;      // zero-based matrix swizzle
    float2 d1 = m._11_22;        // one-based matrix swizzle
    m._m03_m13_m23 = p;          // matrix write mask
    float e = m._44 + m[3][3] + m[2].z;
    float2 chain = r.a.b[2].c.xy;
    r.a.b[1].c.zw = chain.yx;
    float3 row = r.a.m[1].zyx;
    float4 sp = s.xxxx + 1.0f.xxxx;   // scalar swizzle
    return q + float4(d0, d1) + e + float4(row, sp.x) + chain.xyxy;
}
