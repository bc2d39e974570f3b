"""`shadergen translate` of writes GLSL has no single l-value for (matrix swizzles, swizzles
of image elements), integer literal suffixes and cbuffer arrays of arrays: each a small
program of our own cross-checked by running it against glslang → SPIRV-Cross's translation
of the same HLSL (floats within 1e-5, integers exactly), or a located error."""

from __future__ import annotations

from translate_checks import refusal, run_compute

from shadergen.build.translate import translate

LITERALS = """
RWStructuredBuffer<uint4> Out : register(u0);
[numthreads(4, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    int a = 5l - 7L * (int)id.x;
    uint b = 7ul + 0x10UL * id.x;
    int c = 0xffffffffl;
    Out[id.x] = uint4(a, b, c, 3000000000ul);
}
"""


def test_long_suffixes_are_32_bit_literals(tmp_path):
    """HLSL's `l` (FXC's and glslang's `long` is 32 bits): `5l` an int, `7ul` a uint;
    GLSL would read `5l` as a 64-bit literal."""
    text = run_compute(tmp_path, LITERALS).text
    assert "int a = 5 - 7 * " in text and "uint b = 7u + 0x10U * " in text
    assert "0xffffffff;" in text and "3000000000u)" in text


def test_a_64_bit_literal_is_a_located_error(tmp_path):
    line, message = refusal(tmp_path, "RWStructuredBuffer<int> O : register(u0);\n"
                             "[numthreads(1, 1, 1)]\nvoid main()\n{\n    O[0] = 5ll;\n}\n")
    assert line == 5 and "64-bit integer literal '5ll'" in message


MATRIX_WRITES = """
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
float3 bump(inout float k) { k += 1; return float3(k, 2 * k, 3 * k); }
[numthreads(4, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    float3x4 m = float3x4(In[id.x], In[id.x + 4], In[id.x + 8]);
    float2x2 ms[2] = { float2x2(1, 2, 3, 4), float2x2(5, 6, 7, 8) };
    float k = id.x;
    m._11_22_33 = bump(k);
    m._m01_m10 = float2(m._m01, m._m10) + float2(k, 10);
    m._21_12_31 = In[id.x].xyz;
    m._m20_m21_m22_m23 = In[id.x].wzyx;
    m._14_24 = 0.5;
    ms[id.x % 2]._12_21 = float2(m._11, k);
    if (k > 2)
        m._32_13 = -float2(m._32, m._13);
    Out[id.x * 5] = m[0];
    Out[id.x * 5 + 1] = m[1];
    Out[id.x * 5 + 2] = m[2];
    Out[id.x * 5 + 3] = float4(ms[0][0], ms[0][1]) + k;
    Out[id.x * 5 + 4] = float4(ms[1][0], ms[1][1]);
}
"""


def test_matrix_swizzle_writes_are_element_writes(tmp_path):
    """`m._11_22_33 = v` (and `op=`): `v` evaluated once (`bump` increments `k` once) into
    a block's temporary, one write per element; a whole row in order is GLSL's column.
    (glslang's HLSL front end reads multi-element matrix swizzles wrongly or crashes, so
    the program reads elements one by one.)"""
    text = run_compute(tmp_path, MATRIX_WRITES).text
    assert "vec3 swizzled = bump(k);" in text and "m[1][1] = swizzled.y;" in text
    assert "m[1][0] = swizzled.y;" in text and "m[2] = In[id.x].wzyx;" in text
    assert "ms[id.x % uint(2)][1][0] = swizzled.y;" in text


def test_compound_matrix_swizzle_writes_are_compound_element_writes(tmp_path):
    """`m._21_12 *= v` (DXC takes it; glslang's HLSL front end refuses a compound write
    to a matrix swizzle, so no oracle runs it): each element `op=` its component."""
    path = tmp_path / "compound.hlsl"
    path.write_text("RWStructuredBuffer<float2x2> O : register(u0);\n[numthreads(1, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n{\n    float2x2 m = 1;\n"
                    "    m._21_12 *= float2(id.x, 3);\n    O[0] = m;\n}\n")
    text = translate(path, "cs", "main", [], {}).text
    assert "vec2 swizzled = vec2(vec2(id.x, 3));" in text or "swizzled = " in text
    assert "m[1][0] *= swizzled.x;" in text and "m[0][1] *= swizzled.y;" in text


def test_a_matrix_swizzle_write_used_as_a_value_is_a_located_error(tmp_path):
    line, message = refusal(tmp_path, "RWStructuredBuffer<float2> O : register(u0);\n"
                             "[numthreads(1, 1, 1)]\nvoid main()\n{\n    float2x2 m = 0;\n"
                             "    O[0] = (m._11_22 = float2(1, 2));\n}\n")
    assert line == 6 and "a write to a matrix swizzle used as a value" in message


IMAGE_WRITES = """
StructuredBuffer<float4> In : register(t0);
RWTexture2D<float4> Image : register(u0);
RWTexture2D<float2> Line : register(u1);
RWStructuredBuffer<float> Out : register(u2);
static float calls;
float4 once() { calls += 1; return float4(1, 2, 3, 4) * calls; }
[numthreads(4, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    if (id.y != 0)
        return;  // the harness dispatches rows too: one writer per texel, no race
    calls = 0;
    Image[uint2(id.x, 0)].wzyx = once();
    Image[uint2(id.x, 1)].yxwz += In[id.x];
    uint i = id.x;
    Line[uint2(0, i++)].yx = In[id.x].xy;
    Line[uint2(0, i - 1)].yx *= 2;
    Out[id.x] = calls + i;
}
"""


def test_swizzled_image_writes_load_write_and_store_the_texel(tmp_path):
    """`t[c].wzyx = v`: the texel loaded, its components written, stored back — the
    coordinate (`i++`) and the value (`once()`) each evaluated once.  (glslang's HLSL
    front end writes only swizzles of every component.)"""
    text = run_compute(tmp_path, IMAGE_WRITES).text
    assert "texel.wzyx = once();" in text and "ivec2 coord = ivec2(uvec2(uint(0), i++));" in text
    assert "imageStore(Image, coord, vec4(texel));" in text


def test_partial_image_writes_keep_the_other_components(tmp_path):
    """`t[c].y = v`, `t[c].xz += v` (DXC takes them; glslang's HLSL front end has them
    unimplemented, so no oracle runs them): the other components are stored as loaded."""
    path = tmp_path / "partial.hlsl"
    path.write_text("RWTexture2D<float4> I : register(u0);\n[numthreads(1, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n{\n"
                    "    I[id.xy].y = 1;\n    I[id.xy].xz += float2(2, 3);\n}\n")
    text = translate(path, "cs", "main", [], {}).text
    assert "vec4 texel = imageLoad(I, coord).xyzw;" in text
    assert "texel.y = float(1);" in text and "texel.xz += vec2(float(2), float(3));" in text


def test_a_swizzled_image_write_used_as_a_value_is_a_located_error(tmp_path):
    line, message = refusal(tmp_path, "RWTexture2D<float4> I : register(u0);\n"
                             "RWStructuredBuffer<float> O : register(u1);\n"
                             "[numthreads(1, 1, 1)]\nvoid main()\n{\n"
                             "    O[0] = (I[uint2(0, 0)].x = 1);\n}\n")
    assert line == 6 and "an image store used as a value" in message


NESTED_CBUFFER_ARRAYS = """
cbuffer Constants : register(b0)
{
    float scale;
    float grid[3][2][2];
    float4 rows[2][3];
    float2x2 mats[2][2];
};
RWStructuredBuffer<float4> Out : register(u0);
float4 sum(float4 r[3]) { return r[0] + r[1] + r[2]; }
[numthreads(4, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint i = id.x % 3, j = id.x % 2;
    float g = grid[i][j][1 - j] + grid[2][1][0] * scale;
    float4 r = rows[j][i] + rows[1][2].wzyx + rows[j][i][j];
    float2x2 m = mats[j][1 - j];
    Out[id.x * 2] = float4(g, m._11, m._12 + m._21, m[1][1]) + r;
    Out[id.x * 2 + 1] = sum(rows[j]);
}
"""


def test_cbuffer_arrays_of_arrays_read_their_elements_registers(tmp_path):
    """`grid[i][j][k]` of a cbuffer `float grid[3][2][2]` reads register
    1 + 4i + 2j + k (every element starts a register); a partly indexed one is its
    sub-array, element by element."""
    text = run_compute(tmp_path, NESTED_CBUFFER_ARRAYS).text
    assert "cb_Constants[1 + 4 * int(i) + 2 * int(j) + int(uint(1) - j)].x" in text


def test_a_swizzle_write_as_an_unbraced_body_is_a_block_at_its_depth(tmp_path):
    path = tmp_path / "body.hlsl"
    path.write_text("RWStructuredBuffer<float4> O : register(u0);\n[numthreads(1, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n{\n    float2x2 m = 0;\n"
                    "    if (id.x > 2)\n        m._11_22 = float2(1, 2);\n"
                    "    O[0] = float4(m[0], m[1]);\n}\n")
    lines = translate(path, "cs", "main", [], {}).text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.strip().startswith("if ("))
    pad = lines[at][:len(lines[at]) - len(lines[at].lstrip())]
    assert lines[at + 1] == pad + "{" and lines[at + 2].startswith(pad + "    vec2 ")
