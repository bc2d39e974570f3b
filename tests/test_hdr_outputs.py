"""HDR outputs of `shadergen render`: .exr and .npy hold each AOV's stated linear data.

A known-answer scene: a white plane facing the camera 3 units away, lit head-on by a
sun 10 times brighter than white, ambient 0.5.  Every AOV then has an exact value in
the middle of the plane that an 8-bit PNG could not hold (light and colour 10.5).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import ROOT

from shadergen.cli.main import main
from shadergen.render.core.aov_data import AOV_DATA, aov_data, aov_layout
from shadergen.render.core.image_io import read_float, read_png, write_float
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.lpp.renderer import AOVS, LightPrePass
from shadergen.util.atomic import replacing

SIZE = (48, 36)
SCENE = f"""
include_dirs = ["{(ROOT / 'samples').as_posix()}"]
ambient = [0.5, 0.5, 0.5]
[camera]
position = [0, 0, -3]
target = [0, 0, 0]
fov = 55
near = 0.1
far = 20
[[light]]
type = "directional"
direction = [0, 0, 1]
color = [10, 10, 10]
shadow = false
[[object]]
surface = "{(ROOT / 'samples' / 'seed.surf.hlsl').as_posix()}"
mesh = "static"
geometry = "plane"
scale = 2.0
rotation = [-90, 0, 0]
textures = {{ diffuseTex = "white" }}
"""
# The plane's middle: away from its silhouette, where bilinear light-buffer reads mix in 0.
MIDDLE = (slice(12, 24), slice(16, 32))
EXPECTED = {"color": [10.5] * 3, "normal": [0, 0, -1], "depth": [3.0],
            "light": [10.5] * 3, "albedo": [1.0] * 3, "ao": [1.0],  # no AO in the scene
            "indirect": [0.0] * 3, "voxels": [0.0] * 3}  # nor GI (render/vct)


@pytest.fixture(scope="module")
def plane(tmp_path_factory):
    path = tmp_path_factory.mktemp("hdr") / "plane.toml"
    path.write_text(SCENE, encoding="utf-8")
    renderer = LightPrePass(load_render_scene(path), SIZE)
    return path, renderer.render(), renderer.camera.proj


def test_every_aov_has_its_stated_layout_and_known_value(plane):
    _, frame, proj = plane
    assert set(AOV_DATA) == set(AOVS)
    for aov in AOVS:
        data = aov_data(frame, aov, proj)
        assert data.dtype == np.float32
        assert data.shape == (*SIZE[::-1], len(AOV_DATA[aov].channels)), aov
        assert np.isfinite(data).all(), aov
        middle = data[MIDDLE].reshape(-1, data.shape[-1])[:, :3]
        assert np.abs(middle - EXPECTED[aov]).max() < 1e-3, (aov, middle.min(0), middle.max(0))


def test_depth_is_view_space_z_and_zero_off_the_plane(plane):
    _, frame, proj = plane
    depth = aov_data(frame, "depth", proj)[..., 0]
    covered = frame.targets["depth"] < 1.0
    assert 0.2 < covered.mean() < 0.9  # the plane and the background are both on screen
    # a flat plane facing the camera: one view depth everywhere, though its corners are
    # farther from the eye (sqrt(11) against 3) -- depth is not the distance
    assert np.abs(depth[covered] - 3.0).max() < 1e-3
    assert (depth[~covered] == 0).all()


def test_light_specular_channel_is_kept(plane):
    _, frame, proj = plane
    light = aov_data(frame, "light", proj)
    assert light.shape[-1] == 4
    np.testing.assert_array_equal(light[..., 3], np.where(frame.targets["depth"] < 1.0,
                                                          frame.targets["light"][..., 3], 0))


def test_cli_writes_exr_and_npy_with_the_same_data(plane, tmp_path):
    scene, frame, proj = plane
    for aov in ("color", "depth", "light"):
        outputs = {}
        for suffix in (".exr", ".npy"):
            out = tmp_path / f"{aov}{suffix}"
            assert main(["render", "lpp", "--scene", str(scene), "-o", str(out), "--aov", aov,
                         "--size", "48x36", "-q"]) == 0
            outputs[suffix] = read_float(out)
        (exr, names), (npy, _) = outputs[".exr"], outputs[".npy"]
        assert names == AOV_DATA[aov].channels
        np.testing.assert_array_equal(exr, npy)
        np.testing.assert_array_equal(exr, aov_data(frame, aov, proj))
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{a}{s}" for a in ("color", "depth", "light") for s in (".exr", ".npy"))


def test_png_stays_the_tone_mapped_picture_of_the_exr(plane, tmp_path):
    scene = plane[0]
    for suffix in (".png", ".exr"):
        assert main(["render", "forward", "--scene", str(scene), "-o",
                     str(tmp_path / f"c{suffix}"), "--size", "48x36", "-q"]) == 0
    linear, _ = read_float(tmp_path / "c.exr")
    assert linear.max() > 10  # unclipped HDR
    rgb = np.clip(linear / (1 + linear), 0, 1)
    srgb = np.where(rgb <= 0.0031308, rgb * 12.92, 1.055 * rgb ** (1 / 2.4) - 0.055)
    expected = (srgb * 255 + 0.5).astype(int)
    assert np.abs(read_png(tmp_path / "c.png").astype(int) - expected).max() <= 1


def test_unknown_format_is_a_usage_error_before_rendering(plane, tmp_path, capsys):
    out = tmp_path / "c.jpg"
    assert main(["render", "lpp", "--scene", str(plane[0]), "-o", str(out)]) == 2
    assert "unknown image format '.jpg'" in capsys.readouterr().err
    assert not out.exists()


def test_a_failed_write_leaves_no_file(tmp_path):
    out = tmp_path / "x.exr"
    with pytest.raises(ValueError):
        write_float(out, np.zeros((4, 4, 2)), ("R", "G", "B"))
    with pytest.raises(RuntimeError), replacing(out) as temporary:
        temporary.write_bytes(b"half")
        raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []


def test_a_renderers_own_aov_is_written_as_its_target_holds_it(plane):
    _, frame, proj = plane
    ao = np.linspace(0, 2, 36 * 48, dtype=np.float32).reshape(36, 48)  # not clipped to 1
    own = SimpleNamespace(color=frame.color, targets={**frame.targets, "ao": ao},
                          aovs={**frame.aovs, "ao": ("ao", "unit"),
                                "shadow-depth": ("depth", "depth")})
    assert aov_layout(own, "ao").channels == ("Y",)
    np.testing.assert_array_equal(aov_data(own, "ao", proj)[..., 0], ao)
    assert aov_layout(own, "shadow-depth").channels == ("Z",)
    np.testing.assert_array_equal(aov_data(own, "shadow-depth", proj),
                                  aov_data(frame, "depth", proj))
    with pytest.raises(ValueError, match="unknown AOV 'nope'"):
        aov_data(own, "nope", proj)


def test_the_ao_aov_is_the_ambient_visibility(tmp_path):
    out = tmp_path / "ao.npy"
    assert main(["render", "lpp", "--scene", str(ROOT / "samples" / "scenes" / "tiny.toml"),
                 "--ao", "exact", "--aov", "ao", "-o", str(out), "--size", "48x36", "-q",
                 "--check-finite"]) == 0
    ao, _ = read_float(out)
    assert ao.shape == (36, 48, 1)
    assert 0 <= ao.min() < 0.95 and ao.max() == 1.0  # occluded corners; open floor and sky
