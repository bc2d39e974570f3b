// Arrays: 1-D, multi-dimensional, unsized with initializer, nested and flat {} lists.
static const float kWeights[5] = { 0.06f, 0.24f, 0.4f, 0.24f, 0.06f };
static const float2 kOffsets[] = { float2(-1, 0), float2(1, 0), { 0, -1 }, { 0, 1 } };
static const int kGrid[2][3] = { { 1, 2, 3 }, { 4, 5, 6 } };
static const int kFlat[2][2] = { 1, 2, 3, 4 };
static const float3x3 kIdentity = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
static const float4x4 kRows = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0 }, { 0, 0, 0, 1 } };

struct Tap { float2 offset; float weight; };
static const Tap kTaps[2] = { { float2(0, 0), 0.5f }, { { 1, 1 }, 0.5f, } };

float4 colors[3][2][2];

float sum()
{
    float a[4] = { 1, 2, 3, 4 }, b[2][2] = { a[0], a[1], { a[2], a[3] } };
    int n[3];
    n[0] = kGrid[1][2];
    return a[3] + b[1][0] + kTaps[1].offset.y + colors[2][1][0].w;
}
