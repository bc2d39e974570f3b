// shadergen engine include: the names every surface shader may use (DESIGN §1).
//
// Generated shaders copy from this file only what their live code reads; nothing
// here is meant to be #included by hand.  Matrices follow the seed's convention:
// row vectors on the left, `mul(float4(p, 1), worldViewProj)`; normals go through
// `mul(worldInv, float4(n, 0))`.
//
// Registers are fixed so that an engine binds the same slot in every variant:
// b0 PerFrame, b1 PerObject, b2 the surface's ShaderConstant block, b3 Skinning;
// s0-s4 the engine samplers below.  The surface's own textures start at t0.
// Resources that only some passes offer (the light buffer, the forward pass's
// lights, ...) are declared by each pass in its folder (`resources.hlsli` beside
// `pass.toml`) in the registers reserved for passes: b4-b7, t64-t127, s12-s15, u4-u7.

cbuffer PerFrame : register(b0)
{
    float4x4 view;
    float4x4 proj;
    float4x4 viewProj;
    float4x4 viewProjInv;   // clip space -> world space (reconstructs positions from depth)
    float3   cameraPos;
    float    time;
    float2   renderTargetSizeInv;
};

cbuffer PerObject : register(b1)
{
    float4x4 world;
    float4x4 worldInv;
    float4x4 worldViewProj;
};

// Bone palette of the skinned mesh type: object space -> skinned object space.
cbuffer Skinning : register(b3)
{
    float4x4 bonePalette[64];
};

// Engine samplers. HLSL source cannot state a sampler's state, so each one's filter,
// address mode and comparison are listed in shadergen/codegen/sampler_states.py and in
// every variant's reflection (`samplers[].state`); an engine creates them from there.
SamplerState samplerLinear      : register(s0);  // linear, wrap
SamplerState samplerPoint       : register(s1);  // point, wrap
SamplerState samplerLinearClamp : register(s2);  // linear, clamp to edge
SamplerState samplerPointClamp  : register(s3);  // point, clamp to edge
SamplerComparisonState samplerShadow : register(s4);  // linear, clamp, compares <= (depth maps)

// G-buffer encoding of the light pre-pass geometry pass: view-independent normal in
// [0, 1]^3 and glossiness (the seed's 0..255 slider range) in [0, 1].
float4 normalToGBuffer(float3 normal, float glossiness)
{
    return float4(normalize(normal) * 0.5f + 0.5f, saturate(glossiness / 255.0f));
}

// Derived inputs (README "Derived inputs"): the frames call these for the SUF_FUNC_INPUT
// and LIGHT_FUNC_INPUT fields a surface reads but vtxFunc does not write.  Positions
// come from vtxFunc's own clip-space result, so they are the rasterized points whatever
// vtxFunc does; world points are affine over a triangle, so interpolating them is exact.
float3 shadergenClipToWorld(float4 clip)
{
    float4 world = mul(clip, viewProjInv);
    return world.xyz / world.w;
}

// Unity's screenPos: xy / w is the pixel's place in the render target, (0, 0) at the
// upper left and (1, 1) at the lower right; z and w are the clip-space z and w.
float4 shadergenScreenPosition(float4 clip)
{
    return float4((clip.x + clip.w) * 0.5f, (clip.w - clip.y) * 0.5f, clip.z, clip.w);
}

// An object-space normal to world space (the vertex frame's `worldNormal` interpolant).
float3 shadergenWorldNormal(float3 normal)
{
    return normalize(mul(worldInv, float4(normal, 0.0f)).xyz);
}

// World space, normalized, from the surface towards the camera.
float3 shadergenViewDirection(float3 worldPos)
{
    return normalize(cameraPos - worldPos);
}

// The view ray reflected about the interpolated world normal.
float3 shadergenReflection(float3 worldPos, float3 worldNormal)
{
    return reflect(-shadergenViewDirection(worldPos), normalize(worldNormal));
}
