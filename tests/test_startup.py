"""What a command loads before its work: only its own module, and only what it uses."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from shadergen.cli.main import COMMANDS, _build_parser

ROOT = Path(__file__).resolve().parent.parent

_SHADER = """
Texture2D Albedo : register(t0);
SamplerState Linear : register(s0);
float4 MainPS(float2 uv : TEXCOORD0) : SV_Target { return Albedo.Sample(Linear, uv); }
"""


def _modules_after(args: list[str]) -> set[str]:
    """The modules loaded once `shadergen ARGS` has run, in a fresh interpreter."""
    code = ("import sys\nfrom shadergen.cli.main import main\nassert main(sys.argv[1:]) == 0\n"
            "print('\\n'.join(sorted(sys.modules)))")
    run = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                         cwd=ROOT, check=True)
    return set(run.stdout.split())


def test_a_translation_loads_no_other_command_and_no_optional_package(tmp_path):
    source = tmp_path / "s.hlsl"
    source.write_text(_SHADER)
    loaded = _modules_after(["translate", "--no-validate", "--stage", "ps", "--entry", "MainPS",
                             "-o", str(tmp_path / "s.frag"), str(source)])
    assert (tmp_path / "s.frag").read_text().startswith("#version 450")
    assert "shadergen.cli.translate" in loaded
    others = {f"shadergen.cli.{name}" for name in COMMANDS} - {"shadergen.cli.translate"}
    assert not others & loaded
    assert not {"numpy", "moderngl", "PIL", "scipy", "matplotlib"} & loaded


def test_help_still_lists_every_command():
    text = _build_parser([]).format_help()
    for name in (*COMMANDS, "print"):
        assert f"    {name}" in text, name


def test_a_command_added_beside_another_parses_alone():
    args = _build_parser(["print", "x.hlsl"]).parse_args(["print", "x.hlsl"])
    assert args.command == "print"


def test_the_grammar_load_leaves_the_collector_as_it_found_it():
    import gc

    from shadergen.frontend import parser

    try:
        for enabled in (True, False):
            (gc.enable if enabled else gc.disable)()
            loaded = parser._parser.__wrapped__()  # a load of its own, not the process's
            assert gc.isenabled() is enabled
            assert loaded is not parser._parser()
    finally:
        gc.enable()
