"""The `shader_golden` pytest plugin, run on throwaway projects with pytester.

Each project is what a user writes: a surface, a scene, and a test of three lines; the
plugin comes from the installed package's `pytest11` entry point, not from here.
"""

from __future__ import annotations

import os
from importlib.metadata import entry_points

# pytester's in-process runs forget the modules each run imported, but C extensions
# cannot be imported afresh (lark-cython keeps the first lark's classes, moderngl's GL
# context the first moderngl's): the compiler, the renderer and their libraries are
# imported here, once, and every run shares them.
import moderngl  # noqa: F401
import PIL.Image  # noqa: F401
from conftest import ROOT

import shadergen.codegen.generator  # noqa: F401
import shadergen.frontend.parser  # noqa: F401
import shadergen.render.forward.renderer  # noqa: F401
import shadergen.render.lpp.renderer  # noqa: F401
import shadergen.semantics.check  # noqa: F401

pytest_plugins = ["pytester"]

CLAY = """\
// A plain clay surface: one colour, one glossiness slider, default lighting.
RenderType
{
    opaque;
};

ShaderConstant
{
    float glossiness : ui_slider_0_255_Glossiness;
};

VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    return output;
}

SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.diffuse = float3(0.8, 0.45, 0.3);
    output.glossiness = glossiness;
    return output;
}
"""

BALL = """\
ambient = [0.1, 0.1, 0.1]
[camera]
position = [0, 1, -3]
target = [0, 0.3, 0]
[[light]]
type = "directional"
direction = [0.3, -1, 0.5]
color = [1, 1, 1]
shadow = true
[[object]]
surface = "../surfaces/clay.surf.hlsl"
mesh = "static"
geometry = "sphere"
position = [0, 0.5, 0]
[[object]]
surface = "../surfaces/clay.surf.hlsl"
mesh = "static"
geometry = "plane"
scale = 4
"""

def _readme_test() -> str:
    """The example test of the README's "Golden-file tests for your surfaces", verbatim."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Golden-file tests for your surfaces"):]
    return section[section.index("```python\n") + 10:section.index("```\n\n`pytest")]


README_TEST = _readme_test()
SCENE_CALL = '\n    shader_golden.render("../scenes/ball.toml")'


def _project(pytester, test: str = README_TEST):
    """The README's example project: surfaces/, scenes/, tests/test_clay.py."""
    for folder, name, text in (("surfaces", "clay.surf.hlsl", CLAY), ("scenes", "ball.toml", BALL),
                               ("tests", "test_clay.py", test)):
        (pytester.path / folder).mkdir(exist_ok=True)
        (pytester.path / folder / name).write_text(text)
    return pytester.path / "tests" / "golden" / "test_clay" / "test_clay"


def _run(pytester, *args: str):
    """pytest in the project, with the plugin its entry point loads (named with -p only
    where entry-point plugins are switched off)."""
    load = ("-p", "shadergen.testing.plugin") if os.environ.get(
        "PYTEST_DISABLE_PLUGIN_AUTOLOAD") else ()
    return pytester.runpytest(*load, *args)


def _edit(path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))


def test_the_plugin_is_installed_as_a_pytest11_entry_point():
    plugins = {e.name: e.value for e in entry_points(group="pytest11")}
    assert plugins.get("shadergen") == "shadergen.testing.plugin"


def test_goldens_are_written_by_update_then_checked(pytester):
    folder = _project(pytester)
    result = _run(pytester)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*33 golden files missing in golden/test_clay/test_clay/clay/*",
                                 "*pytest --update-golden*"])
    assert not folder.exists()  # a plain run writes nothing

    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    names = sorted(p.name for p in (folder / "clay").iterdir())
    assert names == sorted(f"{p}.{m}.{kind}" for p in ("depth", "forward", "gbuffer", "material")
                           for m in ("static", "skinned", "instanced")
                           for kind in ("vs.hlsl", "ps.hlsl", "json")
                           if (p, kind) != ("depth", "ps.hlsl"))  # depth-only: no pixel shader
    generated = (folder / "clay" / "material.static.ps.hlsl").read_text()
    assert "float3(0.8, 0.45, 0.3)" in generated
    assert "../surfaces/clay.surf.hlsl" in generated  # named relative to the test's folder
    assert str(pytester.path) not in generated
    assert (folder / "ball.color.png").is_file()
    _run(pytester).assert_outcomes(passed=1)


def test_a_changed_surface_fails_with_a_unified_diff(pytester):
    _project(pytester)
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    _edit(pytester.path / "surfaces" / "clay.surf.hlsl", "0.8, 0.45", "0.7, 0.45")
    result = _run(pytester)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines([
        "*generated shaders do not match their golden files:*",
        "--- golden/test_clay/test_clay/clay/material.instanced.json (golden)",
        "+++ material.instanced.json (generated)",
    ])
    result.stdout.fnmatch_lines(["-    output.diffuse = float3(0.8, 0.45, 0.3);",
                                 "+    output.diffuse = float3(0.7, 0.45, 0.3);"])
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    _run(pytester).assert_outcomes(passed=1)


def test_a_changed_image_fails_by_the_stated_metric(pytester):
    folder = _project(pytester)
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    _edit(pytester.path / "scenes" / "ball.toml", "color = [1, 1, 1]", "color = [0.6, 1, 1]")
    result = _run(pytester)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines([
        "image differs from golden/test_clay/test_clay/ball.color.png (8-bit sRGB levels): "
        "largest * (allowed 3), mean * (allowed 1.0), * pixels beyond 3",
        "  this render: *ball.color.png", "  difference x16: *diff.ball.color.png"])
    # a tolerance wide enough for the change passes, and the golden image is untouched
    _edit(pytester.path / "tests" / "test_clay.py", '"../scenes/ball.toml")',
          '"../scenes/ball.toml", tolerance=(255, 255))')
    before = (folder / "ball.color.png").read_bytes()
    _run(pytester).assert_outcomes(passed=1)
    assert (folder / "ball.color.png").read_bytes() == before


def test_hdr_goldens_compare_the_linear_data_by_relative_rmse(pytester):
    folder = _project(pytester, """\
def test_clay(shader_golden):
    depth = shader_golden.render("../scenes/ball.toml", aov="depth", hdr=True)
    assert depth.shape == (48, 64, 1) and depth.max() > 1
    shader_golden.render("../scenes/ball.toml", aov="light", hdr=True)
""")
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    assert sorted(p.name for p in folder.iterdir()) == ["ball.depth.exr", "ball.light.exr"]
    _run(pytester).assert_outcomes(passed=1)
    _edit(pytester.path / "scenes" / "ball.toml", "color = [1, 1, 1]", "color = [1, 1, 1.02]")
    result = _run(pytester)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines([
        "render differs from golden/test_clay/test_clay/ball.light.exr (linear light): "
        "relative RMSE * (allowed 0.001), largest absolute difference *",
        "  this render: *ball.light.exr"])
    _edit(pytester.path / "tests" / "test_clay.py", 'aov="light", hdr=True)',
          'aov="light", hdr=True, tolerance=0.05)')
    _run(pytester).assert_outcomes(passed=1)


def test_targets_select_files_and_stale_goldens_fail_until_updated(pytester):
    folder = _project(pytester, """\
def test_clay(shader_golden):
    files = shader_golden.build("../surfaces/clay.surf.hlsl", passes=["gbuffer"],
                                meshes=["static"], targets=("hlsl", "glsl"))
    assert "gbuffer.static.ps.glsl" in files
""")
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    assert sorted(p.name for p in (folder / "clay").iterdir()) == [
        "gbuffer.static.json", "gbuffer.static.ps.glsl", "gbuffer.static.ps.hlsl",
        "gbuffer.static.vs.glsl", "gbuffer.static.vs.hlsl"]
    test = pytester.path / "tests" / "test_clay.py"
    _edit(test, 'targets=("hlsl", "glsl")', 'targets=("hlsl",)')
    _edit(test, '    assert "gbuffer.static.ps.glsl" in files\n', "")
    result = _run(pytester)
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*golden files no variant produces any more: "
                                 "gbuffer.static.ps.glsl, gbuffer.static.vs.glsl*"])
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    assert not (folder / "clay" / "gbuffer.static.ps.glsl").exists()
    _run(pytester).assert_outcomes(passed=1)


def test_a_golden_no_call_compares_any_more_fails_at_teardown(pytester):
    folder = _project(pytester)
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    _edit(pytester.path / "tests" / "test_clay.py", SCENE_CALL, "")
    result = _run(pytester)
    result.assert_outcomes(passed=1, errors=1)
    result.stdout.fnmatch_lines(["*golden entries no call of this test compares any more: "
                                 "ball.color.png*"])
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    assert sorted(p.name for p in folder.iterdir()) == ["clay"]


def test_errors_in_the_surface_or_the_call_are_clear_failures(pytester):
    _project(pytester, """\
import pytest

def test_broken(shader_golden):
    shader_golden.build("../surfaces/clay.surf.hlsl", meshes=["rigid"])

def test_typo(shader_golden):
    shader_golden.build("../surfaces/typo.surf.hlsl")
""")
    (pytester.path / "surfaces" / "typo.surf.hlsl").write_text(
        CLAY.replace("output.normal = input.normal;", "output.normal = input.normall;"))
    result = _run(pytester)
    result.assert_outcomes(failed=2)
    result.stdout.fnmatch_lines([
        "*shader_golden.build: unknown mesh type 'rigid'; known: static, skinned, instanced*"])
    result.stdout.fnmatch_lines(["*shader_golden.build: ../surfaces/typo.surf.hlsl does "
                                 "not compile:*",
                                 "../surfaces/typo.surf.hlsl:*:*: error: *normall*"])
    assert "Traceback" not in result.stdout.str()


def test_compiler_warnings_show_in_the_warnings_summary(pytester):
    _project(pytester, """\
def test_clay(shader_golden):
    shader_golden.build("../surfaces/glass.surf.hlsl", passes=["forward", "gbuffer"],
                        meshes=["static"])
""")
    (pytester.path / "surfaces" / "glass.surf.hlsl").write_text(
        CLAY.replace("opaque;", "transparent;"))
    result = _run(pytester, "--update-golden")
    result.assert_outcomes(passed=1, warnings=1)
    result.stdout.fnmatch_lines(["*UserWarning: shader_golden.build: ../surfaces/glass.surf.hlsl:",
                                 "*warning: pass 'gbuffer' does not apply to transparent*"])


def test_a_project_conftest_with_its_own_update_golden_option_coexists(pytester):
    _project(pytester)
    pytester.makeconftest("""\
import contextlib

def pytest_addoption(parser):
    with contextlib.suppress(ValueError):
        parser.addoption("--update-golden", action="store_true")
""")
    _run(pytester, "--update-golden").assert_outcomes(passed=1)
    _run(pytester).assert_outcomes(passed=1)
