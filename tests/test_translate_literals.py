"""Spellings read by rules of their own: integer and float literals (octal `010` is 8, a
float suffix on bare digits `10f`, an octal digit out of range) and `register(...)`'s
words."""

from __future__ import annotations

import pytest
from translate_checks import refusal, run_compute

from shadergen.build.translate import translate
from shadergen.frontend.literals import bad_octal_digit, int_value, kept_as_written

OCTALS = """
RWStructuredBuffer<int> result : register(u0);
static const int table[010] = { 1, 2, 3, 4, 5, 6, 7, 010 };

[numthreads(01, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    int sum = 0;
    [unroll] for (int i = 0; i < 010; i++)
        sum += table[i];
    vector<int, 02> pair = int2(017, 0x1f);
    result[id.y * 16 + id.x] = sum * 0100 + pair.x + pair.y + 00 + 0 + 017u + 0b101;
}
"""


def test_octal_literals_run_equal(tmp_path) -> None:
    glsl = run_compute(tmp_path, OCTALS).text
    assert "[010]" in glsl or "[8]" in glsl


@pytest.mark.parametrize(("text", "value"), [("010", 8), ("0", 0), ("00", 0), ("017u", 15),
                                             ("0x1F", 31), ("10", 10), ("0755L", 493),
                                             ("7ul", 7)])
def test_int_values(text, value) -> None:
    assert int_value(text) == value


def test_bad_octal_digits() -> None:
    assert bad_octal_digit("0189") == "8"
    assert bad_octal_digit("09u") == "9"
    assert bad_octal_digit("0777") is None
    assert bad_octal_digit("989") is None  # decimal


def test_an_octal_literal_with_a_digit_it_cannot_hold(tmp_path) -> None:
    line, message = refusal(tmp_path, "RWStructuredBuffer<int> r : register(u0);\n"
                                      "[numthreads(1, 1, 1)]\nvoid main()\n"
                                      "{\n    r[0] = 0109;\n}\n")
    assert line == 5
    assert message.startswith("invalid digit '9' in the octal literal '0109'")


def test_a_float_suffix_on_bare_digits(tmp_path) -> None:
    path = tmp_path / "ps.hlsl"
    path.write_text("float4 main(float4 c : COLOR0) : SV_Target\n"
                    "{ return c * 10f + 2h + 1.5f + 3e1f; }\n")
    glsl = translate(path, "ps", "main")  # glslang compiles the GLSL
    assert "10.0f" in glsl.text and "2.0" in glsl.text and "2h" not in glsl.text
    assert "c * 10f + 2h + 1.5f + 3e1f" in glsl.hlsl  # the HLSL printer keeps spellings


@pytest.mark.parametrize(("register", "message"), [
    ("this", "invalid register 'this': expected a register class (b, c, s, t or u) and a "
             "number, as in register(t0)"),
    ("t", "invalid register 't': expected a register class"),
    ("space1", "invalid register 'space1': expected a register class"),
    ("t0, this", "invalid register 't0, this': expected register(t0) or register(t0, space1)"),
    ("ps_5_0, t0, x", "invalid register 'ps_5_0, t0, x': expected register(t0)")])
def test_a_register_that_is_not_one(tmp_path, register, message) -> None:
    source = (f"Texture2D tex : register({register});\nSamplerState smp : register(s0);\n"
              "float4 main(float4 c : COLOR0) : SV_Target { return tex.Sample(smp, c.xy); }\n")
    line, said = refusal(tmp_path, source, "ps")
    assert line == 1 and said.startswith(message)


def test_registers_in_either_case_and_spaces(tmp_path) -> None:
    path = tmp_path / "ps.hlsl"
    path.write_text("Texture2D tex : register(T3);\nSamplerState smp : register(s1, space0);\n"
                    "cbuffer K : register(B2) { float4 k; };\n"
                    "float4 main(float4 c : COLOR0) : SV_Target "
                    "{ return tex.Sample(smp, c.xy) * k; }\n")
    bindings = translate(path, "ps", "main").bindings
    assert [b["slot"] for b in bindings["constant_buffers"]] == [2]


def test_a_register_for_a_shader_profile_binds_as_its_register(tmp_path) -> None:
    path = tmp_path / "ps.hlsl"
    path.write_text("Texture2D tex : register(ps_5_0, t3);\n"
                    "SamplerState smp : register(ps, s2);\n"
                    "float4 main(float4 c : COLOR0) : SV_Target "
                    "{ return tex.Sample(smp, c.xy); }\n")
    (sampler,) = translate(path, "ps", "main").bindings["combined_samplers"]
    assert (sampler["texture"], sampler["sampler"]) == ("tex", "smp")


def test_spellings_kept_as_written() -> None:
    """The builder's `int_literal` makes these literals' nodes as written; binary and octal
    ones go through the rewriting and the octal-digit check."""
    assert all(kept_as_written(text) for text in ("0", "0u", "0x1F", "0XffL", "12", "7L"))
    assert not any(kept_as_written(text) for text in ("00", "010", "09u", "0b1", "0B1u"))
