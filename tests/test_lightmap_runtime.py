"""Baked lightmaps at run time: the passes' SH evaluation against sh.py, and
`shadergen render lpp|forward --gi lightmap --lightmaps DIR`."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT

from shadergen.cli.main import main
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.lightmap import sh
from shadergen.render.registry import RENDERERS

TINY = ROOT / "samples" / "scenes" / "tiny.toml"
SIZE = (64, 48)
# One radiance field for every texel of every chart (fp16-exact), a strong lobe per channel
COEFFICIENTS = np.array([[1.0, 0.5, 0.75, -0.25], [0.5, -0.25, 0.375, 0.125],
                         [0.25, 0.0, -0.1875, 0.1875]])


def _white_scene(tmp_path):
    """tiny.toml with every object the seed surface, white: albedo 1 everywhere."""
    text = TINY.read_text().replace("../emissive.surf.hlsl", "../seed.surf.hlsl")
    text = text.replace('"checker"', '"white"').replace('"noise"', '"white"')
    text = text.replace('include_dirs = [".."]', f'include_dirs = ["{TINY.parent.parent}"]')
    text = text.replace('"../seed.surf.hlsl"', f'"{TINY.parent.parent / "seed.surf.hlsl"}"')
    path = tmp_path / "white.toml"
    path.write_text(text)
    return path


def _uniform_bake(folder, scene, resolution=4):
    """A bake folder whose every chart holds COEFFICIENTS (store.py's format)."""
    folder.mkdir()
    charts = []
    for obj in scene.objects:
        files = {}
        for channel, name in enumerate("rgb"):
            texels = np.broadcast_to(COEFFICIENTS[channel], (resolution, resolution, 4))
            np.save(folder / f"{obj.key}.sh_{name}.npy", texels.astype("<f2"))
            files[name] = f"{obj.key}.sh_{name}.npy"
        charts.append({"name": obj.key, "object": obj.key, "surface": obj.surface.name,
                       "instance": None, "textures": files})
    (folder / "index.json").write_text(json.dumps(
        {"format": "shadergen-lightmap-1", "resolution": resolution, "charts": charts}))
    return folder


@pytest.fixture(scope="module")
def white(tmp_path_factory):
    base = tmp_path_factory.mktemp("white")
    path = _white_scene(base)
    return path, _uniform_bake(base / "maps", load_render_scene(path))


def _frame(path, **options):
    scene = load_render_scene(path)
    return RENDERERS.get("lpp").create(scene, SIZE, options=options).render()


@pytest.mark.parametrize("method", sh.RECONSTRUCTIONS)
def test_material_pass_adds_albedo_times_the_reconstructed_irradiance(white, method):
    """lit - unlit = albedo (1) x E(n) for the G-buffer's normal, as sh.irradiance says."""
    path, maps = white
    lit = _frame(path, gi="lightmap", lightmaps=str(maps), sh_reconstruction=method)
    plain = _frame(path, gi="none")
    covered = lit.targets["depth"] < 1.0
    normal = lit.targets["gbuffer"][..., :3] * 2.0 - 1.0
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-9)
    expected = np.maximum(sh.irradiance(np.broadcast_to(COEFFICIENTS, normal.shape[:2] + (3, 4)),
                                        normal, method), 0.0)
    # the lightmapped frame has no ambient term: take the plain frame's out of it
    ambient = np.asarray(load_render_scene(path).ambient)
    direct = plain.color[..., :3] - ambient * plain.targets["albedo"][..., :3]
    indirect = lit.color[..., :3] - direct
    error = np.abs(indirect - expected)[covered]
    assert covered.sum() > 1000
    assert np.percentile(error, 99) < 2e-3 * expected[covered].max()
    assert np.allclose(lit.targets["albedo"], plain.targets["albedo"], atol=1e-6)


def test_reconstructions_differ_where_the_light_is_directional(white):
    path, maps = white
    frames = {m: _frame(path, gi="lightmap", lightmaps=str(maps), sh_reconstruction=m).color
              for m in ("linear", "zh3")}
    assert np.abs(frames["linear"] - frames["zh3"]).max() > 0.01


def test_render_commands_draw_a_baked_lightmap(tmp_path):
    maps = tmp_path / "maps"
    assert main(["bake", "lightmap", "--scene", str(TINY), "-o", str(maps), "--resolution", "8",
                 "--photons", "4000", "--gather", "4", "-j", "1", "-q"]) == 0
    images = {}
    for renderer, gi in (("lpp", "none"), ("lpp", "lightmap"), ("forward", "lightmap")):
        out = tmp_path / f"{renderer}_{gi}.npy"
        assert main(["render", renderer, "--scene", str(TINY), "-o", str(out), "--size", "48x32",
                     "--gi", gi, "--lightmaps", str(maps), "--check-finite", "-q"]) == 0
        images[renderer, gi] = np.load(out)
    assert not np.allclose(images["lpp", "none"], images["lpp", "lightmap"])
    assert np.abs(images["forward", "lightmap"]).max() > 0


def test_render_reports_missing_or_foreign_lightmaps(tmp_path, white, capsys):
    path, maps = white
    assert main(["render", "lpp", "--scene", str(TINY), "-o", str(tmp_path / "a.png"),
                 "--gi", "lightmap"]) == 1
    assert "--gi lightmap needs --lightmaps DIR" in capsys.readouterr().err
    assert main(["render", "lpp", "--scene", str(TINY), "-o", str(tmp_path / "b.png"),
                 "--gi", "lightmap", "--lightmaps", str(tmp_path)]) == 1
    assert "no index.json there" in capsys.readouterr().err
    index = json.loads((maps / "index.json").read_text())
    index["charts"][0]["object"] = "object9"
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    for f in maps.iterdir():
        (foreign / f.name).write_bytes(f.read_bytes())
    (foreign / "index.json").write_text(json.dumps(index))
    assert main(["render", "forward", "--scene", str(path), "-o", str(tmp_path / "c.png"),
                 "--gi", "lightmap", "--lightmaps", str(foreign)]) == 1
    err = capsys.readouterr().err
    assert "object9" in err and "Traceback" not in err
    assert not any((tmp_path / n).exists() for n in ("a.png", "b.png", "c.png"))


def test_bench_lightmap_render_times_every_reconstruction_side_by_side(white):
    import argparse

    from shadergen.bench.lightmap_render import BENCHMARK, COLUMNS

    path, maps = white
    parser = argparse.ArgumentParser()
    BENCHMARK.add_arguments(parser)
    result = BENCHMARK.run(parser.parse_args(["--scene", str(path), "--bake", str(maps),
                                              "--size", "32x24", "--rounds", "1"]))
    assert [r["reconstruction"] for r in result.rows] == [None, *sh.RECONSTRUCTIONS]
    for row in result.rows:
        assert set(row) == set(COLUMNS) and row["material_ms"] > 0
    assert result.rows[1]["rel_diff_vs_linear"] == 0.0
    assert result.rows[3]["rel_diff_vs_linear"] > 0.0 and result.rows[3]["mean_indirect"] > 0
