"""`shadergen render --check-finite`: every target scanned in pass order, the first bad
pixel named, nothing written, exit 1; a finite frame renders as usual."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import ROOT

from shadergen.cli.main import main
from shadergen.render.core.finite import non_finite, targets_in_order
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.lpp.renderer import LightPrePass

TINY = ROOT / "samples" / "scenes" / "tiny.toml"


def _frame(**targets):
    shape = (6, 8)
    arrays = {"gbuffer": np.zeros((*shape, 4)), "depth": np.ones(shape),
              "light": np.zeros((*shape, 4)), "albedo": np.zeros((*shape, 4))}
    arrays.update(targets)
    return SimpleNamespace(color=arrays.pop("color", np.zeros((*shape, 4))), targets=arrays)


def test_the_first_bad_pixel_of_each_target_in_pass_order():
    gbuffer = np.zeros((6, 8, 4))
    gbuffer[2, 5, 1] = np.nan
    gbuffer[4, 0, 0] = np.inf   # later in row order: not the first
    color = np.zeros((6, 8, 4))
    color[0, 0, 3] = -np.inf
    found = non_finite(_frame(gbuffer=gbuffer, color=color), "light-pre-pass")
    assert [(f.target, f.pass_name) for f in found] == [
        ("gbuffer", "gbuffer"), ("color", "material + forward (transparent)")]
    first = found[0]
    assert (first.x, first.y, first.channel, first.count) == (5, 2, 1, 2)
    assert np.isnan(first.value)
    assert "target 'gbuffer' (pass: gbuffer)" in first.message()
    assert "at pixel x=5 y=2, channel 1" in first.message()
    assert found[1].value == -np.inf


def test_shadow_map_depth_and_unlisted_targets_are_scanned_too():
    depth = np.ones((6, 8))
    depth[3, 7] = np.nan
    shadow = np.ones((16, 16))
    shadow[15, 2] = np.nan
    frame = _frame(depth=depth, bloom=np.full((6, 8), np.inf), shadow=shadow)
    assert [t for t, _, _ in targets_in_order(frame, "light-pre-pass")] == [
        "shadow", "gbuffer", "depth", "light", "color", "albedo", "bloom"]
    found = non_finite(frame, "light-pre-pass")
    assert [(f.target, f.pass_name, f.x, f.y, f.channel) for f in found] == [
        ("shadow", "depth (shadow map)", 2, 15, None), ("depth", "gbuffer", 7, 3, None),
        ("bloom", "unnamed", 0, 0, None)]
    assert non_finite(_frame(), "light-pre-pass") == []


@pytest.fixture(scope="module")
def hot_scene(tmp_path_factory):
    """The tiny scene with a sun of 1e39 (past float32): its light buffer overflows."""
    text = TINY.read_text(encoding="utf-8").replace("color = [1.0, 0.95, 0.9]",
                                                    "color = [1e39, 1.0, 1.0]")
    text = text.replace('"../', f'"{(ROOT / "samples").as_posix()}/').replace(
        'include_dirs = [".."]', f'include_dirs = ["{(ROOT / "samples").as_posix()}"]')
    path = tmp_path_factory.mktemp("finite") / "hot.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_an_overflowing_light_is_named_with_its_pass_and_nothing_is_written(hot_scene, tmp_path,
                                                                           capsys):
    out = tmp_path / "hot.exr"
    assert main(["render", "lpp", "--scene", str(hot_scene), "-o", str(out), "--size", "32x24",
                 "--check-finite", "-q"]) == 1
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if "--check-finite" in line]
    assert "target 'light' (pass: light accumulation)" in lines[0]  # the first pass that failed
    assert "target 'color'" in lines[1]
    assert "RuntimeWarning" not in err
    assert "target 'shadow'" not in err  # the shadow map holds depth only: finite
    assert not out.exists() and list(tmp_path.iterdir()) == []
    # the pixel named is the light buffer's first non-finite one, rows top to bottom
    with np.errstate(all="ignore"):
        light = LightPrePass(load_render_scene(hot_scene), (32, 24)).render().targets["light"]
    bad = ~np.isfinite(light).all(axis=-1)
    y, x = np.argwhere(bad)[0]
    assert f"at pixel x={x} y={y}" in lines[0]
    assert np.isfinite(light.reshape(-1, 4)[: y * 32 + x]).all()


def test_the_forward_renderer_is_checked_and_a_finite_frame_is_written(hot_scene, tmp_path,
                                                                      capsys):
    assert main(["render", "forward", "--scene", str(hot_scene), "-o", str(tmp_path / "f.png"),
                 "--size", "32x24", "--check-finite", "-q"]) == 1
    assert "target 'color' (pass: forward)" in capsys.readouterr().err
    out = tmp_path / "tiny.png"
    assert main(["render", "lpp", "--scene", str(TINY), "-o", str(out), "--size", "32x24",
                 "--check-finite", "-q"]) == 0
    assert out.is_file()
