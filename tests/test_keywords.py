"""Keyword variants (README "Keyword variants"): the Keywords block, its checks, one
variant per combination named by its keywords, and scenes that build only what they use."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT

from shadergen.cli.main import main
from shadergen.frontend.parse import parse
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics.check import check
from shadergen.semantics.keywords import KeywordError, keyword_sets

RIM = ROOT / "tests" / "surfaces" / "unity" / "rim_lambert.surf.hlsl"

SURFACE = """Keywords
{
    FOG_LINEAR FOG_EXP;
    _ DETAIL
};
RenderType { opaque; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = 1;
#if defined(FOG_EXP)
    output.diffuse = 0.5;
#endif
#ifdef DETAIL
    output.diffuse *= 2;
#endif
    return output;
}
"""


def test_the_block_parses_prints_and_makes_every_combination():
    unit = parse(SURFACE)
    block = unit.decls[0]
    assert block.sets == [["FOG_LINEAR", "FOG_EXP"], ["_", "DETAIL"]]
    assert HlslPrinter().print(block).splitlines() == [
        "Keywords", "{", "    FOG_LINEAR FOG_EXP;", "    _ DETAIL;", "};"]
    assert parse(HlslPrinter().print(unit)).decls[0].sets == block.sets
    keywords, problems = keyword_sets(unit)
    assert not problems
    assert keywords.combinations() == [("FOG_LINEAR",), ("FOG_LINEAR", "DETAIL"),
                                       ("FOG_EXP",), ("FOG_EXP", "DETAIL")]
    assert keywords.resolve(["DETAIL"]) == ("FOG_LINEAR", "DETAIL")  # defaults: first names
    with pytest.raises(KeywordError, match="did you mean 'DETAIL'"):
        keywords.resolve(["DETAL"])
    with pytest.raises(KeywordError, match="'FOG_LINEAR' and 'FOG_EXP' are of the same set"):
        keywords.resolve(["FOG_LINEAR", "FOG_EXP"])


def test_keywords_are_defined_but_not_expanded_inside_the_block(tmp_path):
    path = tmp_path / "k.surf.hlsl"
    path.write_text(SURFACE)
    checked = check(path, keywords=("FOG_EXP", "DETAIL"))
    assert not checked.diagnostics
    assert checked.keywords.declared == ("FOG_LINEAR", "FOG_EXP", "DETAIL")
    def statements(unit) -> int:
        return len(next(d for d in unit.decls if getattr(d, "name", "") == "sufFunc").body.stmts)

    assert statements(checked.unit) == 5  # both #if groups taken
    assert statements(check(path, keywords=()).unit) == 3


@pytest.mark.parametrize("block, message", [
    ("Keywords { A B; B; };", "keyword 'B' is declared twice (in another set)"),
    ("Keywords { _; };", "needs at least one keyword and at most one '_'"),
    ("Keywords { A; }; Keywords { C; };", "a surface has one Keywords block"),
])
def test_a_bad_block_is_an_error(tmp_path, block, message):
    path = tmp_path / "k.surf.hlsl"
    path.write_text(SURFACE.replace(SURFACE[:SURFACE.index("RenderType")], block + "\n"))
    assert any(message in d.message for d in check(path).errors)


def test_check_reports_typos_untested_keywords_and_errors_in_any_combination(tmp_path):
    path = tmp_path / "k.surf.hlsl"
    text = SURFACE.replace("#ifdef DETAIL", "#ifdef DETAILS").replace(
        "output.diffuse = 0.5;", "output.diffuse = fogAmount;")
    path.write_text(text)
    messages = [(d.severity.value, d.message, d.location.line) for d in check(path).diagnostics]
    detail_line = text.splitlines().index("#ifdef DETAILS") + 1
    assert ("warning", "'DETAILS' is not a keyword of this surface (did you mean 'DETAIL'?); "
            "as written it is never defined, in any variant", detail_line) in messages
    assert any(m[1].startswith("keyword 'DETAIL' is declared but no #ifdef") for m in messages)
    errors = [m for m in messages if m[0] == "error"]
    assert errors == [("error", "use of undeclared identifier 'fogAmount' [keywords: FOG_EXP]",
                       text.splitlines().index("    output.diffuse = fogAmount;") + 1)]
    assert main(["check", str(path)]) == 1


def test_a_build_makes_every_combination_named_by_its_keywords(tmp_path):
    out = tmp_path / "out"
    assert main(["build", str(RIM), "--pass", "forward", "--mesh", "static", "-o", str(out),
                 "-D", "EXTRA=1", "--no-validate", "-q"]) == 0  # -D: into every variant
    folders = sorted(p.name for p in out.iterdir() if p.is_dir() and not p.name.startswith("."))
    assert folders == ["rim_lambert", "rim_lambert+RIM_ON", "rim_lambert+RIM_ON+VERTEX_COLOR",
                       "rim_lambert+VERTEX_COLOR"]
    variant = json.loads((out / "rim_lambert+RIM_ON" / "forward.static.json").read_text())[
        "variant"]
    assert variant["key"] == "rim_lambert+RIM_ON/forward.static"
    assert variant["keywords"] == ["RIM_ON"] and variant["defines"] == {"EXTRA": "1"}
    rim = (out / "rim_lambert+RIM_ON" / "forward.static.ps.hlsl").read_text()
    plain = (out / "rim_lambert" / "forward.static.ps.hlsl").read_text()
    assert "rimPower" in rim and "rimPower" not in plain


def _scene(tmp_path, objects: str) -> str:
    (tmp_path / "scene.toml").write_text(f"""renderer = "forward"
ambient = [0, 0, 0]
defines = {{ UNUSED_BY_THE_SURFACE = "1" }}
[camera]
position = [0, 0, -3]
target = [0, 0, 0]
fov = 40
{objects}""")
    return str(tmp_path / "scene.toml")


OBJECT = """[[object]]
surface = "{path}"
mesh = "static"
geometry = "sphere"
position = [{x}, 0, 0]
scale = 0.8
keywords = {keywords}
constants = {{ rimColor = [0, 0, 1], rimPower = 2, fadeHeight = 0.0 }}
"""


def test_a_scene_builds_and_renders_only_the_combinations_its_objects_enable(tmp_path):
    scene = _scene(tmp_path, OBJECT.format(path=RIM.as_posix(), x=-0.9, keywords='["RIM_ON"]')
                   + OBJECT.format(path=RIM.as_posix(), x=0.9, keywords="[]"))
    out = tmp_path / "out"
    assert main(["build", "--scene", scene, "-o", str(out), "--no-validate", "-q"]) == 0
    assert sorted(p.name for p in out.iterdir() if p.is_dir() and p.name[0] != ".") == [
        "rim_lambert", "rim_lambert+RIM_ON"]
    image_path = tmp_path / "x.npy"
    assert main(["render", "forward", "--scene", scene, "-o", str(image_path), "--size",
                 "48x24", "-q"]) == 0
    image = np.load(image_path)
    # fade 0 (fadeHeight 0 below y = 0): only the rim lights the spheres, and only the left
    left, right = image[:, :24, 2], image[:, 24:, 2]
    assert left.max() > 0.5 and right.max() == 0.0


def test_an_unknown_keyword_in_a_scene_is_an_error_at_its_line(tmp_path, capsys):
    scene = _scene(tmp_path, OBJECT.format(path=RIM.as_posix(), x=0, keywords="[]")
                   + OBJECT.format(path=RIM.as_posix(), x=1, keywords='["RIM_OFF"]'))
    for command in (["build", "--scene", scene, "-o", str(tmp_path / "out")],
                    ["render", "forward", "--scene", scene, "-o", str(tmp_path / "x.png")]):
        assert main([*command, "-q"]) == 1
        err = capsys.readouterr().err
        line = next(n for n, text in enumerate(Path(scene).read_text().splitlines(), 1)
                    if "RIM_OFF" in text)
        assert f"scene.toml:{line}:1: error:" in err and "unknown keyword 'RIM_OFF'" in err
        assert "did you mean 'RIM_ON'?" in err
    assert not (tmp_path / "x.png").exists()


def test_only_real_combinations_are_checked(tmp_path):
    """FOG_LINEAR FOG_EXP has no '_': a variant with neither does not exist."""
    path = tmp_path / "k.surf.hlsl"
    path.write_text(SURFACE.replace("RenderType", '#if !defined(FOG_LINEAR) && '
                                    '!defined(FOG_EXP)\n#error "pick a fog"\n#endif\nRenderType'))
    assert not check(path).errors


def test_dash_k_picks_one_combination_and_names_unknown_keywords(tmp_path, capsys):
    assert main(["check", "-K", "RIM_OF", str(RIM)]) == 1
    assert "unknown keyword 'RIM_OF' (did you mean 'RIM_ON'?)" in capsys.readouterr().err
    out = tmp_path / "out"
    assert main(["build", "-K", "VERTEX_COLOR", str(RIM), "--pass", "forward", "--mesh",
                 "static", "--no-validate", "-o", str(out), "-q"]) == 0
    assert [p.name for p in out.iterdir() if p.is_dir() and p.name[0] != "."] == [
        "rim_lambert+VERTEX_COLOR"]


def test_a_keyword_tested_only_inside_another_group_counts_as_tested(tmp_path):
    path = tmp_path / "k.surf.hlsl"
    path.write_text(SURFACE.replace("#endif\n#ifdef DETAIL", "#ifdef DETAIL").replace(
        "output.diffuse *= 2;\n#endif", "output.diffuse *= 2;\n#endif\n#endif"))
    assert "#if defined(FOG_EXP)\n    output.diffuse = 0.5;\n#ifdef DETAIL" in path.read_text()
    assert not check(path).diagnostics
