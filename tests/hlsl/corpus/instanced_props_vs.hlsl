// glslang: -S vert -e main
// Instanced props fed from a tbuffer: per-instance structs nested in structs, struct
// assignment and (Struct)0, an array whose size is a static const, passed to a function
// that takes a fixed-size array parameter, and LOD selection through a ternary chain.

static const uint LOD_COUNT = 3;

struct Transform
{
    float4x4 world;
    float4   rotation;      // quaternion
};

struct Instance
{
    Transform xf;
    float4    color;
    uint      flags;
    float3    pad;
};

tbuffer InstanceData : register(t0)
{
    Instance instances[256];
};

cbuffer Camera : register(b0)
{
    float4x4 viewProj;
    float3   cameraPos;
    float    lodBias;
    float    lodDistances[LOD_COUNT];
};

struct VSOut
{
    float4 position : SV_Position;
    float4 color    : COLOR0;
    nointerpolation uint lod : TEXCOORD0;
};

float3 rotate(float4 q, float3 v)
{
    float3 t = 2 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

uint pickLod(float dist, float thresholds[3])
{
    uint lod = 0;
    [unroll] for (uint i = 0; i < 3; i++)
        lod += dist > thresholds[i];
    return lod;
}

VSOut main(float3 position : POSITION, float3 normal : NORMAL, uint iid : SV_InstanceID)
{
    VSOut o = (VSOut)0;
    Instance inst = instances[iid];
    Transform xf = inst.xf;

    float3 local = rotate(xf.rotation, position);
    float4 wp = mul(float4(local, 1), xf.world);
    o.position = mul(wp, viewProj);

    float scaled[LOD_COUNT];
    [unroll] for (uint k = 0; k < LOD_COUNT; k++)
        scaled[k] = lodDistances[k] * lodBias;
    o.lod = pickLod(distance(wp.xyz, cameraPos), scaled);

    bool selected = (inst.flags & 1u) != 0;
    bool faded = inst.flags & 2u;
    o.color = selected ? float4(1, 0.5f, 0, 1) : inst.color;
    o.color.a *= faded ? 0.5f : 1;
    o.color.rgb *= saturate(dot(rotate(xf.rotation, normal), float3(0, 1, 0))) * 0.5f + 0.5f;
    return o;
}
