// Structs whose members carry semantics and interpolation modifiers.
struct VSIn
{
    float3 position : POSITION;
    float3 normal   : NORMAL0;
    float2 uv[2]    : TEXCOORD0;
    uint   vid      : SV_VertexID;
};

struct VSOut
{
    float4                    position : SV_Position;
    nointerpolation uint      id       : BLENDINDICES;
    linear centroid float2    uv       : TEXCOORD0;
    noperspective float3      ray      : TEXCOORD1;
    sample float4             color    : COLOR0;
    float                     clip0    : SV_ClipDistance0;
};

struct Empty { };
struct Nested { VSOut inner; float w; };
