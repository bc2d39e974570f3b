"""validate_hlsl runs glslang and spirv-val and blames the user or shadergen by `#line` file.

Each test writes a fake user surface file and a "generated" shader in tmp_path;
the generated shader copies user lines under `#line N "<user file>"` and its
template code under `#line <own line> "<generated file>"`, as shadergen does.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from shadergen.tools import validate as validate_module
from shadergen.tools.glslang import ToolError, find_tool
from shadergen.tools.validate import validate_hlsl
from shadergen.util.diagnostics import Severity, render_text

SPIRV_MAGIC = (0x07230203).to_bytes(4, "little")

USER = """\
// a surface file
float4 tint(float4 c)
{
    float4 x = c * undefinedThing + 1;
    return x;
}

float4 shade(float4 c)
{
    [fancy] for (int i = 0; i < 2; ++i) c *= 0.5;
    return c;
}

float4 plain(float4 c)
{
    return c;
}

float4 convert(float4 c)
{
    float4x4 m = c.xyz;
    return c;
}
"""
TINT = (2, 5)      # user lines (first, last) of each function
SHADE = (8, 12)
PLAIN = (14, 17)
CONVERT = (19, 23)

PS_HEAD = "struct PSIn { float4 pos : SV_Position; float4 color : COLOR0; };\n"


def _ps_main(function: str) -> str:
    return f"float4 main(PSIn i) : SV_Target\n{{\n    return {function}(i.color);\n}}\n"


def _generate(tmp_path: Path, *chunks: str | tuple[int, int]) -> Path:
    """A generated shader: str chunks are template text, (first, last) copy user lines."""
    user = tmp_path / "material.surf"
    user.write_text(USER, encoding="utf-8")
    generated = tmp_path / "material.surf.hlsl"
    user_lines = USER.splitlines(keepends=True)
    out: list[str] = []
    for chunk in chunks:
        if isinstance(chunk, str):
            out.append(f'#line {len(out) + 2} "{generated}"\n')
            out += chunk.splitlines(keepends=True)
        else:
            first, last = chunk
            out.append(f'#line {first} "{user}"\n')
            out += user_lines[first - 1:last]
    generated.write_text("".join(out), encoding="utf-8")
    return generated


def _line_of(path: Path, needle: str) -> int:
    lines = path.read_text(encoding="utf-8").splitlines()
    return next(number for number, text in enumerate(lines, 1) if needle in text)


@pytest.mark.parametrize("stage", ["vert", "vs"])
def test_valid_vertex_shader(tmp_path, stage):
    shader = _generate(tmp_path, "struct VSIn { float4 pos : POSITION; };\n",
                       PLAIN,
                       "float4 main(VSIn v) : SV_Position\n{\n    return plain(v.pos);\n}\n")
    result = validate_hlsl(shader, stage)
    assert result.ok, result
    assert not result.user_errors and not result.internal_errors and not result.warnings
    assert result.spirv is not None and result.spirv.startswith(SPIRV_MAGIC)


@pytest.mark.parametrize("stage", ["frag", "ps"])
def test_valid_pixel_shader(tmp_path, stage):
    result = validate_hlsl(_generate(tmp_path, PS_HEAD, PLAIN, _ps_main("plain")), stage)
    assert result.ok, result
    assert result.spirv is not None and result.spirv.startswith(SPIRV_MAGIC)


def test_error_in_user_code_is_a_user_error_at_the_culprit(tmp_path):
    result = validate_hlsl(_generate(tmp_path, PS_HEAD, TINT, _ps_main("tint")), "frag")
    assert not result.ok and result.spirv is None
    assert result.internal_errors == []
    [diag] = result.user_errors  # glslang's 3 follow-on errors and "parsing failed" collapse
    assert diag.severity is Severity.ERROR
    assert diag.message == "'undefinedThing': unknown variable"
    assert diag.location is not None
    assert diag.location.path == str(tmp_path / "material.surf")
    # glslang's "error at column" is the '+' after the identifier; the caret goes on the culprit
    assert (diag.location.line, diag.location.column) == (4, USER.splitlines()[3].index("u") + 1)


def test_user_diagnostic_renders_the_user_line_and_a_caret(tmp_path):
    result = validate_hlsl(_generate(tmp_path, PS_HEAD, TINT, _ps_main("tint")), "frag")
    lines = render_text(result.user_errors).splitlines()
    assert lines == [
        f"{tmp_path / 'material.surf'}:4:20: error: 'undefinedThing': unknown variable",
        "    float4 x = c * undefinedThing + 1;",
        "                   ^",
    ]


def test_error_in_template_code_is_internal(tmp_path):
    helper = "float4 helper(float4 c)\n{\n    return c * templateThing;\n}\n"
    shader = _generate(tmp_path, PS_HEAD + helper, PLAIN, _ps_main("helper"))
    result = validate_hlsl(shader, "frag")
    assert not result.ok and result.user_errors == []
    [message] = result.internal_errors
    assert f"{shader}:{_line_of(shader, 'templateThing')}:" in message
    assert "'templateThing' : unknown variable" in message


def test_error_without_any_line_directive_is_internal(tmp_path):
    shader = tmp_path / "bare.hlsl"
    shader.write_text("float4 main(float4 c : COLOR0) : SV_Target\n{\n"
                      "    return c * nowhere;\n}\n", encoding="utf-8")
    result = validate_hlsl(shader, "frag")
    assert not result.ok and result.user_errors == []
    [message] = result.internal_errors
    assert f"{shader}:3:" in message and "nowhere" in message


def test_follow_on_syntax_errors_collapse_to_one(tmp_path):
    # glslang: 'expression' : Expected, 'initializer' : Expected, 'declaration' : Expected,
    # then "(2): error at column 20, HLSL parsing failed." -- all for the one missing operand.
    user = tmp_path / "broken.surf"
    user.write_text("float4 f(float4 c) {\n    float4 x = c + ;\n    return x; }\n",
                    encoding="utf-8")
    shader = tmp_path / "broken.surf.hlsl"
    shader.write_text(f'#line 1 "{user}"\n{user.read_text()}'
                      f'#line 5 "{shader}"\n'
                      "float4 main(float4 c : COLOR0) : SV_Target { return f(c); }\n",
                      encoding="utf-8")
    result = validate_hlsl(shader, "ps")
    [diag] = result.user_errors
    assert diag.message == "expected expression"
    assert (diag.location.line, diag.location.column) == (2, 20)  # at the ';'
    assert result.internal_errors == []


def test_type_names_lose_glslang_storage_qualifiers(tmp_path):
    result = validate_hlsl(_generate(tmp_path, PS_HEAD, CONVERT, _ps_main("convert")), "frag")
    [diag] = result.user_errors
    assert diag.message == ("cannot convert from '3-component vector of float' "
                            "to '4X4 matrix of float'")
    assert (diag.location.line, diag.location.column) == (21, 16)  # the '='


def test_warning_in_user_code(tmp_path):
    result = validate_hlsl(_generate(tmp_path, PS_HEAD, SHADE, _ps_main("shade")), "frag")
    assert result.ok and result.spirv is not None
    [diag] = result.warnings
    assert diag.severity is Severity.WARNING
    assert diag.message == "'fancy': unrecognized attribute"
    assert diag.location.path == str(tmp_path / "material.surf")
    assert (diag.location.line, diag.location.column) == (10, 6)


def _matrix_swizzle_shader(tmp_path: Path, body: str) -> Path:
    shader = tmp_path / "swizzle.hlsl"
    shader.write_text("float4 main(float4 c : COLOR0) : SV_Target\n{\n"
                      f"    float4x4 m = float4x4(c, c, c, c);\n{body}\n}}\n", encoding="utf-8")
    return shader


def test_missing_functionality_fails_although_glslang_exits_0(tmp_path):
    shader = _matrix_swizzle_shader(tmp_path, "    return m._m00_m11_m22_m33;")
    spv = tmp_path / "direct.spv"
    direct = find_tool("glslangValidator").run(
        ["-D", "-V", "-S", "frag", "-e", "main", "-o", str(spv), str(shader)])
    assert direct.returncode == 0 and b"Missing functionality: matrix swizzle" in direct.stdout

    result = validate_hlsl(shader, "frag")
    assert not result.ok and result.spirv is None and result.user_errors == []
    assert any("Missing functionality: matrix swizzle" in m for m in result.internal_errors)
    assert any("spirv-val rejected" in m for m in result.internal_errors)


def test_missing_functionality_alone_fails_even_when_spirv_val_passes(tmp_path):
    result = validate_hlsl(_matrix_swizzle_shader(tmp_path, "    m._m00_m11;\n    return c;"),
                           "frag")
    assert not result.ok
    [message] = result.internal_errors
    assert "Missing functionality: matrix swizzle" in message


def test_glslang_crash_is_internal(tmp_path):
    # glslang 13.1.1 segfaults on a multi-element matrix swizzle stored to a variable
    shader = _matrix_swizzle_shader(tmp_path, "    float2 d = m._m00_m11;\n"
                                              "    return float4(d, 0, 1);")
    result = validate_hlsl(shader, "frag")
    assert not result.ok and result.user_errors == []
    assert result.internal_errors
    assert all(str(shader) in m for m in result.internal_errors)


def test_missing_entry_point_is_internal(tmp_path):
    # glslang only warns ("Linking fragment stage: Entry point not found") and exits 0
    shader = _generate(tmp_path, PS_HEAD, PLAIN, _ps_main("plain"))
    result = validate_hlsl(shader, "frag", entry="surface_main")
    assert not result.ok
    [message] = result.internal_errors
    assert "Entry point not found" in message


def test_bad_stage_is_rejected(tmp_path):
    with pytest.raises(ValueError, match="stage"):
        validate_hlsl(tmp_path / "x.hlsl", "mesh")  # every table stage is valid


def test_missing_glslang_raises_tool_error(tmp_path, monkeypatch):
    def missing(name: str):
        raise ToolError(f"'{name}' not found")

    monkeypatch.setattr(validate_module, "find_tool", missing)
    with pytest.raises(ToolError, match="glslangValidator"):
        validate_hlsl(tmp_path / "x.hlsl", "frag")



def test_shadergen_glslang_overrides_the_wheel(monkeypatch, tmp_path):
    """A wrapper named by SHADERGEN_GLSLANG is the glslang that validation runs."""
    real = find_tool("glslangValidator")
    library = (real.env or {}).get("LD_LIBRARY_PATH", "")
    wrapper = tmp_path / "my-glslang"
    wrapper.write_text(f'#!/bin/sh\ntouch "{tmp_path}/ran"\n'
                       f'LD_LIBRARY_PATH="{library}" exec "{real.path}" "$@"\n')
    wrapper.chmod(0o755)
    shader = tmp_path / "ok.ps.hlsl"
    shader.write_text("float4 main() : SV_Target { return 1; }\n")
    monkeypatch.setenv("SHADERGEN_GLSLANG", str(wrapper))
    find_tool.cache_clear()
    try:
        assert validate_hlsl(shader, "frag").ok
        assert (tmp_path / "ran").exists()
        monkeypatch.setenv("SHADERGEN_GLSLANG", str(tmp_path / "missing"))
        find_tool.cache_clear()
        with pytest.raises(ToolError, match="SHADERGEN_GLSLANG"):
            find_tool("glslangValidator")
    finally:
        monkeypatch.delenv("SHADERGEN_GLSLANG")
        find_tool.cache_clear()
