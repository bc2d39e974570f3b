// Triangle edges as line strips, once per instance: [instance(2)] offsets each copy,
// SV_GSInstanceID picks the offset, RestartStrip ends each edge.
cbuffer Offsets : register(b0)
{
    float4 shift[2];
};

struct VertexIn
{
    float4 position : SV_Position;
    float3 color : COLOR0;
};

struct LineVertex
{
    float4 position : SV_Position;
    float3 color : COLOR0;
    nointerpolation int copy : COPY;
};

[instance(2)]
[maxvertexcount(6)]
void edges(triangle VertexIn input[3], uint instance : SV_GSInstanceID,
           inout LineStream<LineVertex> lines)
{
    for (uint i = 0; i < 3; ++i)
    {
        LineVertex a, b;
        a.position = input[i].position + shift[instance];
        a.color = input[i].color;
        a.copy = instance;
        b = a;
        b.position = input[(i + 1) % 3].position + shift[instance];
        b.color = lerp(input[i].color, input[(i + 1) % 3].color, 0.5f);
        lines.Append(a);
        lines.Append(b);
        lines.RestartStrip();
    }
}
