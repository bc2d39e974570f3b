"""Photon-mapped L1 SH lightmaps: SH math, UVs, coverage, photons, gather, reference, CLI."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from conftest import ROOT
from lightmap_scenes import probes, quad, scene, square_view_factor

from shadergen.render.core.geometry import PRIMITIVES, load_obj
from shadergen.render.core.scene_file import Light, load_render_scene
from shadergen.render.lightmap import sh, store
from shadergen.render.lightmap.bake import BakeSettings, bake, process_executor
from shadergen.render.lightmap.gather import IrradianceCache, density, gather
from shadergen.render.lightmap.photons import PhotonMap, plan, trace
from shadergen.render.lightmap.raster import dilate, rasterize
from shadergen.render.lightmap.reference import reference, trace_paths
from shadergen.render.lightmap.sampling import uniform_sphere
from shadergen.render.lightmap.scene import bake_scene
from shadergen.render.lightmap.texels import texels
from shadergen.render.lightmap.uvs import has_unique_uvs, lightmap_mesh, unwrap
from shadergen.render.truth.raytrace import RayScene

ROOM = ROOT / "samples" / "scenes" / "room.toml"
TINY_SCENE = ROOT / "samples" / "scenes" / "tiny.toml"
SUN = Light("directional", np.array([1.0, 1.0, 1.0]), direction=np.array([0.0, -1.0, 0.0]))


# ---------------------------------------------------------------- SH


def _project_exactly(radiance, count=200_000, seed=3):
    rng = np.random.default_rng(seed)
    w = uniform_sphere(rng.random(count), rng.random(count))
    value = radiance(w)
    return sh.project(w[None], value[None], np.full((1, count), 4 * np.pi / count))[0]


def test_linear_reconstruction_is_exact_for_l1_radiance():
    # L(w) = a + b.w is in the L1 span: E(n) = pi a + 2 pi / 3 b.n exactly.
    a, b = 0.7, np.array([0.2, -0.3, 0.1])
    c = _project_exactly(lambda w: np.repeat((a + w @ b)[:, None], 3, axis=1))
    normals = uniform_sphere(np.linspace(0.01, 0.99, 7), np.linspace(0.05, 0.95, 7))
    expected = np.pi * a + 2 * np.pi / 3 * normals @ b
    got = sh.irradiance(np.broadcast_to(c, (7, 3, 4)), normals, "linear")[:, 0]
    assert np.allclose(got, expected, atol=0.01)


@pytest.mark.parametrize("method", sh.RECONSTRUCTIONS)
def test_reconstructions_agree_for_uniform_light(method):
    c = _project_exactly(lambda w: np.ones((len(w), 3)) * 2.0)
    e = sh.irradiance(c[None], np.array([[0.0, 0.0, 1.0]]), method)
    assert np.allclose(e, 2.0 * np.pi, rtol=0.01)


def test_nonlinear_reconstructions_stay_positive_opposite_a_strong_light():
    # a narrow bright lobe: linear goes negative on the far side, Geomerics/ZH3 do not go far
    c = _project_exactly(lambda w: np.repeat((np.maximum(w[:, 2], 0) ** 20 * 50)[:, None], 3, 1))
    away = np.array([[0.0, 0.0, -1.0]])
    assert sh.irradiance(c[None], away, "linear")[0, 0] < 0
    assert sh.irradiance(c[None], away, "geomerics")[0, 0] >= 0


def test_fp16_rejects_nonfinite_and_clamps():
    c = np.ones((4, 3, 4))
    c[1, 0, 0] = np.nan
    c[2, 2, 3] = np.inf
    c[3] = 1e9
    half, rejected, clamped = sh.to_fp16(c)
    assert half.dtype == np.float16 and np.all(np.isfinite(half))
    assert (rejected, clamped) == (2, 1)
    assert np.all(half[1:3] == 0) and half[3, 0, 0] == np.float16(65504)


# ---------------------------------------------------------------- UVs and coverage


@pytest.mark.parametrize("name", sorted(PRIMITIVES))
def test_primitives_have_unique_lightmap_uvs(name):
    assert has_unique_uvs(PRIMITIVES[name]())


def test_obj_without_uvs_is_unwrapped_by_xatlas(tmp_path):
    box = PRIMITIVES["box"]()
    lines = [f"v {x} {y} {z}" for x, y, z in box["position"]]
    lines += [f"vn {x} {y} {z}" for x, y, z in box["normal"]]
    lines += ["f " + " ".join(f"{i + 1}//{i + 1}" for i in tri)
              for tri in box["indices"].reshape(-1, 3)]
    path = tmp_path / "box.obj"
    path.write_text("\n".join(lines) + "\n")
    mesh = load_obj(path)
    assert not has_unique_uvs(mesh)          # every uv is (0, 0)
    unwrapped = lightmap_mesh(mesh)
    assert has_unique_uvs(unwrapped)
    assert len(unwrapped["indices"]) == len(mesh["indices"])
    again = unwrap(load_obj(path))  # the same mesh, the same charts: a renderer can rebuild it
    assert np.array_equal(again["uv1"], unwrapped["uv1"])


@pytest.mark.parametrize("name", ["box", "sphere"])
def test_no_texel_a_bilinear_lookup_inside_a_chart_reads_stays_empty(name):
    mesh = PRIMITIVES[name]()
    uv = mesh["uv1"].astype(float)[mesh["indices"].astype(int).reshape(-1, 3)]
    size = 32
    coverage = rasterize(uv, size)
    _, filled = dilate(np.zeros((size, size, 1)), coverage.covered, passes=1)
    rng = np.random.default_rng(1)
    r1, r2 = np.sqrt(rng.random((len(uv), 40))), rng.random((len(uv), 40))
    points = ((1 - r1)[..., None] * uv[:, None, 0] + (r1 * (1 - r2))[..., None] * uv[:, None, 1]
              + (r1 * r2)[..., None] * uv[:, None, 2]).reshape(-1, 2)
    base = np.floor(points * size - 0.5).astype(int)
    for dx in (0, 1):
        for dy in (0, 1):
            x = np.clip(base[:, 0] + dx, 0, size - 1)
            y = np.clip(base[:, 1] + dy, 0, size - 1)
            assert filled[y, x].all()
    # conservative coverage alone already holds every texel centre inside a triangle
    exact = rasterize(uv, size, conservative=False).covered
    assert np.all(coverage.covered[exact])
    if name == "box":  # charts with edges inside the map: conservative coverage adds texels
        assert coverage.covered.sum() > exact.sum()


# ---------------------------------------------------------------- photons, gather, reference

HALF, HEIGHT, RHO = 4.0, 1.0, 0.5


def _lit_floor():
    floor, uv = quad(HALF, 0.0, True)
    return scene([(floor, uv, (RHO,) * 3, (0, 0, 0))], [SUN])


def test_photons_carry_the_light_flux_and_estimate_its_irradiance():
    lit = _lit_floor()
    tracer = RayScene(lit.triangles)
    photons = trace(lit, tracer, plan(lit, 40_000), 0, 1, seed=1)
    # first hits carry E * area (the floor is hit once; reflections escape upward)
    assert photons.power[:, 0].sum() == pytest.approx((2 * HALF) ** 2, rel=0.03)
    points = np.array([[x, 0.0, z] for x in (-1.0, 0.0, 1.5) for z in (-1.0, 0.5)])
    front, back = PhotonMap(photons, 64).irradiance(points, np.tile([0.0, 1.0, 0.0], (6, 1)))
    assert front[:, 0].mean() == pytest.approx(1.0, rel=0.1)
    assert np.all(back == 0.0)


def test_russian_roulette_keeps_the_expected_power():
    # a point light inside a closed box of albedo 0.6: each bounce's total power is the
    # previous one's times 0.6 in expectation, so all records sum to the first hits' / 0.4
    box = PRIMITIVES["box"](4.0)
    tri = box["position"].astype(float)[box["indices"].astype(int).reshape(-1, 3)]
    inside = scene([(tri, np.zeros((len(tri), 3, 2)), (0.6,) * 3, (0, 0, 0))],
                   [Light("point", np.ones(3), position=np.zeros(3), range=1e6)])
    inside.vertex_normals[:] = -inside.vertex_normals  # lit from inside: the front faces in
    emitters = plan(inside, 20_000)
    photons = trace(inside, RayScene(inside.triangles), emitters, 0, 1, seed=2)
    first = photons.power[:emitters[0].photons, 0].sum()  # all photons hit: records begin
    assert len(photons.power) > 2 * emitters[0].photons    # with the first hits, in order
    assert photons.power[:, 0].sum() == pytest.approx(first / 0.4, rel=0.05)


def test_reference_matches_the_view_factor_of_a_lit_floor():
    lit = _lit_floor()
    probe = probes(np.array([[0.0, HEIGHT, 0.0], [0.7, HEIGHT, -0.4]]),
                   np.array([[0.0, -1.0, 0.0]] * 2))
    truth = trace_paths(lit, RayScene(lit.triangles), probe.position, probe.normal,
                        probe.face_normal, 1024, 1)
    expected = RHO * square_view_factor(HALF, HEIGHT)
    assert truth.irradiance[0, 0] == pytest.approx(expected, rel=0.02)
    assert truth.irradiance[1, 1] == pytest.approx(
        RHO * _offset_view_factor(0.7, -0.4), rel=0.02)


def _offset_view_factor(x, z):
    """The view factor of the floor square from a point above (x, z): four corner rectangles."""
    total = 0.0
    for a in (HALF - x, HALF + x):
        for b in (HALF - z, HALF + z):
            a1, b1 = a / HEIGHT, b / HEIGHT
            total += (a1 / np.sqrt(1 + a1 * a1) * np.arctan(b1 / np.sqrt(1 + a1 * a1)) +
                      b1 / np.sqrt(1 + b1 * b1) * np.arctan(a1 / np.sqrt(1 + b1 * b1))) / (
                2 * np.pi)
    return total


def test_reference_sees_an_emitting_ceiling():
    floor, uv = quad(HALF, 0.0, True)
    ceiling, uv2 = quad(HALF, HEIGHT, False)
    emitting = scene([(floor, uv, (0, 0, 0), (0, 0, 0)), (ceiling, uv2, (0, 0, 0), (2, 2, 2))], [])
    probe = probes(np.array([[0.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
    truth = trace_paths(emitting, RayScene(emitting.triangles), probe.position, probe.normal,
                        probe.face_normal, 1024, 2)
    assert truth.irradiance[0, 0] == pytest.approx(2 * square_view_factor(HALF, HEIGHT), rel=0.02)


def test_final_gather_over_the_photon_map_matches_the_reference():
    lit = _lit_floor()
    tracer = RayScene(lit.triangles)
    cover = texels(lit, 16)
    photons = trace(lit, tracer, plan(lit, 60_000), 0, 1, seed=3)
    cache = IrradianceCache.build(cover, 1, *density(PhotonMap(photons, 64), cover))
    probe = probes(np.array([[0.0, HEIGHT, 0.0]]), np.array([[0.0, -1.0, 0.0]]))
    baked, bad = gather(lit, tracer, cache, probe, 1024, 1)
    truth = trace_paths(lit, tracer, probe.position, probe.normal, probe.face_normal, 1024, 1)
    assert bad == 0
    for method in sh.RECONSTRUCTIONS:  # the bake's L1 against the reference's own L1
        assert sh.irradiance(baked, probe.normal, method)[0, 0] == pytest.approx(
            sh.irradiance(truth.coefficients, probe.normal, method)[0, 0], rel=0.06)


def test_reference_is_cached_by_its_inputs(tmp_path):
    lit = _lit_floor()
    cover = texels(lit, 4).take(slice(0, 3))
    first, cached = reference(lit, cover, 64, 5, cache_dir=tmp_path)
    second, cached_again = reference(lit, cover, 64, 5, cache_dir=tmp_path)
    assert (cached, cached_again) == (False, True)
    assert np.array_equal(first.irradiance, second.irradiance)
    brighter = replace(lit, lights=[replace(SUN, color=np.full(3, 2.0))])
    _, cached_other = reference(brighter, cover, 64, 5, cache_dir=tmp_path)
    assert not cached_other


# ---------------------------------------------------------------- whole bakes

TINY = BakeSettings(resolution=8, photons=20_000, gather=16, tile=256, chunks=2)


@pytest.fixture(scope="module")
def room():
    return bake_scene(load_render_scene(ROOM))


def test_room_scene_has_one_chart_per_opaque_instance(room):
    names = [c.name for c in room.charts]
    assert "object4.i3" in names and "object6" not in names  # plants per instance; no glass
    lamp = next(c for c in room.charts if c.surface == "emissive.surf.hlsl")
    assert np.allclose(room.emission[lamp.first], [2.0, 1.2, 0.4])
    assert np.all(room.albedo <= 1) and np.all(room.albedo >= 0)


def test_bake_does_not_depend_on_the_executor(room):
    inline = bake(room, TINY)
    with process_executor(2) as executor:
        pooled = bake(room, TINY, executor)
    assert np.array_equal(inline.maps, pooled.maps)
    assert inline.stats["photons_stored"] > 0 and np.abs(inline.maps).max() > 0


@pytest.mark.parametrize("factor", [1e5, 1e8])
def test_a_light_far_brighter_never_puts_overflow_or_nan_in_the_textures(room, factor):
    bright = replace(room, lights=[replace(light, color=np.asarray(light.color) * factor)
                                   for light in room.lights])
    result = bake(bright, TINY)
    assert result.maps.dtype == np.float16
    assert np.all(np.isfinite(result.maps.astype(np.float64)))
    assert result.stats["nonfinite_texels"] == 0
    stored = result.maps[result.texels.chart, result.texels.row, result.texels.col]
    if factor == 1e5:  # still inside fp16: stored to half precision, nothing clamped
        assert result.stats["clamped_texels"] == 0
        assert np.allclose(stored.astype(np.float64), result.coefficients, rtol=2e-3,
                           atol=np.abs(result.coefficients).max() * 1e-3)
    else:  # past 65504: clamped, never inf
        assert result.stats["clamped_texels"] > 0
        assert np.abs(stored.astype(np.float64)).max() == 65504.0


def _shadergen(*args):
    return subprocess.run([sys.executable, "-m", "shadergen", *args], capture_output=True,
                          text=True, cwd=ROOT)


def test_bake_command_writes_fp16_textures_and_an_index(tmp_path):
    out = tmp_path / "maps"
    done = _shadergen("bake", "lightmap", "--scene", str(TINY_SCENE), "-o", str(out),
                      "--resolution", "8", "--photons", "5000", "--gather", "4", "-j", "2")
    assert done.returncode == 0, done.stderr
    index, maps = store.read(out)
    assert index["format"] == store.FORMAT and len(maps) == len(index["charts"]) == 3
    for chart in index["charts"]:
        texture = np.load(out / chart["textures"]["r"])
        assert texture.dtype == np.float16 and texture.shape == (8, 8, 4)
    assert json.loads((out / "index.json").read_text())["stats"]["nonfinite_texels"] == 0


def test_bake_command_reports_bad_input(tmp_path):
    missing = _shadergen("bake", "lightmap", "--scene", str(tmp_path / "none.toml"), "-o",
                         str(tmp_path / "out"))
    assert missing.returncode == 1 and "no such file" in missing.stderr
    bad = _shadergen("bake", "lightmap", "--scene", str(ROOM), "-o", str(tmp_path / "out"),
                     "--resolution", "1")
    assert bad.returncode == 2 and "--resolution 1" in bad.stderr
    scene = tmp_path / "bad.toml"
    scene.write_text(TINY_SCENE.read_text().replace("ambient = ", "ambeint = "))
    typo = _shadergen("bake", "lightmap", "--scene", str(scene), "-o", str(tmp_path / "out"))
    assert typo.returncode == 1 and "bad.toml:" in typo.stderr and "ambeint" in typo.stderr
    assert not (tmp_path / "out").exists()
    assert "Traceback" not in missing.stderr + bad.stderr + typo.stderr


def test_bench_lightmap_reports_every_column(tmp_path):
    from shadergen.bench.lightmap import BENCHMARK

    parser = argparse.ArgumentParser()
    BENCHMARK.add_arguments(parser)
    args = parser.parse_args(["--scene", str(TINY_SCENE), "--resolution", "8",
                              "--photons", "3000,12000", "--gather", "8", "--jobs", "1", "2",
                              "--sampling", "uniform", "--texels", "gpu",
                              "--paths", "64", "--reference-texels", "32",
                              "--reference-cache", str(tmp_path)])
    result = BENCHMARK.run(args)
    # photons at -j2, the largest again at -j1; x normals x methods
    assert len(result.rows) == 3 * 2 * len(sh.RECONSTRUCTIONS)
    assert any(n.startswith("speed-up -j2 vs -j1 at 12000 photons") for n in result.notes)
    for row in result.rows:
        assert set(row) >= {"photons", "gather_rays", "reconstruction", "bake_s", "rel_rmse",
                            "l1_floor", "nonfinite"}
        assert row["nonfinite"] == 0 and np.isfinite(row["rel_rmse"])
