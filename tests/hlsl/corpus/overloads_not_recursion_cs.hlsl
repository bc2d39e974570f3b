// glslang: -S comp -e main
// An overload calling another overload of the same name is no recursion: the call
// graph is between overloads.  Also integer-literal swizzles (`2.xx`, as fxc reads them).
RWStructuredBuffer<float4> results : register(u0);
StructuredBuffer<float4> inputs : register(t0);

float Max4(float a, float b, float c, float d)
{
    return max(max(a, b), max(c, d));
}

float Max4(float4 v)
{
    return Max4(v.x, v.y, v.z, v.w);
}

float2 Max4(float4 a, float4 b)
{
    return float2(Max4(a), Max4(b));
}

[numthreads(64, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float4 a = inputs[id.x];
    float4 b = inputs[id.x + 1];
    float2 m = Max4(a, b);
    float2 two = 2.xx;
    results[id.x] = float4(m * two, Max4(a * b), 0);
}
