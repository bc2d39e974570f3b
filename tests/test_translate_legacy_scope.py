"""Legacy HLSL for-loop scope: a loop variable used after its loop (FXC's rule, which
neither GLSL nor glslang's and DXC's HLSL have) is declared before the loop, in the block
holding it, so the translation compiles and computes what the source meant; where that
block has ended, or the loop is not one of a block's statements, it is a located error."""

from __future__ import annotations

from translate_checks import refusal, run_compute, translated

from shadergen.build.translate import translate

LOOP = """
RWStructuredBuffer<int> Out : register(u0);
[numthreads(16, 16, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    int total = 0;
    int limit = int(id.x % 5u);
    BODY
    Out[id.x + id.y * 16] = total * 100 + i * 10 + j;
}
"""
LEGACY = "for (int i = 0, j = 7; i < limit; i++) { total += i; }"
MOVED = "int i = 0, j = 7;\n    for (; i < limit; i++) { total += i; }"


def _loop(body: str, source: str = LOOP) -> str:
    return source.replace("BODY", body)


def test_a_loop_variable_used_after_its_loop_is_declared_before_it(tmp_path):
    (tmp_path / "legacy").mkdir()
    path = tmp_path / "legacy" / "rule.hlsl"
    path.write_text(_loop(LEGACY))
    legacy = translate(path, "cs", "main", [], {})  # glslang compiles the GLSL
    moved = run_compute(tmp_path, _loop(MOVED))  # the same, written out, run both ways
    assert legacy.text == moved.text
    assert "int i = 0, j = 7;\n    for (; i < limit; i++)" in legacy.hlsl
    assert [d.message for d in legacy.diagnostics] == [
        f"'{name}' is used outside the for loop that declares it (legacy HLSL scope)"
        for name in "ij"]


def test_the_latest_loop_of_a_name_is_the_one_whose_variable_is_used(tmp_path):
    first = "for (int i = 0; i < 3; i++) { total += 1; }\n    "
    source = _loop(first + LEGACY.replace(", j = 7", ""), LOOP.replace("i * 10 + j", "i * 10"))
    text = translated(tmp_path, source).text
    assert text.count("for (int i = 0; i < 3; i++)") == 1
    assert "int i = 0;\n    for (; i < limit; i++)" in text


def test_a_use_beyond_the_block_holding_the_loop_is_an_error(tmp_path):
    line, message = refusal(tmp_path, _loop("{ " + LEGACY + " }"))
    assert line == 9
    assert message == ("'i' is used outside the block of the for loop that declares it "
                       "(legacy HLSL scope is kept only within that block)")


def test_a_use_after_a_loop_that_is_not_a_block_statement_is_an_error(tmp_path):
    line, message = refusal(tmp_path, _loop("if (limit > 1) " + LEGACY))
    assert line == 9
    assert message.startswith("'i' is used after the for loop that declares it, which is "
                              "not a statement of a block")


def test_a_later_declaration_of_the_moved_name_is_an_error(tmp_path):
    line, message = refusal(tmp_path, _loop(LEGACY + "\n    int j = 2;"))
    assert line == 9
    assert message.startswith("redefinition of 'j', a for loop's variable that is used "
                              "after the loop")


def test_a_double_pixel_input_is_flat(tmp_path):
    path = tmp_path / "double.hlsl"
    path.write_text("float4 main(float4 color : COLOR0, double weight : WEIGHT) : SV_Target\n"
                    "{ return color * float(weight); }\n")
    text = translate(path, "ps", "main", [], {}).text  # glslang needs it flat
    assert "flat in double in_WEIGHT;" in text
