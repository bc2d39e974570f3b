// Point sprites: each input point becomes a camera-facing quad (two triangles in a
// strip), with per-corner texture coordinates and the primitive id passed on.
cbuffer Camera : register(b0)
{
    float4x4 viewProjection;
    float2 halfSize;
};

struct PointIn
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
    nointerpolation uint tag : TAG;
};

struct Corner
{
    float4 position : SV_Position;
    float2 uv : TEXCOORD0;
    float shade : COLOR0;
    nointerpolation uint id : PRIMITIVE;
};

static const float2 corners[4] = { float2(-1, -1), float2(1, -1), float2(-1, 1), float2(1, 1) };

[maxvertexcount(4)]
void main(point PointIn input[1], uint primitive : SV_PrimitiveID,
          inout TriangleStream<Corner> stream)
{
    Corner corner;
    [unroll]
    for (int i = 0; i < 4; ++i)
    {
        float4 center = mul(viewProjection, input[0].position);
        corner.position = center + float4(corners[i] * halfSize, 0.0f, 0.0f);
        corner.uv = input[0].uv + corners[i] * 0.5f;
        corner.shade = dot(corner.uv, float2(0.25f, 0.75f));
        corner.id = primitive + input[0].tag;
        stream.Append(corner);
    }
    stream.RestartStrip();
}
