// Constructors of vectors/matrices (with mixed-size arguments), C-style casts to scalar,
// vector, matrix and struct types, and the (Struct)0 zero idiom.
struct MyStruct { float3 p; int n; };
typedef float4 Color;

float4 make(float f, float2 uv, float4x4 m, int i)
{
    float4 a = float4(uv, 0, 1);
    float4 b = float4(1.0f, uv.x, float2(2, 3).y, f);
    float3 c = float3(a.xy, b.z) + float3(f, f, f) + (float3)f;
    float3x3 r = float3x3(c, c.yzx, c.zxy);
    float2x2 q = float2x2(1, 0, 0, 1);
    float3x3 t = (float3x3)m;
    float4x4 n = (float4x4)m;
    int k = (int)f + int(f) + (int)(f * 2.0f);
    uint u = (uint)i;
    bool2 bb = (bool2)uv;
    MyStruct s = (MyStruct)0;
    s.p = (float3)(k + u);
    Color col = Color(c, 1);
    half h = (half)f;
    double d = (double)f;
    return a + b + float4(mul(c, r), q._11) + t._11 + n[0] + col + (float)s.n + h + (float)d + bb.x;
}
