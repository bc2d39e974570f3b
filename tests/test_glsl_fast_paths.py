"""The GLSL printer's fast paths print what the general rules would: each case sits on the
edge of one (a swizzle of a cbuffer member, of a field of a cbuffer struct, of an element
of a cbuffer struct array, of a scalar), cross-checked by running shadergen's GLSL and
glslang -> SPIRV-Cross's on the same seeded resources."""

from __future__ import annotations

from translate_checks import run_compute

SWIZZLES = """
RWStructuredBuffer<float4> Out : register(u0);
struct Light { float4 color; float3 dir; float power; };
cbuffer Lights : register(b0) { Light lights[2]; Light sun; float4 tint; float k1; };

[numthreads(1, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float s = k1;
    Out[0] = float4(sun.color.rgb, s.x);
    Out[1] = float4(lights[1].dir.zyx, lights[id.x].power.x);
    Out[2] = tint.wzyx + s.xxxx + k1.xxxx;
    float4 v = tint;
    v.xy = sun.dir.yz;
    v.zw = lights[id.x + 1].color.ww;
    Out[3] = v;
}
"""


def test_swizzles_of_cbuffer_members_fields_and_scalars(tmp_path):
    glsl = run_compute(tmp_path, SWIZZLES).glsl
    assert ".xxxx" in glsl and ".wzyx" in glsl  # printed as swizzles, not rebuilt
