"""The light pre-pass reference renderer: images, intermediates, materials, diagnostics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT
from PIL import Image

from shadergen.cli.main import main
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.forward.renderer import Forward
from shadergen.render.lpp.renderer import AOVS, LightPrePass

SCENES = ROOT / "samples" / "scenes"
GOLDEN = ROOT / "tests" / "golden" / "images"
# llvmpipe is deterministic; the tolerance allows another rasterizer's rounding of a
# few edge pixels, in 8-bit sRGB: at most 3 levels anywhere, 1 level on average.
MAX_LEVELS, MEAN_LEVELS = 3, 1.0


def _frame(name: str, size=(64, 48), forward: bool = False):
    renderer = (Forward if forward else LightPrePass)(load_render_scene(SCENES / f"{name}.toml"),
                                                      size)
    return renderer.render()


@pytest.mark.parametrize("aov", AOVS)
def test_tiny_scene_matches_its_golden_image(aov, request):
    image = _frame("tiny").image(aov)
    path = GOLDEN / f"tiny_{aov}.png"
    if request.config.getoption("--update-golden"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        Image.fromarray(image).save(path)
        return
    assert path.exists(), f"{path} is missing: run pytest --update-golden and look at it"
    expected = np.asarray(Image.open(path).convert("RGB")).astype(int)
    difference = np.abs(image.astype(int) - expected)
    assert difference.max() <= MAX_LEVELS and difference.mean() <= MEAN_LEVELS, \
        (difference.max(), difference.mean())


@pytest.mark.parametrize("scene", ["tiny", "room"])
def test_no_nan_or_inf_in_any_target(scene):
    frame = _frame(scene)
    assert np.isfinite(frame.color).all()
    for name, target in frame.targets.items():
        assert np.isfinite(target).all(), name
    covered = frame.targets["depth"] < 1.0
    assert covered.mean() > 0.3  # the scene is on screen
    assert frame.renderer


def _materials() -> list[Path]:
    surfaces = set()
    for scene_path in SCENES.glob("*.toml"):
        surfaces |= {o.surface.resolve() for o in load_render_scene(scene_path).objects}
    return sorted(surfaces)


@pytest.mark.parametrize("surface", _materials(), ids=lambda p: p.name)
def test_every_material_renders_with_every_mesh_type(surface, tmp_path):
    for mesh in ("static", "skinned", "instanced"):
        scene = tmp_path / f"{mesh}.toml"
        scene.write_text(f"""
include_dirs = ["{(ROOT / 'samples').as_posix()}"]
[camera]
position = [0, 1, -3]
target = [0, 0.3, 0]
[[light]]
type = "directional"
direction = [0.3, -1, 0.5]
shadow = true
[[object]]
surface = "{surface.as_posix()}"
mesh = "{mesh}"
geometry = "sphere"
bend = 20
instances = [[-0.5, 0.3, 0], [0.5, 0.3, 0]]
""")
        frame = LightPrePass(load_render_scene(scene), (40, 30)).render()
        assert np.isfinite(frame.color).all(), (surface.name, mesh)
        drawn = np.any(frame.color[..., :3] != 0.0, axis=-1)  # transparent ones too
        assert drawn.sum() > 20, (surface.name, mesh)


def test_light_pre_pass_and_forward_agree():
    """Default lighting: stated tolerance 1e-4 in linear HDR (measured: 3e-6)."""
    scene = load_render_scene(ROOT / "tests" / "scenes" / "compare.toml")
    lpp, forward = LightPrePass(scene, (96, 72)).render(), Forward(scene, (96, 72)).render()
    assert np.abs(lpp.color[..., :3] - forward.color[..., :3]).max() <= 1e-4


def test_light_pre_pass_and_forward_agree_with_a_point_light_too():
    """The built-in forward lighting lights with every light: a white sun and a grey point
    light agree within 1e-4 in linear HDR (measured: 3e-6), occlusion included.  Grey
    lights, as the light pre-pass keeps one specular intensity (the colour's luminance)
    where forward tints the highlight with the light's colour: coloured lights differ in
    highlights only."""
    scene = load_render_scene(ROOT / "tests" / "scenes" / "compare_lights.toml")
    lpp, forward = LightPrePass(scene, (96, 72)).render(), Forward(scene, (96, 72)).render()
    assert np.abs(lpp.color[..., :3] - forward.color[..., :3]).max() <= 1e-4
    scene.lights = [light for light in scene.lights if light.kind == "directional"]
    sun_only = Forward(scene, (96, 72)).render().color[..., :3]
    assert (forward.color[..., 0] - sun_only[..., 0] > 0.1).mean() > 0.05  # the point light


def test_shadows_darken_what_they_cover():
    scene = load_render_scene(SCENES / "tiny.toml")
    lit = LightPrePass(scene, (64, 48)).render().targets["light"]
    scene.lights[0].shadow = False
    unshadowed = LightPrePass(scene, (64, 48)).render().targets["light"]
    assert (lit[..., :3] <= unshadowed[..., :3] + 1e-6).all()
    assert (lit[..., 0] < unshadowed[..., 0] - 0.1).sum() > 10


def test_render_command_writes_every_aov(tmp_path):
    for aov in AOVS:
        out = tmp_path / f"{aov}.png"
        assert main(["render", "lpp", "--scene", str(SCENES / "tiny.toml"), "-o", str(out),
                     "--size", "48x32", "--aov", aov, "-q"]) == 0
        assert Image.open(out).size == (48, 32)
    assert main(["render", "forward", "--scene", str(SCENES / "tiny.toml"), "-o",
                 str(tmp_path / "f.png"), "--size", "48x32", "-q"]) == 0


@pytest.mark.parametrize(("text", "message"), [
    ('[camera]\nposition = [0, 1, -3]\ntarget = [0, 0, 0]\nzoom = 2\n',
     "unknown key 'zoom' in [camera]"),
    ('[camera]\nposition = [0, 1]\ntarget = [0, 0, 0]\n',
     "'position' must be a list of 3 numbers"),
    ('[camera]\nposition = [0, 1, -3]\ntarget = [0, 0, 0]\nfov = 500\n',
     "'fov' = 500 is out of range"),
    ('[camera]\nposition = [0, 1, -3]\ntarget = [0, 0, 0]\n[[object]]\n'
     'surface = "nope.surf.hlsl"\nmesh = "static"\n', "no such surface file: 'nope.surf.hlsl'"),
    ('[camera]\nposition = [0, 1, -3]\ntarget = [0, 0, 0]\n[[light]]\ntype = "spot"\n',
     'needs type = "directional" or "point"'),
])
def test_bad_scene_files_are_diagnostics(text, message, tmp_path, capsys):
    scene = tmp_path / "bad.toml"
    scene.write_text(text)
    assert main(["render", "lpp", "--scene", str(scene), "-o", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{scene}:") and message in err, err
    assert "Traceback" not in err and not (tmp_path / "x.png").exists()


def test_obj_meshes_and_png_textures(tmp_path):
    (tmp_path / "quad.obj").write_text(
        "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
        "vn 0 1 0\nf 1/1/1 4/4/1 3/3/1 2/2/1\n")
    Image.fromarray(np.full((4, 4, 3), (255, 0, 0), np.uint8)).save(tmp_path / "red.png")
    (tmp_path / "scene.toml").write_text(f"""
[camera]
position = [0, 2, -2]
target = [0, 0, 0]
[[light]]
type = "point"
position = [0, 1, 0]
range = 4
[[object]]
surface = "{(ROOT / 'samples' / 'seed.surf.hlsl').as_posix()}"
mesh = "static"
geometry = "quad.obj"
textures = {{ diffuseTex = "red.png" }}
""")
    frame = LightPrePass(load_render_scene(tmp_path / "scene.toml"), (32, 24)).render()
    albedo = frame.targets["albedo"]
    covered = frame.targets["depth"] < 1.0
    assert covered.sum() > 50
    assert np.allclose(albedo[covered][:, :3], [1.0, 0.0, 0.0], atol=1e-3)
