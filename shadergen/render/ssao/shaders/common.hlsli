// common.hlsli -- what every SSAO pass shares: the constants, reading the view-space
// position and normal targets, the 4x4 rotation pattern, and the arc-cosines.
//
// Conventions (GL's, as the chain runs on OpenGL): texel (0, 0) is the bottom-left
// of the image, uv = (texel + 0.5) / size, and NDC xy = uv * 2 - 1, so view-space y
// points up the image.  View space is the engine's (left-handed, +z into the screen,
// camera at the origin); depth is GL window depth of a D3D projection: z/w = 2 d - 1.

#ifndef SSAO_COMMON_HLSLI
#define SSAO_COMMON_HLSLI

#define PI      3.14159265f
#define HALF_PI 1.57079633f

// The arc-cosine the angle method uses (ACOS_MODE):
#define ACOS_EXACT      0   // acos itself
#define ACOS_LINEAR     1   // pi (1 - x) / 2            (the article; max error 18.946 deg)
#define ACOS_QUADRATIC  2   // pi (1 - sign(x) x^2) / 2  (the article; max error 9.473 deg)
#define ACOS_POLYNOMIAL 3   // sqrt(1 - |x|) cubic, Abramowitz & Stegun 4.4.45 (< 0.004 deg)

#ifndef ACOS_MODE
#define ACOS_MODE ACOS_EXACT
#endif

// Where the AO-resolution passes read positions and normals (POSITION_SOURCE):
#define PREPARED_POSITIONS 0  // prepare.ps.hlsl's targets (positionTexture, normalTexture)
#define WINDOW_DEPTH       1  // the full-resolution depth and G-buffer themselves (the texels
                              // prepare.ps.hlsl would copy, rebuilt here): no prepare pass
#define VIEW_DEPTH         2  // prepare_depth.ps.hlsl's view z (viewDepthTexture, one float
                              // per texel) and its normals (normalTexture)
#ifndef POSITION_SOURCE
#define POSITION_SOURCE PREPARED_POSITIONS
#endif

// Full resolution / AO resolution (aoRadius.w too): a define, so dividing a texel by it
// is a shift or a multiply, not a per-pixel integer division (slow on a CPU's vectors).
#ifndef AO_SCALE
#define AO_SCALE 2
#endif

cbuffer SsaoConstants : register(b0)
{
    float4 sourceSize;   // xy: full-resolution size in pixels; zw: 1 / size
    float4 aoSize;       // xy: AO-resolution size in pixels; zw: 1 / size
    float4 projection;   // x, y: proj[0][0], proj[1][1]; z: near; w: far
    float4 aoRadius;     // x: radius (view units); y: largest radius in AO pixels;
                         // z: smallest radius in AO pixels; w: AO scale (full / AO resolution)
    float4 farDepth;     // x: depth difference where a far sample starts to be replaced;
                         // y: where it is replaced fully (and counts as far); z, w: unused
    float4 blurParams;   // x: depth tolerance of the bilateral weights (relative to depth);
                         // y: blur radius in AO pixels; z: normal power; w: unused
    float4 viewX;        // xyz: column 0 of the world -> view matrix (for G-buffer normals)
    float4 viewY;        // xyz: column 1
    float4 viewZ;        // xyz: column 2
    float4 depthToView;  // x: near q / 2, y: (q + 1) / 2 with q = far / (far - near):
                         // view z = x / (y - window depth); zw: unused
    float4 texelToView;  // xy: 2 / (size proj), zw: (1 / size - 1) / proj: a full-resolution
                         // texel's view xy / z = texel * xy + zw
};


Texture2D<float4> positionTexture : register(t0);   // prepare: view position, w = covered
Texture2D<float4> normalTexture : register(t1);     // prepare: view normal
Texture2D<float> depthTexture : register(t2);       // full resolution: GL window depth
Texture2D<float4> gbufferTexture : register(t3);    // full resolution: xyz encoded normal
Texture2D<float> viewDepthTexture : register(t5);   // prepare_depth: view z, 0 off geometry

// View-space z of GL window depth `depth` (a D3D left-handed perspective, z/w = 2 d - 1):
// one division, the rest folded into constants (chain.py), as every sample rebuilds it.
float viewDepth(float depth)
{
    return depthToView.x / (depthToView.y - depth);
}

// View-space position of the full-resolution texel `texel` at window depth `depth`.
float3 viewPosition(int2 texel, float depth)
{
    float z = viewDepth(depth);
    return float3((float2(texel) * texelToView.xy + texelToView.zw) * z, z);
}

// The full-resolution texel AO texel `texel` stands for: its block's lower-left corner.
int2 sourceTexel(int2 texel)
{
    return min(texel * AO_SCALE, int2(sourceSize.xy) - 1);
}

// View-space normal from the G-buffer's encoded world normal.
float3 gbufferViewNormal(int2 source)
{
    float3 worldNormal = gbufferTexture.Load(int3(source, 0)).xyz * 2.0f - 1.0f;
    float3 n = float3(dot(worldNormal, viewX.xyz), dot(worldNormal, viewY.xyz),
                      dot(worldNormal, viewZ.xyz));
    return normalize(n + float3(0.0f, 0.0f, -1e-6f));
}

// AO texel `texel`'s view-space position, w = 1 where geometry is (0 off-screen).  Off-screen
// texels read the clamped one and are then zeroed by a select, not a branch: on a CPU's
// vectors a branch in every sample costs as much as the read.
float4 aoPosition(int2 texel)
{
    int2 clamped = clamp(texel, int2(0, 0), int2(aoSize.xy) - 1);
#if POSITION_SOURCE == WINDOW_DEPTH
    int2 source = sourceTexel(clamped);
    float depth = depthTexture.Load(int3(source, 0));
    float4 position = float4(viewPosition(source, depth), depth < 1.0f ? 1.0f : 0.0f);
#elif POSITION_SOURCE == VIEW_DEPTH
    float z = viewDepthTexture.Load(int3(clamped, 0));
    float2 xy = float2(sourceTexel(clamped)) * texelToView.xy + texelToView.zw;
    float4 position = float4(xy * z, z, z > 0.0f ? 1.0f : 0.0f);
#else
    float4 position = positionTexture.Load(int3(clamped, 0));
#endif
    return all(clamped == texel) ? position : float4(0.0f, 0.0f, 0.0f, 0.0f);
}

// AO texel `texel`'s view-space normal (unit).
float3 aoNormal(int2 texel)
{
#if POSITION_SOURCE == WINDOW_DEPTH
    return gbufferViewNormal(sourceTexel(texel));
#else
    return normalTexture.Load(int3(texel, 0)).xyz;
#endif
}

// View-space position of AO texel `texel` at view depth `z`: the full-resolution texel
// at its block's corner (as prepare.ps.hlsl reads it), so blur and upsampling need
// only the depth the AO kernels store beside the AO.
float3 aoViewPosition(int2 texel, float z)
{
    return float3((float2(texel * AO_SCALE) * texelToView.xy + texelToView.zw) * z, z);
}

// The sampling radius in AO pixels of a point at view depth `z`: the view-space radius
// projected, clamped to [smallest, largest] AO pixels.
float radiusInPixels(float z)
{
    return clamp(aoRadius.x * projection.y * 0.5f * aoSize.y / z, aoRadius.z, aoRadius.y);
}

// The 4x4 block's rotation index, 0..15, in Bayer order (neighbours differ most).
float rotationIndex(int2 texel)
{
    int2 p = texel & 3;
    int bayer4[16] = { 0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5 };
    return float(bayer4[p.y * 4 + p.x]);
}

// acos(x) on [-1, 1] as ACOS_MODE chooses.
float acosApprox(float x)
{
    x = clamp(x, -1.0f, 1.0f);
#if ACOS_MODE == ACOS_LINEAR
    return PI * (1.0f - x) * 0.5f;
#elif ACOS_MODE == ACOS_QUADRATIC
    return PI * (1.0f - sign(x) * x * x) * 0.5f;
#elif ACOS_MODE == ACOS_POLYNOMIAL
    float a = abs(x);
    float r = sqrt(1.0f - a) * (1.5707288f + a * (-0.2121144f + a * (0.0742610f - 0.0187293f * a)));
    return x >= 0.0f ? r : PI - r;
#else
    return acos(x);
#endif
}

// GTAO's inner integral over one slice (both arcs), cosine-weighted about the projected
// normal (angle n: cosN, sinN), from the horizons' cosines `plus` and `minus`:
// cos(2h - n) = cos 2h cos n + sin 2h sin n needs no trigonometry of h.
float sliceArcs(float plus, float minus, float cosN, float sinN)
{
    float h1 = acosApprox(plus);
    float h0 = -acosApprox(minus);
    float sin1 = sqrt(saturate(1.0f - plus * plus));
    float sin0 = -sqrt(saturate(1.0f - minus * minus));
    return (cosN + 2.0f * h0 * sinN
            - ((2.0f * minus * minus - 1.0f) * cosN + 2.0f * minus * sin0 * sinN))
         + (cosN + 2.0f * h1 * sinN
            - ((2.0f * plus * plus - 1.0f) * cosN + 2.0f * plus * sin1 * sinN));
}

#endif
