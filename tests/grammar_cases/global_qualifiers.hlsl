// Storage-class and type qualifiers on globals.
static float s_counter;
static const float kScale = 2.0f;
const float kOffset = 0.5f;
uniform float4 tint;
extern float4 extTint;
uniform const float3 lightDir = float3(0, 1, 0);
groupshared float4 tile[64];
groupshared uint   counters[8][8];
precise float4 exactValue;
row_major float4x4 rowMat;
column_major float3x4 colMat;
static const row_major float2x2 kRot = { 0, 1, -1, 0 };

float f(float x)
{
    precise float y = x * kScale + kOffset;
    static uint calls = 0;
    const int local = 3;
    return y + local;
}
globallycoherent RWTexture2D<float4> coherentTarget : register(u1);
