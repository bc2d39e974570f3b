"""Structs where the language wants something else: a member's default value (`struct S
{ float a = 1.0; };`) is checked like any initializer, then ignored with a warning, as
glslang ignores it (GLSL has no member defaults, so the GLSL struct has none); arithmetic
on a struct is an error."""

from __future__ import annotations

from translate_checks import refusal

from shadergen.build.translate import translate


def test_a_member_default_is_ignored_with_a_warning(tmp_path) -> None:
    path = tmp_path / "vs.hlsl"
    path.write_text("struct S { float a = 1.0, c; float b; };\n"
                    "float4 main(float4 p : POSITION) : SV_Position\n"
                    "{ S s; s.a = 3; s.b = 2; return p * s.a * s.b; }\n")
    result = translate(path, "vs", "main")  # glslang compiles the GLSL
    assert "    float a, c;\n" in result.text
    (warning,) = [d for d in result.diagnostics if d.severity.value == "warning"]
    assert warning.message == ("the default value of struct member 'a' is ignored (as "
                               "glslang ignores it)")
    assert (warning.location.line, warning.location.column) == (1, 18)


def test_a_member_default_is_checked(tmp_path) -> None:
    line, message = refusal(tmp_path, "struct In { float4 c = COLOR; };\n"
                                      "float4 main(In i) : SV_Position { return i.c; }\n", "vs")
    assert (line, message) == (1, "use of undeclared identifier 'COLOR'")


def test_arithmetic_on_a_struct_is_an_error(tmp_path) -> None:
    for expression, message in [("++s", "invalid operand to '++': 'S'"),
                                ("s--", "invalid operand to '--': 'S'"),
                                ("-s", "invalid operand to '-': 'S'"),
                                ("s *= 2", "invalid operands to '*=': 'S' and 'int'")]:
        line, said = refusal(tmp_path, "struct S { float a; };\n"
                                       "float4 main(float4 p : POSITION) : SV_Position\n"
                                       f"{{\n    S s; s.a = p.x;\n    {expression};\n"
                                       "    return p * s.a;\n}\n", "vs")
        assert (line, said) == (5, message)

