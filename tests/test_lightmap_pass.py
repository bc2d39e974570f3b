"""The `lightmap` pass: pass interpolants and vertex inputs in the generator, the pass's
GPU texels against the CPU rasterizer, and a bake from them."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, SAMPLES

from shadergen.cli.main import main
from shadergen.codegen.passes import load_pass
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.lightmap.bake import BakeSettings, bake
from shadergen.render.lightmap.gpu import gpu_texels
from shadergen.render.lightmap.raster import REACH, _closest
from shadergen.render.lightmap.scene import bake_scene
from shadergen.render.lightmap.texels import texels
from shadergen.util.diagnostics import CompileError

TINY_SCENE = ROOT / "samples" / "scenes" / "tiny.toml"
R = 32


@pytest.fixture(scope="module")
def tiny():
    render_scene = load_render_scene(TINY_SCENE)
    scene = bake_scene(render_scene)
    return render_scene, scene, texels(scene, R), gpu_texels(render_scene, scene, R)


def _by_texel(t, chart):
    mine = t.chart == chart
    return {(int(r), int(c)): k for k, r, c in
            zip(np.nonzero(mine)[0], t.row[mine], t.col[mine], strict=True)}


def test_gpu_texels_cover_what_the_cpu_rasterizer_covers(tiny):
    _, scene, cpu, gpu = tiny
    for chart in range(len(scene.charts)):
        assert set(_by_texel(cpu, chart)) == set(_by_texel(gpu, chart)), scene.charts[chart]


def test_gpu_texels_inside_a_triangle_match_the_cpu_rasterizer(tiny):
    """A texel whose centre a triangle covers: the same triangle, position and normal."""
    _, scene, cpu, gpu = tiny
    inside = 0
    for chart in range(len(scene.charts)):
        size = np.ptp(scene.triangles[scene.chart_of == chart].reshape(-1, 3), axis=0).max()
        g = _by_texel(gpu, chart)
        for (row, col), k in _by_texel(cpu, chart).items():
            uv = scene.uv[cpu.triangle[k]] * R - 0.5
            weights, gap = _closest(np.array([[col, row]], float), *uv)
            if gap[0] > 0.0 or weights.min() < 1e-3:
                continue  # on or near an edge: either neighbour may take it
            inside += 1
            j = g[(row, col)]
            assert gpu.triangle[j] == cpu.triangle[k]
            assert np.linalg.norm(gpu.position[j] - cpu.position[k]) < 1e-3 * size / R
            assert gpu.normal[j] @ cpu.normal[k] > 0.999
    assert inside > 2000


def test_gpu_skirt_texels_go_to_a_triangle_that_touches_them(tiny):
    """Conservative coverage: a texel outside every triangle takes one within half a texel
    diagonal, at a point of that triangle within about a texel of its closest point."""
    _, scene, _, gpu = tiny
    gaps = []
    for j in range(len(gpu)):
        tri = gpu.triangle[j]
        weights, gap = _closest(np.array([[gpu.col[j], gpu.row[j]]], float),
                                *(scene.uv[tri] * R - 0.5))
        gaps.append(gap[0])
        if gap[0] > 0.0:
            corners = scene.triangles[tri].astype(float)
            uv = np.c_[scene.uv[tri], np.zeros(3)]
            world_per_uv = np.sqrt(np.linalg.norm(np.cross(*(corners[1:] - corners[0]))) /
                                   np.linalg.norm(np.cross(*(uv[1:] - uv[0]))))
            closest = weights[0] @ corners
            assert np.linalg.norm(gpu.position[j] - closest) < 1.5 * world_per_uv / R
    gaps = np.array(gaps)
    assert gaps.max() <= REACH + 1e-3 and np.sum(gaps > 0) > 50


def test_a_bake_from_gpu_texels_matches_the_cpu_texels_bake(tiny):
    _, scene, cpu, gpu = tiny
    settings = BakeSettings(resolution=R, photons=20_000, gather=16, tile=512, chunks=2)
    from_cpu = bake(scene, settings)
    from_gpu = bake(scene, settings, texels=gpu)
    assert from_gpu.maps.shape == from_cpu.maps.shape
    a, b = from_cpu.maps.astype(float), from_gpu.maps.astype(float)
    assert np.all(np.isfinite(b)) and np.abs(b).max() > 0
    assert np.mean(np.abs(a - b)) < 0.1 * np.mean(np.abs(a))   # Monte Carlo noise only


def test_lightmap_pass_builds_and_validates_in_hlsl_and_glsl(tmp_path):
    """glslang validates every stage in both languages (an optional pass: built when named)."""
    assert main(["build", "--pass", "lightmap", "--mesh", "static", "--mesh", "skinned",
                 "--target", "all", "-q", "-o", str(tmp_path),
                 str(SAMPLES / "normal_mapped.surf.hlsl")]) == 0
    folder = tmp_path / "normal_mapped"
    vs = (folder / "lightmap.static.vs.hlsl").read_text()
    assert "result.shadergenLightmapUV = attributes.uv1;" in vs
    assert {"lightmap.static.gs.glsl", "lightmap.static.gs.hlsl"} <= {f.name for f in
                                                                      folder.iterdir()}
    assert main(["build", "-q", "-o", str(tmp_path / "all"), "--mesh", "static",
                 "--no-validate", str(SAMPLES / "seed.surf.hlsl")]) == 0
    assert not list((tmp_path / "all").rglob("*lightmap*"))  # not in "every pass found"


@pytest.mark.parametrize("entry, message", [
    ('name = "uvCopy"\ntype = "float2"', "must be named shadergen<Name>"),
    ('name = "shadergenX"\ntype = "half2"', "interpolant type 'half2'"),
    ('name = "shadergenX"\ntype = "float2"\nfrom = "uv0"', "not one of the pass's"),
])
def test_bad_pass_interpolants_are_input_errors_at_their_key(tmp_path, entry, message):
    folder = tmp_path / "passes" / "mine"
    folder.mkdir(parents=True)
    (folder / "ps.hlsl.j2").write_text("{% extends frame %}\n")
    (folder / "pass.toml").write_text(
        'vertex_inputs = ["uv1"]\npixel_shader = "side-effects"\n\n[[interpolants]]\n'
        + entry + "\n")
    with pytest.raises(CompileError) as error:
        load_pass(folder)
    diagnostic = error.value.diagnostics[0]
    assert message in diagnostic.message and diagnostic.location.line == 4  # [[interpolants]]


def test_gpu_albedo_is_what_sufFunc_writes_per_triangle(tiny):
    """The floor's checker and the white box: sufFunc's albedo over each triangle's texels
    is the texture's mean, the CPU's estimate.  The sphere's `baseColor` has no default, so
    the renderer binds 0.8 (a colour parameter's fallback), which the CPU's guess misses:
    the GPU albedo is what the frame draws."""
    from shadergen.render.lightmap.gpu import draw_charts, triangle_albedo

    render_scene, scene, _, _ = tiny
    albedo = triangle_albedo(scene, draw_charts(render_scene, scene, R))
    assert albedo.shape == scene.albedo.shape and np.all((albedo >= 0) & (albedo <= 1))
    for chart, factor in zip(scene.charts, (1.0, 1.0, 0.8), strict=True):
        mine = slice(chart.first, chart.first + chart.count)
        weights = scene.areas[mine] / scene.areas[mine].sum()
        assert weights @ albedo[mine] == pytest.approx(factor * scene.albedo[chart.first],
                                                       rel=0.03), chart.surface
    box = scene.charts[1]
    assert np.allclose(albedo[box.first:box.first + box.count], 1.0, atol=1e-3)
