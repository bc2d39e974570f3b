"""HLSL's debug print (`printf`, which DXC and glslang take for SPIR-V's debug printf):
translated to `debugPrintfEXT`, checked like a call, and refused by the cross-check, whose
OpenGL context has no debug printf; and the cross-check's other refusals, which are an
input's, not shadergen's bugs."""

from __future__ import annotations

from pathlib import Path

import pytest
from translate_checks import refusal, translated

from shadergen.build.translate import translate
from shadergen.cli.main import main

ROOT = Path(__file__).resolve().parents[1]

PRINTING = """
cbuffer C : register(b0) { float4x4 m; };
float4 main(float4 p : POSITION, uint id : SV_VertexID) : SV_Position
{
    float4 pos = mul(m, p);
    printf("Position = %v4f, vertex %u", pos, id);
    printf("only" " text");
    return pos;
}
"""


def test_printf_is_glsls_debug_printf(tmp_path):
    text = translated(tmp_path, PRINTING, "vs").text  # glslang compiled it
    assert "#extension GL_EXT_debug_printf : require" in text
    assert 'debugPrintfEXT("Position = %v4f, vertex %u", pos, id);' in text
    assert 'debugPrintfEXT("only text");' in text  # adjacent literals are one string


def test_printf_stays_in_the_pruned_hlsl_and_its_spirv(tmp_path):
    path = tmp_path / "print.hlsl"
    path.write_text(PRINTING)
    hlsl = translate(path, "vs", "main", target="hlsl").text
    assert 'printf("Position = %v4f, vertex %u", pos, id);' in hlsl
    assert translate(path, "vs", "main", target="spirv").spirv  # glslang took it, spirv-val too


def test_a_shader_without_printf_needs_no_extension(tmp_path):
    text = translated(tmp_path, PRINTING.replace("printf", "// printf"), "vs").text
    assert "#extension" not in text


@pytest.mark.parametrize(("call", "message"), [
    ("printf(pos)", "printf's first argument must be a string literal"),
    ("printf()", "printf's first argument must be a string literal"),
    ('printf("%d", id > 0)', "printf cannot print a value of type 'bool'"),
    ('printf("%f", m)', "printf cannot print a value of type 'float4x4'"),
    ('printf("x", "y")', "printf cannot print a value of type 'string'"),
])
def test_printf_arguments_are_checked(tmp_path, call, message):
    line, found = refusal(tmp_path, PRINTING.replace('printf("only" " text")', call), "vs")
    assert line == 7 and message in found


def test_a_user_function_named_printf_is_called_as_itself(tmp_path):
    source = "float printf(float x) { return x * 2; }\n" + PRINTING.replace(
        'printf("Position = %v4f, vertex %u", pos, id);\n    printf("only" " text");',
        "pos.x = printf(pos.y);")
    text = translated(tmp_path, source, "vs").text
    assert "debugPrintfEXT" not in text and "#extension" not in text
    assert "printf(pos.y)" in text


def test_crosscheck_refuses_a_printing_shader_by_its_extension(tmp_path, capsys):
    path = tmp_path / "print.hlsl"
    path.write_text(PRINTING)
    assert main(["crosscheck", "--stage", "vs", "--entry", "main", str(path)]) == 1
    error = capsys.readouterr().err
    assert "cannot cross-check" in error and "GL_EXT_debug_printf" in error
    assert "internal error" not in error


def test_crosscheck_of_a_hull_shader_without_a_domain_shader_is_refused(tmp_path, capsys):
    source = (ROOT / "tests/hlsl/translate/displace.tess.hlsl").read_text()
    path = tmp_path / "hull_only.hlsl"
    path.write_text(source[:source.index('[domain("tri")]\nControlPoint domain')])
    assert main(["crosscheck", "--stage", "hs", "--entry", "hull", str(path)]) == 1
    error = capsys.readouterr().err
    assert "cannot cross-check" in error and "there is none" in error
    assert "internal error" not in error


def test_crosscheck_of_an_empty_vertex_shader_is_refused(tmp_path, capsys):
    """Xbox ATG's Bokeh sample has one (`void main() {}`, for point sprites)."""
    path = tmp_path / "empty.vs.hlsl"
    path.write_text("void main()\n{\n}\n")
    assert main(["crosscheck", "--stage", "vs", "--entry", "main", str(path)]) == 1
    error = capsys.readouterr().err
    assert "writes no output to compare" in error and "internal error" not in error


def test_crosscheck_of_a_compute_shader_that_writes_nothing_is_refused(tmp_path, capsys):
    path = tmp_path / "idle.cs.hlsl"
    path.write_text("StructuredBuffer<float> In : register(t0);\n[numthreads(8, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID) { float x = In[id.x]; }\n")
    assert main(["crosscheck", "--stage", "cs", "--entry", "main", str(path)]) == 1
    assert "writes no image or buffer" in capsys.readouterr().err
