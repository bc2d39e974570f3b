// glslang: -S vert -e main -I include -DMORPH_TARGETS=4
// Morph-target + rigid transform vertex shader: Buffer<float4> deltas, StructuredBuffer
// weights, overloaded helpers, prototypes with default arguments, out/inout params,
// typedefs and matrix/vector mul in every shape.
#include "common.hlsli"

#ifndef MORPH_TARGETS
#define MORPH_TARGETS 2
#endif

typedef float4x4 Matrix;
typedef uint     VertexId;

cbuffer Frame : register(b0)
{
    Matrix   world;
    Matrix   viewProj;
    float3x4 normalBasis;   // 3 rows x 4 columns
    uint     vertexCount;
    float    morphScale;
    float2   uvScroll;
};

Buffer<float4>          morphDeltas  : register(t0);
StructuredBuffer<float> morphWeights : register(t1);

struct VSIn
{
    float3 position : POSITION;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD0;
    VertexId vid    : SV_VertexID;
};

struct VSOut
{
    float4 position : SV_Position;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD0;
    float  weight   : TEXCOORD1;
};

// Prototypes (the defaults live on the prototype only).
float3 applyMorph(float3 base, VertexId vid, uint channel, float scale = 1.0f);
void   accumulate(inout float3 acc, float3 d, float w);

float  scaleOf(float x)  { return x; }
float  scaleOf(float2 x) { return length(x); }
float  scaleOf(float3 x) { return length(x); }
int    scaleOf(int x)    { return abs(x); }

void splitTransform(Matrix m, out float3x3 rot, out float3 trans)
{
    rot = (float3x3)m;
    trans = m[3].xyz;
}

float3 applyMorph(float3 base, VertexId vid, uint channel, float scale)
{
    float3 acc = base;
    [unroll] for (uint t = 0; t < MORPH_TARGETS; ++t)
    {
        float w = morphWeights[t];
        float4 d = morphDeltas[(t * vertexCount + vid) * 2 + channel];
        accumulate(acc, d.xyz * scale, w);
    }
    return acc;
}

void accumulate(inout float3 acc, float3 d, float w)
{
    acc += d * w;
}

VSOut main(VSIn vin)
{
    VSOut o;
    float3 p = applyMorph(vin.position, vin.vid, 0, morphScale);
    float3 n = applyMorph(vin.normal, vin.vid, 1);

    float4 wp = mul(float4(p, 1), world);
    o.position = mul(wp, viewProj);

    float3x3 rot;
    float3 trans;
    splitTransform(world, rot, trans);
    float3 nw = mul(n, rot);
    float4 nb = mul(normalBasis, float4(nw, 0)).xyzz;   // float3x4 * float4 -> float3
    o.normal = normalize(nb.xyz);

    float s = scaleOf(trans) + scaleOf(o.normal.xy) + scaleOf(2) + scaleOf(0.5f);
    o.uv = vin.uv + uvScroll * s;
    o.weight = dot(float2(morphWeights[0], morphWeights[1]), 1);
    return o;
}
