"""The numerical stress suite: every renderer (and AO method) over the scenes of
tests/scenes/stress/ -- degenerate triangles, scales 1e-3..1e4 and 0, grazing angles, a
near/far ratio of 1e8, lights 1e-4 and 1e5 times the usual, an empty scene, a camera
inside objects -- and every target and AOV of each frame finite (what `--check-finite`
scans, plus each AOV's float data as `-o out.exr` writes it).

Table-driven: a renderer joins the suite by one line in RENDERS (its registry name and
options); a scene by one file in the folder.  64x64 pixels keep it to seconds.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

from shadergen.cli.main import main
from shadergen.render.core.aov_data import aov_data
from shadergen.render.core.finite import non_finite
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.registry import RENDERERS

STRESS = ROOT / "tests" / "scenes" / "stress"
SCENES = sorted(p.stem for p in STRESS.glob("*.toml"))
SIZE = (64, 64)

# (renderer name, its options): the AO methods cover both kernels, all three chains
# (nearest, blurred, bilaterally upsampled), the exact acos and the sqrt polynomial.
RENDERS: list[tuple[str, dict]] = [
    ("light-pre-pass", {"ao": "none"}),
    ("light-pre-pass", {"ao": "exact"}),
    ("light-pre-pass", {"ao": "poly-normals-blur"}),
    ("light-pre-pass", {"ao": "gtao-raw"}),
    ("light-pre-pass", {"ao": "none", "gi": "vct", "voxels": 16}),
    ("forward", {"ao": "none"}),
    ("forward", {"ao": "gtao"}),
]


def _label(render: tuple[str, dict]) -> str:
    name, options = render
    return name + "".join(f"-{v}" for v in options.values())


def test_the_suite_covers_what_the_issue_lists():
    assert set(SCENES) == {"degenerate", "scales", "grazing", "near_far", "lights_dim",
                           "lights_bright", "empty", "inside"}
    assert {name for name, _ in RENDERS} >= {"light-pre-pass", "forward"}


@pytest.mark.parametrize("render", RENDERS, ids=_label)
@pytest.mark.parametrize("scene_name", SCENES)
def test_every_target_and_aov_is_finite(scene_name, render):
    name, options = render
    info = RENDERERS.lookup(name)
    scene = load_render_scene(STRESS / f"{scene_name}.toml")
    renderer = info.create(scene, SIZE, None, options)
    with np.errstate(all="ignore"):  # a warning is no failure; a NaN or Inf that stays is
        frame = renderer.render()
    assert [f.message() for f in non_finite(frame, info.name)] == []
    for aov in info.aovs:
        data = aov_data(frame, aov, renderer.camera.proj)
        assert np.isfinite(data).all(), f"AOV {aov} of {scene_name}"


def test_the_empty_scene_is_its_background(tmp_path):
    out = tmp_path / "empty.npy"
    assert main(["render", "lpp", "--scene", str(STRESS / "empty.toml"), "-o", str(out),
                 "--size", "16x8", "--check-finite", "-q"]) == 0
    np.testing.assert_allclose(np.load(out), np.broadcast_to([0.2, 0.3, 0.4], (8, 16, 3)),
                               atol=1e-6)


def test_a_zero_scale_draws_nothing(tmp_path):
    """Scaled by 0 (or flattened by one zero component) an object has no inverse: it is
    left out, so the frame equals the frame without it."""
    base = (ROOT / "samples" / "scenes" / "tiny.toml").read_text(encoding="utf-8").replace(
        '"../', f'"{(ROOT / "samples").as_posix()}/').replace(
        'include_dirs = [".."]', f'include_dirs = ["{(ROOT / "samples").as_posix()}"]')
    extra = ('\n[[object]]\nsurface = "{s}/seed.surf.hlsl"\nmesh = "static"\n'
             'geometry = "box"\nscale = {scale}\n').replace("{s}", (ROOT / "samples").as_posix())
    frames = []
    for number, text in enumerate([base, base + extra.replace("{scale}", "0.0"),
                                   base + extra.replace("{scale}", "[2.0, 0.0, 2.0]")]):
        path = tmp_path / f"scene{number}.toml"
        path.write_text(text, encoding="utf-8")
        scene = load_render_scene(path)
        frames.append(RENDERERS.lookup("lpp").create(scene, (32, 24), None, {}).render())
    assert len(load_render_scene(tmp_path / "scene1.toml").objects) == 3
    for frame in frames[1:]:
        np.testing.assert_array_equal(frame.color, frames[0].color)


@pytest.mark.parametrize("text, key", [
    ("scale = inf", "'scale' must be finite"),
    ("rotation = [0.0, nan, 0.0]", "'rotation' must be finite"),
])
def test_non_finite_numbers_are_located_diagnostics(tmp_path, capsys, text, key):
    scene = (STRESS / "empty.toml").read_text(encoding="utf-8") + (
        f'\n[[object]]\nsurface = "{(STRESS / "raw.surf.hlsl").as_posix()}"\nmesh = "static"\n'
        f"{text}\n")
    path = tmp_path / "bad.toml"
    path.write_text(scene, encoding="utf-8")
    assert main(["render", "lpp", "--scene", str(path), "-o", str(tmp_path / "x.png"),
                 "-q"]) == 1
    err = capsys.readouterr().err
    assert f"bad.toml:{scene.count(chr(10))}:" in err and key in err


def test_a_camera_looking_at_itself_is_a_diagnostic(tmp_path, capsys):
    text = (STRESS / "empty.toml").read_text(encoding="utf-8").replace(
        "target = [0.0, 0.0, 0.0]", "target = [0.0, 1.0, -3.0]")
    path = tmp_path / "eye.toml"
    path.write_text(text, encoding="utf-8")
    assert main(["render", "forward", "--scene", str(path), "-o", str(tmp_path / "x.png"),
                 "-q"]) == 1
    assert "'target' must differ from 'position'" in capsys.readouterr().err


def test_an_empty_scene_builds_nothing(tmp_path):
    import json

    assert main(["build", "--scene", str(STRESS / "empty.toml"), "-o", str(tmp_path), "-q"]) == 0
    assert json.loads((tmp_path / "shadergen-manifest.json").read_text())["variants"] == []
