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


STRUCT_ORDERS = """
RWStructuredBuffer<float4> Out : register(u0);
struct Frame { float2x3 m; float k; float2 uv; };
cbuffer Frames : register(b0) { row_major Frame rows; Frame cols; Frame both[2]; float4 tail; };

[numthreads(1, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    Out[0] = float4(rows.m[1], rows.k);
    Out[1] = float4(cols.m[1], cols.k);
    Frame a = rows;
    Frame b = cols;
    Out[2] = float4(a.m[0] + b.m[0], a.uv.x + b.uv.y);
    Out[3] = float4(both[id.x + 1].m[0], both[1].k) + tail;
    Out[4] = float4(rows.uv, cols.uv);
}
"""


def test_cbuffer_struct_fields_packed_per_matrix_order(tmp_path):
    """One struct type in a cbuffer both row_major and column_major: each read of a field
    (or of the whole struct) takes the offsets of its own order (the printer packs each
    struct once per order)."""
    glsl = run_compute(tmp_path, STRUCT_ORDERS).glsl
    assert "transpose(" in glsl  # the column_major copy's matrix, read from its columns


RESOURCE_STORES = """
RWTexture2D<float4> Img : register(u0);
RWTexture2D<float4> Acc : register(u1);
RWStructuredBuffer<float4> Out : register(u2);

void put(RWStructuredBuffer<float4> o, uint i, float4 v) { o[i] = v; }

// The harness dispatches a 16x16 grid: each invocation writes elements of its own only
// (a read-modify-write of one texel from every invocation would race).
[numthreads(1, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint at = (id.y * 16 + id.x) * 2;
    float4 t = float4(1, 2, 3, 4);
    float4 u = t;
    u.yx = t.zw;
    Img[id.xy] = u;
    Acc[id.xy] += t;
    put(Out, at, t * 2);
    Out[at + 1] = Acc[id.xy];
}
"""


def test_image_and_buffer_stores_beside_plain_assignments(tmp_path):
    """Assignments skip the image and buffer store tests only in programs without images
    or buffers: here stores to image elements (one compound) and through a buffer
    parameter sit beside plain assignments (a swizzle of an image element, which
    glslang does not compile, in test_translate_component_writes)."""
    glsl = run_compute(tmp_path, RESOURCE_STORES).glsl
    assert glsl.count("imageStore(") == 2 and "u.yx = t.zw;" in glsl
