"""`shadergen translate` coverage of constructs public shaders use: each a small program
of our own whose GLSL glslang compiles and, where it runs, runs like glslang →
SPIRV-Cross's translation of the same HLSL (floats within 1e-5, integers exactly)."""

from __future__ import annotations

import pytest

from shadergen.build.translate import translate
from shadergen.render.crosscheck import crosscheck_compute
from shadergen.util.diagnostics import CompileError

TOLERANCE = 1e-5


def _assert_equal(rows) -> None:
    assert rows, "the program wrote nothing"
    for row in rows:
        assert row.kind in ("float", "integer"), row
        assert row.max_difference <= (TOLERANCE if row.kind == "float" else 0), row


def _run(tmp_path, source: str, entry: str = "main"):
    path = tmp_path / "rule.hlsl"
    path.write_text(source)
    rows, _ = crosscheck_compute(path, entry)
    _assert_equal(rows)
    return translate(path, "cs", entry, [], {}).text


ARRAY_TYPEDEFS = """
struct P { float4 pos : SV_Position; float2 uv : TEXCOORD0; };
typedef P grid_t[2][3];
typedef float row_t[4];
typedef row_t rows_t[2];
StructuredBuffer<float4> In : register(t0);
RWStructuredBuffer<float4> Out : register(u0);
float sum(row_t r) { return r[0] + r[1] + r[2] + r[3]; }
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    grid_t g;
    rows_t rs = { { 1, 2, 3, 4 }, { 5, 6, 7, 8 } };
    for (int x = 0; x < 2; ++x)
        for (int y = 0; y < 3; ++y)
        {
            g[x][y].pos = In[id.x] * (x + y);
            g[x][y].uv = float2(x, y);
        }
    row_t r = rs[id.x % 2];
    Out[id.x] = g[1][2].pos + g[0][1].uv.xyxy + sum(r) + rs[1][id.x % 4];
}
"""


def test_array_typedefs_spell_their_dimensions_after_the_name(tmp_path):
    text = _run(tmp_path, ARRAY_TYPEDEFS)
    assert "P g[2][3];" in text and "float sum(float r[4])" in text
    assert "float rs[2][4] = float[2][4](float[4](1, 2, 3, 4)" in text


def _refusal(tmp_path, source: str, stage: str = "cs", entry: str = "main") -> tuple[int, str]:
    """The line and message of the error translating `source` gives."""
    path = tmp_path / "bad.hlsl"
    path.write_text(source)
    with pytest.raises(CompileError) as caught:
        translate(path, stage, entry, [], {})
    diagnostic = caught.value.diagnostics[0]
    assert diagnostic.location is not None
    return diagnostic.location.line, diagnostic.message


def test_array_typedef_outside_a_declaration_is_a_located_error(tmp_path):
    line, message = _refusal(
        tmp_path, "typedef float row_t[2];\nRWStructuredBuffer<float> O : register(u0);\n"
        "row_t make() { row_t r = { 1, 2 }; return r; }\n"
        "[numthreads(1, 1, 1)]\nvoid main() { O[0] = make()[1]; }\n")
    assert line == 3 and "the array typedef 'row_t' outside a declaration" in message


DEFAULTS = """
StructuredBuffer<int4> In : register(t0);
RWStructuredBuffer<int4> Out : register(u0);
static const int bias = -4;
int4 pick(int4 p0, int4 p1 = int4(-1, -2, -3, bias), int p2[2] = { 1, 2 }, int p3 = abs(bias))
{
    return p0 + p1 * p2[1] + p2[0] + p3;
}
int4 pick(int4 p0, bool flip, bool twice = false) { return flip ? -p0 : (twice ? 2 * p0 : p0); }
[numthreads(8, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    int both[2] = { 3, (int)id.x };
    Out[id.x] = pick(In[id.x]) + pick(In[id.x], In[id.x + 8]) + pick(In[id.x], 1, both)
              + pick(In[id.x], true) + pick(In[id.x], false, true);
}
"""


def test_default_arguments_are_checked_where_declared_and_spelled_out(tmp_path):
    """A default may be an initializer list and name globals the body does not use."""
    text = _run(tmp_path, DEFAULTS)
    assert "const int bias = -4;" in text
    assert "pick(In[id.x], ivec4(-1, -2, -3, bias), int[2](1, 2), abs(bias))" in text
