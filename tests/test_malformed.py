"""Malformed input: each case gives a diagnostic at the right line and exits 1, or
succeeds — and never crashes (no traceback, no exit 3)."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from conftest import ROOT, SAMPLES

from shadergen.cli.main import main

_HEADER = re.compile(r"^(?P<path>.+?):(?P<line>\d+):(?P<col>\d+): (?P<sev>error|warning|note): ",
                     re.M)


def _check(capsys, path, *extra):
    code = main(["check", *extra, str(path)])
    err = capsys.readouterr().err
    assert code in (0, 1), err
    assert "Traceback" not in err and "internal error" not in err
    return code, err


def _first_error(err):
    match = _HEADER.search(err)
    assert match, err
    return int(match["line"]), int(match["col"]), err[match.end():].splitlines()[0]


def _write(tmp_path, name, data: bytes | str):
    path = tmp_path / name
    if isinstance(data, str):
        data = data.encode()
    path.write_bytes(data)
    return path


@pytest.mark.parametrize(("data", "line", "col", "message"), [
    ("float a;\n/* never closed\nfloat b;\n", 2, 1, "unterminated /* comment"),
    ("float a @ b;\n", 1, 9, "unexpected character '@'"),
    ("float a;\nfloat b = 1 $;\n", 2, 13, "unexpected character '$'"),
    (b"float a;\nfloat\xff b;\n", 2, 6, "byte that is not valid UTF-8"),
    (b"float a;\x00\n", 1, 9, "unexpected NUL byte"),
    ("float a;\r\nfloat b\r\nfloat c;\r\n", 2, 8, "expected ';'"),
    ("\tfloat\ta\t=\t;\n", 1, 12, "expected an expression"),
    ("#frobnicate\nfloat a;\n", 1, 1, "unknown preprocessor directive '#frobnicate'"),
    ("float4 main() : SV_Target\n{\n    return 1\n}\n", 3, 13, "expected ';' after expression"),
    ("float4 main() : SV_Target\n{\n    return 1 + 2\n}\n", 3, 17,
     "expected ';' after expression"),  # an operator chain the parser had not reduced yet
    ("void f()\n{\n    if (x) {\n", 3, 13, "unexpected end of file"),
    ("struct S { float a; }\nfloat b;\n", 1, 22, "expected ';'"),
    ('float s = "open;\n', 1, 11, "unexpected"),
])
def test_bad_input_is_diagnosed_at_its_line(tmp_path, capsys, data, line, col, message):
    code, err = _check(capsys, _write(tmp_path, "bad.hlsl", data))
    assert code == 1
    assert _first_error(err)[:2] == (line, col), err
    assert message in err


def test_bom_and_crlf_and_tabs_are_accepted(tmp_path, capsys):
    text = b"\xef\xbb\xbf\tfloat4\tmain() : SV_Target\r\n{\r\n\treturn 1;\r\n}\r\n"
    path = _write(tmp_path, "ok.hlsl", text)
    assert _check(capsys, path) == (0, "")


def test_include_outside_the_include_folders(tmp_path, capsys):
    (tmp_path / "secret.hlsli").write_text("float leaked;\n")
    project = tmp_path / "project"
    project.mkdir()
    path = _write(project, "m.hlsl", 'float a;\n#include "../secret.hlsli"\n')
    code, err = _check(capsys, path)
    assert code == 1
    assert _first_error(err)[:2] == (2, 1)
    assert "outside the include directories" in err


def test_include_cycle(tmp_path, capsys):
    _write(tmp_path, "a.hlsli", 'float a;\n#include "b.hlsli"\n')
    _write(tmp_path, "b.hlsli", '#include "a.hlsli"\n')
    path = _write(tmp_path, "m.hlsl", '#include "a.hlsli"\n')
    code, err = _check(capsys, path)
    assert code == 1
    assert "include cycle" in err
    assert f"{tmp_path / 'b.hlsli'}:1:1: error" in err


def test_deep_parenthesis_nesting_parses_and_prints(tmp_path, capsys):
    depth = 20000
    path = _write(tmp_path, "deep.hlsl", "float x = " + "(1 + " * depth + "1" + ")" * depth + ";\n")
    assert _check(capsys, path) == (0, "")
    out = tmp_path / "out.hlsl"
    assert main(["print", str(path), "-o", str(out)]) == 0
    assert out.read_text().count("(") == depth - 1


def test_unbalanced_deep_nesting_is_an_error(tmp_path, capsys):
    path = _write(tmp_path, "deep.hlsl", "float x = " + "(" * 20000 + "1;\n")
    code, err = _check(capsys, path)
    assert code == 1 and "expected ')'" in err


def test_five_megabyte_file_reports_the_right_line(tmp_path, capsys):
    filler = "// " + "x" * 76 + "\n"
    code_lines = [f"float f{i}(float x) {{ return x * {i}.0f + 1.0f; }}\n" for i in range(3000)]
    text = filler * 62000 + "".join(code_lines) + "float broken = ;\n"
    assert len(text) > 5_000_000
    code, err = _check(capsys, _write(tmp_path, "big.hlsl", text))
    assert code == 1
    assert _first_error(err)[:2] == (62000 + 3000 + 1, 16)


@pytest.mark.parametrize("sample", sorted(SAMPLES.glob("*.surf.hlsl")), ids=lambda p: p.name)
def test_truncated_samples_never_crash(tmp_path, capsys, sample):
    text = sample.read_text(encoding="utf-8")
    total_lines = text.count("\n") + 1
    for cut in range(1, len(text), max(1, len(text) // 25)):
        path = _write(tmp_path, sample.name, text[:cut])
        code, err = _check(capsys, path, "-I", str(SAMPLES))
        if code == 1:
            line = _first_error(err)[0]
            assert 1 <= line <= max(total_lines, text[:cut].count("\n") + 1)


def test_bad_input_through_the_real_command_has_no_traceback(tmp_path):
    path = _write(tmp_path, "bad.hlsl", b"float\x00 a; /* open")
    result = subprocess.run([sys.executable, "-m", "shadergen", "check", str(path)],
                            capture_output=True, text=True, cwd=ROOT, check=False)
    assert result.returncode == 1
    assert "Traceback" not in result.stderr
    assert result.stderr.startswith(f"{path}:1:")
