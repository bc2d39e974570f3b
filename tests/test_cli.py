"""`shadergen check` and `shadergen print`: outputs, diagnostics and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys

from conftest import ROOT, SAMPLES

from shadergen.cli.main import main


def _run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "shadergen", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd or ROOT, check=False)


def test_check_all_samples_is_clean():
    result = _run("check", *sorted(SAMPLES.glob("*.surf.hlsl")))
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""


def test_print_reparses(tmp_path):
    out = tmp_path / "printed.surf.hlsl"
    assert main(["print", str(SAMPLES / "seed.surf.hlsl"), "-o", str(out)]) == 0
    assert "SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)" in out.read_text()
    assert main(["check", str(out)]) == 0


def test_syntax_error_is_reported_with_caret_and_exit_1(tmp_path):
    bad = tmp_path / "bad.hlsl"
    bad.write_text("float4 main() : SV_Target\n{\n    float x = 1\n    return x;\n}\n")
    result = _run("check", bad)
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert lines[0] == f"{bad}:3:16: error: expected ';' after expression"
    assert lines[1] == "    float x = 1"
    assert lines[2] == "               ^"
    assert "Traceback" not in result.stderr


def test_json_diagnostics(tmp_path):
    bad = tmp_path / "bad.hlsl"
    bad.write_text("float x = ;\n")
    result = _run("check", "--diagnostics-format", "json", bad)
    assert result.returncode == 1
    (diag,) = json.loads(result.stderr)
    assert diag["severity"] == "error"
    assert diag["location"] == {"file": str(bad), "line": 1, "column": 11}


def test_missing_file_is_an_input_error(tmp_path):
    result = _run("check", tmp_path / "nope.hlsl")
    assert result.returncode == 1
    assert "no such file" in result.stderr


def test_bad_usage_exits_2():
    assert _run("check").returncode == 2
    assert _run("frobnicate").returncode == 2
    assert _run("check", "-D", "1bad", "x.hlsl").returncode == 2


def test_defines_and_include_dirs_reach_the_preprocessor(tmp_path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc" / "h.hlsli").write_text("float fromHeader;\n")
    main_file = tmp_path / "m.hlsl"
    main_file.write_text('#include <h.hlsli>\n#if WANT == 2\nfloat wanted;\n#endif\n')
    out = tmp_path / "o.hlsl"
    assert main(["print", "-I", str(tmp_path / "inc"), "-D", "WANT=2", str(main_file),
                 "-o", str(out)]) == 0
    assert out.read_text() == "float fromHeader;\n\nfloat wanted;\n"


def test_a_command_without_its_extra_says_which_to_install(tmp_path):
    """`render` without numpy (the 'render' extra): one line naming the extra, exit 3."""
    code = ("import sys; sys.modules['numpy'] = None\n"
            "from shadergen.cli.main import main\n"
            "sys.exit(main(sys.argv[1:]))")
    result = subprocess.run([sys.executable, "-c", code, "render", "lpp", "--scene",
                             str(SAMPLES / "scenes" / "tiny.toml"), "-o",
                             str(tmp_path / "x.png"), "-q"],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 3, result.stderr
    assert result.stderr == ("shadergen: error: 'render' needs numpy, which is not installed: "
                             "pip install -e '.[render]' (or '.[all]' for every command)\n")
    assert not (tmp_path / "x.png").exists()
    checked = subprocess.run([sys.executable, "-c", code, "check", str(SAMPLES / "seed.surf.hlsl")],
                             capture_output=True, text=True, cwd=ROOT)
    assert checked.returncode == 0, checked.stderr  # check needs no extra


def test_the_all_extra_holds_every_optional_package():
    import tomllib
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    optional = {p for name, packages in extras.items() if name not in ("test", "all")
                for p in packages}
    assert optional <= set(extras["all"])
