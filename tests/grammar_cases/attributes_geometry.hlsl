// Geometry-shader attribute and parameter forms (SM5): [maxvertexcount], a primitive-type
// qualifier on the input array, an inout stream object, [instance]. Kept apart from
// attributes.hlsl because surface shaders have no geometry stage.
struct GSOut { float4 pos : SV_Position; uint slice : SV_RenderTargetArrayIndex; };

[instance(2)]
[maxvertexcount(3)]
void main(triangle float4 v[3] : SV_Position, uint inst : SV_GSInstanceID, inout TriangleStream<GSOut> stream)
{
    [unroll] for (int i = 0; i < 3; ++i)
    {
        GSOut o;
        o.pos = v[i];
        o.slice = inst;
        stream.Append(o);
    }
    stream.RestartStrip();
}
