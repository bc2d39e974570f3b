// glslang: -S vert -e main -I include
// Instanced static-mesh vertex shader: the per-instance world matrix comes either from a
// second vertex stream (four float4 rows) or from a StructuredBuffer indexed by
// SV_InstanceID (USE_INSTANCE_BUFFER). Exercises column_major matrices and mul in every shape.
#include "common.hlsli"

#define USE_INSTANCE_BUFFER 1

cbuffer Camera : register(b0)
{
    column_major float4x4 view;
    column_major float4x4 proj;
    float4 fadeParams;          // x = fade start, y = 1 / fade range
};

struct InstanceData
{
    float4x4 world;
    float4   tint;
    uint     flags;
    float3   pad;
};

#if USE_INSTANCE_BUFFER
StructuredBuffer<InstanceData> instances : register(t0);
#endif

struct VSInput
{
    float3 position : POSITION;
    float3 normal   : NORMAL;
    float2 uv       : TEXCOORD0;
#if !USE_INSTANCE_BUFFER
    float4 world0   : INSTANCE_WORLD0;
    float4 world1   : INSTANCE_WORLD1;
    float4 world2   : INSTANCE_WORLD2;
    float4 world3   : INSTANCE_WORLD3;
    float4 tint     : INSTANCE_TINT;
#endif
};

struct VSOutput
{
    float4                 position : SV_Position;
    linear float3          normal   : NORMAL;
    centroid float2        uv       : TEXCOORD0;
    nointerpolation float4 tint     : COLOR0;
    noperspective float    fade     : TEXCOORD1;
};

VSOutput main(VSInput input, uint instanceId : SV_InstanceID)
{
    VSOutput o;
#if USE_INSTANCE_BUFFER
    InstanceData inst = instances[instanceId];
    float4x4 world = inst.world;
    float4 tint = (inst.flags & BIT(0)) != 0 ? inst.tint : float4(1, 1, 1, 1);
#else
    float4x4 world = float4x4(input.world0, input.world1, input.world2, input.world3);
    float4 tint = input.tint;
#endif

    // Row vector times matrix (world), then matrix times column vector (view, proj are
    // column_major and stored transposed, as an engine uploading GL-style matrices would).
    float4 worldPos = mul(float4(input.position, 1.0f), world);
    float4 viewPos  = mul(transpose(view), worldPos);
    o.position      = mul(transpose(proj), viewPos);

    // Matrix * matrix, then normalise with mul(scalar, vector).
    float3x3 normalMat = (float3x3)mul(world, transpose(view));
    float3 n = mul(input.normal, normalMat);
    o.normal = mul(rsqrt(mul(n, n)), n);            // mul(vector, vector) is a dot product

    // Single-element matrix swizzles: the first row's length (uniform
    // scale) and the diagonal's signs (mirrored instances flip u so tiling stays put).
    float uniformScale = length(float3(world._m00, world._m01, world._m02));
    float mirror = mul(world._11, mul(world._22, world._33)) < 0.0f ? -1.0f : 1.0f;
    o.uv   = input.uv * float2(mirror, 1.0f) * (uniformScale > 0.0f ? 1.0f : 0.0f);
    o.tint = tint;
    o.fade = saturate((-viewPos.z - fadeParams.x) * fadeParams.y);
    return o;
}
