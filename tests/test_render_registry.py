"""The renderer registry: one table behind `shadergen render`, the build's scene passes and
every renderer; the recipe "add a renderer" carried out with a toy one.

The toy draws only the generated `gbuffer` pass through the render core and shows the
packed normals: registering it is all it takes for the CLI to offer it (with its AOVs
and its option) and for `shadergen build --scene` to build exactly its passes.
"""

from __future__ import annotations

import json
import subprocess
import sys
from typing import Any

import numpy as np
import pytest
from conftest import ROOT
from PIL import Image

from shadergen.build.scene import load_scene
from shadergen.cli.main import main
from shadergen.codegen.passes import discover_passes
from shadergen.render.core.frame import Frame
from shadergen.render.core.renderer import SceneRenderer, release
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.registry import RENDERERS, RendererInfo, RendererOption
from shadergen.semantics.material_params import RENDER_TYPES
from shadergen.util.naming import MESH_TYPE_NAMES

TINY = ROOT / "samples" / "scenes" / "tiny.toml"


class Normals(SceneRenderer):
    """The toy: the gbuffer pass of every opaque and alpha-tested object, normals shown."""

    aovs = {"color": ("color", "hdr"), "depth": ("depth", "depth")}

    def render(self) -> Frame:
        keep: list[Any] = []
        try:
            gbuffer = self.targets([4], keep)
            self.draw_pass("gbuffer", self.camera, self.scene.objects, gbuffer.framebuffer)
            packed = gbuffer.color(0)
            color = np.zeros_like(packed)
            color[..., :3] = packed[..., :3] * self.options["exposure"]
            return self.frame(color, {"gbuffer": packed, "depth": gbuffer.depth_image()})
        finally:
            release(keep)


TOY = RendererInfo(
    name="normals", aliases=("toy",), summary="a toy: packed normals of the gbuffer pass",
    passes={"opaque": ("gbuffer",), "alphatest": ("gbuffer",)},
    aovs=("color", "depth"),
    options=(RendererOption("exposure", float, 1.0, "scale of the shown normals"),),
    factory=Normals)
Normals.info = TOY


@pytest.fixture
def toy():
    RENDERERS.register(TOY)
    yield TOY
    RENDERERS.unregister(TOY.name)


def test_the_registry_is_light():
    """Listing renderers (the CLI's --help, the build's scene) loads neither numpy nor GL."""
    code = ("import sys\nfrom shadergen.render.registry import RENDERERS\n"
            "import shadergen.cli.render\nRENDERERS.all()\n"
            "print(sorted({'numpy', 'moderngl'} & set(sys.modules)))\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, cwd=ROOT)
    assert run.stdout.strip() == "[]"


def test_every_renderer_declares_what_it_draws():
    known = set(discover_passes())
    for info in RENDERERS.all():
        assert set(info.passes) <= set(RENDER_TYPES), info.name
        assert {p for p in info.all_passes(True)} <= known, info.name
        renderer = info.renderer_class()
        assert renderer.info is info
        assert tuple(renderer.aovs) == info.aovs, info.name
    names = [n for r in RENDERERS.all() for n in (r.name, *r.aliases)]
    assert len(names) == len(set(names))
    assert RENDERERS.lookup("lpp") is RENDERERS.lookup("light-pre-pass")


def _scene_file(tmp_path, renderer: str, shadows: bool = True):
    path = tmp_path / "scene.toml"
    path.write_text(f"""
renderer = "{renderer}"
shadows = {str(shadows).lower()}
include_dirs = ["{(ROOT / 'samples').as_posix()}"]
[[object]]
surface = "{(ROOT / 'samples' / 'seed.surf.hlsl').as_posix()}"
mesh = "static"
[[object]]
surface = "{(ROOT / 'samples' / 'glass.surf.hlsl').as_posix()}"
mesh = "skinned"
""")
    return path


def test_scene_passes_come_from_the_registry(tmp_path, toy):
    by_name = {}
    for name in ("light-pre-pass", "lpp", "forward", "normals"):
        scene = load_scene(_scene_file(tmp_path, name), MESH_TYPE_NAMES, RENDERERS)
        by_name[name] = [scene.passes_for(t, scene.objects[0]) for t in RENDER_TYPES]
    assert by_name["lpp"] == by_name["light-pre-pass"] == [
        ["gbuffer", "material", "depth"], ["gbuffer", "material", "depth"], ["forward"]]
    assert by_name["normals"] == [["gbuffer"], ["gbuffer"], []]


def test_a_registered_renderer_is_a_build_and_render_choice(tmp_path, toy, monkeypatch,
                                                           capsys):
    monkeypatch.chdir(tmp_path)
    _scene_file(tmp_path, "toy")
    assert main(["build", "--scene", "scene.toml", "-o", "out", "-q"]) == 0
    manifest = json.loads((tmp_path / "out" / "shadergen-manifest.json").read_text())
    assert {(v["surface"], v["pass"], v["mesh"]) for v in manifest["variants"]} == \
        {("seed", "gbuffer", "static")}   # the transparent glass: no toy pass draws it
    for aov in TOY.aovs:
        out = tmp_path / f"{aov}.png"
        assert main(["render", "toy", "--scene", str(TINY), "-o", str(out), "--size", "48x32",
                     "--aov", aov, "--exposure", "0.5", "-q"]) == 0
        assert Image.open(out).size == (48, 32)
    with pytest.raises(SystemExit) as usage:   # not one of the toy's AOVs
        main(["render", "normals", "--scene", str(TINY), "-o", str(tmp_path / "x.png"),
              "--aov", "light"])
    assert usage.value.code == 2
    assert "invalid choice: 'light'" in capsys.readouterr().err
    (tmp_path / "scene.toml").write_text('renderer = "deferred"\n')
    assert main(["build", "--scene", "scene.toml", "-o", "out"]) == 1
    assert "must be one of: light-pre-pass, forward, normals" in capsys.readouterr().err


def test_the_toy_draws_through_the_core_what_the_light_pre_pass_draws(toy):
    """Same pass, same core, same inputs: the toy's G-buffer is the light pre-pass's."""
    scene = load_render_scene(TINY)
    frame = toy.create(scene, (48, 32), options={"exposure": 2.0}).render()
    lpp = RENDERERS.get("lpp").create(scene, (48, 32)).render()
    covered = frame.targets["depth"] < 1.0
    assert covered.mean() > 0.3
    np.testing.assert_array_equal(frame.targets["gbuffer"], lpp.targets["gbuffer"])
    np.testing.assert_array_equal(frame.targets["depth"], lpp.targets["depth"])
    np.testing.assert_allclose(frame.color[..., :3], 2.0 * lpp.targets["gbuffer"][..., :3])
    assert frame.image("depth").shape == (32, 48, 3)
    with pytest.raises(ValueError, match="no option"):
        toy.create(scene, (48, 32), options={"gain": 1.0})
