// HLSL intrinsics without a one-call GLSL equivalent, for the GLSL target.  The generator
// copies the sections a shader uses; each section starts with a `//@ name` line.
//@ saturate
float shadergen_saturate(float x) { return clamp(x, 0.0, 1.0); }
vec2 shadergen_saturate(vec2 x) { return clamp(x, 0.0, 1.0); }
vec3 shadergen_saturate(vec3 x) { return clamp(x, 0.0, 1.0); }
vec4 shadergen_saturate(vec4 x) { return clamp(x, 0.0, 1.0); }
//@ clip
void shadergen_clip(float x) { if (x < 0.0) discard; }
void shadergen_clip(vec2 x) { if (any(lessThan(x, vec2(0.0)))) discard; }
void shadergen_clip(vec3 x) { if (any(lessThan(x, vec3(0.0)))) discard; }
void shadergen_clip(vec4 x) { if (any(lessThan(x, vec4(0.0)))) discard; }
//@ fmod
float shadergen_fmod(float a, float b) { return a - b * trunc(a / b); }
vec2 shadergen_fmod(vec2 a, vec2 b) { return a - b * trunc(a / b); }
vec3 shadergen_fmod(vec3 a, vec3 b) { return a - b * trunc(a / b); }
vec4 shadergen_fmod(vec4 a, vec4 b) { return a - b * trunc(a / b); }
//@ sincos
void shadergen_sincos(float x, out float s, out float c) { s = sin(x); c = cos(x); }
void shadergen_sincos(vec2 x, out vec2 s, out vec2 c) { s = sin(x); c = cos(x); }
void shadergen_sincos(vec3 x, out vec3 s, out vec3 c) { s = sin(x); c = cos(x); }
void shadergen_sincos(vec4 x, out vec4 s, out vec4 c) { s = sin(x); c = cos(x); }
//@ rcp
float shadergen_rcp(float x) { return 1.0 / x; }
vec2 shadergen_rcp(vec2 x) { return 1.0 / x; }
vec3 shadergen_rcp(vec3 x) { return 1.0 / x; }
vec4 shadergen_rcp(vec4 x) { return 1.0 / x; }
//@ log10
float shadergen_log10(float x) { return log2(x) * 0.30102999566398120; }
vec2 shadergen_log10(vec2 x) { return log2(x) * 0.30102999566398120; }
vec3 shadergen_log10(vec3 x) { return log2(x) * 0.30102999566398120; }
vec4 shadergen_log10(vec4 x) { return log2(x) * 0.30102999566398120; }
//@ idot
int shadergen_idot(int a, int b) { return a * b; }
int shadergen_idot(ivec2 a, ivec2 b) { return a.x * b.x + a.y * b.y; }
int shadergen_idot(ivec3 a, ivec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
int shadergen_idot(ivec4 a, ivec4 b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
uint shadergen_idot(uint a, uint b) { return a * b; }
uint shadergen_idot(uvec2 a, uvec2 b) { return a.x * b.x + a.y * b.y; }
uint shadergen_idot(uvec3 a, uvec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
uint shadergen_idot(uvec4 a, uvec4 b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
//@ imod
int shadergen_imod(int a, int b) { int r = int(uint(abs(a)) % uint(abs(b))); return a < 0 ? -r : r; }
ivec2 shadergen_imod(ivec2 a, ivec2 b) { return ivec2(shadergen_imod(a.x, b.x), shadergen_imod(a.y, b.y)); }
ivec3 shadergen_imod(ivec3 a, ivec3 b) { return ivec3(shadergen_imod(a.xy, b.xy), shadergen_imod(a.z, b.z)); }
ivec4 shadergen_imod(ivec4 a, ivec4 b) { return ivec4(shadergen_imod(a.xy, b.xy), shadergen_imod(a.zw, b.zw)); }
//@ f32tof16
uint shadergen_f32tof16(float x) { return packHalf2x16(vec2(x, 0.0)) & 0xFFFFu; }
uvec2 shadergen_f32tof16(vec2 x) { return uvec2(shadergen_f32tof16(x.x), shadergen_f32tof16(x.y)); }
uvec3 shadergen_f32tof16(vec3 x) { return uvec3(shadergen_f32tof16(x.xy), shadergen_f32tof16(x.z)); }
uvec4 shadergen_f32tof16(vec4 x) { return uvec4(shadergen_f32tof16(x.xy), shadergen_f32tof16(x.zw)); }
//@ f16tof32
float shadergen_f16tof32(uint x) { return unpackHalf2x16(x & 0xFFFFu).x; }
vec2 shadergen_f16tof32(uvec2 x) { return vec2(shadergen_f16tof32(x.x), shadergen_f16tof32(x.y)); }
vec3 shadergen_f16tof32(uvec3 x) { return vec3(shadergen_f16tof32(x.xy), shadergen_f16tof32(x.z)); }
vec4 shadergen_f16tof32(uvec4 x) { return vec4(shadergen_f16tof32(x.xy), shadergen_f16tof32(x.zw)); }
//@ asdouble
double shadergen_asdouble(uint lo, uint hi) { return packDouble2x32(uvec2(lo, hi)); }
dvec2 shadergen_asdouble(uvec2 lo, uvec2 hi) { return dvec2(packDouble2x32(uvec2(lo.x, hi.x)), packDouble2x32(uvec2(lo.y, hi.y))); }
//@ asuint
void shadergen_asuint(double d, out uint lo, out uint hi) { uvec2 w = unpackDouble2x32(d); lo = w.x; hi = w.y; }
void shadergen_asuint(dvec2 d, out uvec2 lo, out uvec2 hi) { shadergen_asuint(d.x, lo.x, hi.x); shadergen_asuint(d.y, lo.y, hi.y); }
//@ sample_position
// Texture2DMS.GetSamplePosition: D3D's standard sample patterns (in 1/16 pixel, from the
// pixel's centre) for 2, 4, 8 and 16 samples; (0, 0) for other counts and out of range.
vec2 shadergen_sample_position(int count, int index)
{
    const ivec2 pattern[30] = ivec2[30](
        ivec2(4, 4), ivec2(-4, -4),
        ivec2(-2, -6), ivec2(6, -2), ivec2(-6, 2), ivec2(2, 6),
        ivec2(1, -3), ivec2(-1, 3), ivec2(5, 1), ivec2(-3, -5), ivec2(-5, 5), ivec2(-7, -1),
        ivec2(3, 7), ivec2(7, -7),
        ivec2(1, 1), ivec2(-1, -3), ivec2(-3, 2), ivec2(4, -1), ivec2(-5, -2), ivec2(2, 5),
        ivec2(5, 3), ivec2(3, -5), ivec2(-2, 6), ivec2(0, -7), ivec2(-4, -6), ivec2(-6, 4),
        ivec2(-8, 0), ivec2(7, -4), ivec2(6, 7), ivec2(-7, -8));
    int first = count == 2 ? 0 : count == 4 ? 2 : count == 8 ? 6 : count == 16 ? 14 : -1;
    if (first < 0 || index < 0 || index >= count)
        return vec2(0.0);
    return vec2(pattern[first + index]) / 16.0;
}
//@ isfinite
bool shadergen_isfinite(float x) { return !(isinf(x) || isnan(x)); }
bvec2 shadergen_isfinite(vec2 x) { return not(bvec2(uvec2(isinf(x)) | uvec2(isnan(x)))); }
bvec3 shadergen_isfinite(vec3 x) { return not(bvec3(uvec3(isinf(x)) | uvec3(isnan(x)))); }
bvec4 shadergen_isfinite(vec4 x) { return not(bvec4(uvec4(isinf(x)) | uvec4(isnan(x)))); }
//@ lit
vec4 shadergen_lit(float n_dot_l, float n_dot_h, float m) { return vec4(1.0, max(n_dot_l, 0.0), (n_dot_l < 0.0 || n_dot_h < 0.0) ? 0.0 : pow(n_dot_h, m), 1.0); }
//@ D3DCOLORtoUBYTE4
ivec4 shadergen_D3DCOLORtoUBYTE4(vec4 x) { return ivec4(x.zyxw * 255.001953); }
