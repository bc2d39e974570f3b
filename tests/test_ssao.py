"""The SSAO renderer: the ray-traced truth against a known answer, the shaders against
the numpy reference of the article's recipe, the chain's behaviour, CLI and benchmark."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SAMPLES

from shadergen.cli.main import main
from shadergen.render.core.scene_file import load_render_scene
from shadergen.render.ssao.chain import AoChain
from shadergen.render.ssao.measure import drawn_triangles, errors, scene_buffers, truth
from shadergen.render.ssao.methods import METHODS, AoParameters
from shadergen.render.ssao.reference import acos_approx, angle_ao
from shadergen.render.truth.ao import AoTruthSettings, cached_ao_image, trace_ao
from shadergen.render.truth.raytrace import RayScene, object_triangles, scene_triangles
from shadergen.util.diagnostics import CompileError

CONTACT = SAMPLES / "scenes" / "contact.toml"
PARAMETERS = AoParameters(radius=0.5)


def _quad(corners) -> np.ndarray:
    a, b, c, d = (np.asarray(p, float) for p in corners)
    return np.array([[a, b, c], [a, c, d]])


def test_truth_beside_an_infinite_wall_matches_the_analytic_visibility():
    """Floor point at distance d from a wall, radius R: cosine-weighted rays (uniform on
    the unit disk, lifted) hit the wall iff their x > d / R, so V = 1 - (acos a - a
    sqrt(1 - a^2)) / pi with a = d / R."""
    big = 1000.0
    floor = _quad([(-big, 0, -big), (big, 0, -big), (big, 0, big), (-big, 0, big)])
    wall = _quad([(1, -big, -big), (1, big, -big), (1, big, big), (1, -big, big)])
    rays = RayScene(np.concatenate([floor, wall]))
    distance = np.array([0.05, 0.2, 0.5, 0.8, 1.5])
    points = np.stack([1 - distance, np.zeros(5), np.zeros(5)], axis=1)
    normals = np.tile([0.0, 1.0, 0.0], (5, 1))
    found = trace_ao(rays, points, normals, AoTruthSettings(radius=1.0, rays=1024))
    a = np.minimum(distance, 1.0)
    expected = 1 - (np.arccos(a) - a * np.sqrt(1 - a * a)) / np.pi
    assert np.abs(found - expected).max() < 0.01, (found, expected)
    # in the corner of two such walls with an infinite radius, a quarter of the disk is open
    side = _quad([(-big, -big, 1), (big, -big, 1), (big, big, 1), (-big, big, 1)])
    corner = RayScene(np.concatenate([floor, wall, side]))
    open_quarter = trace_ao(corner, np.array([[0.9, 0.0, 0.9]]), normals[:1],
                            AoTruthSettings(radius=1e6, rays=1024))
    assert abs(open_quarter[0] - 0.25) < 0.01


def test_truth_is_cached_by_content_and_regenerated_on_demand(tmp_path):
    floor = _quad([(-5, 0, -5), (5, 0, -5), (5, 0, 5), (-5, 0, 5)])
    box = _quad([(0.5, 0, -1), (0.5, 2, -1), (0.5, 2, 1), (0.5, 0, 1)])
    triangles = np.concatenate([floor, box])
    positions = np.zeros((2, 3, 3))
    positions[..., 0] = np.linspace(-0.4, 0.4, 3)
    normals = np.zeros_like(positions)
    normals[..., 1] = 1.0
    covered = np.ones((2, 3), bool)
    settings = AoTruthSettings(radius=1.0, rays=64)
    first, path, traced = cached_ao_image(triangles, positions, normals, covered, settings,
                                          tmp_path)
    assert traced and path.is_file() and path.parent == tmp_path
    again, same, traced_again = cached_ao_image(triangles, positions, normals, covered,
                                                settings, tmp_path)
    assert not traced_again and same == path and np.array_equal(first, again)
    assert (np.diff(first[0]) < 0).all()  # nearer the wall, darker
    other = cached_ao_image(triangles, positions, normals, covered,
                            AoTruthSettings(radius=0.5, rays=64), tmp_path)[1]
    assert other != path
    assert cached_ao_image(triangles, positions, normals, covered, settings, tmp_path,
                           force=True)[2]


def test_traced_triangles_are_the_drawn_ones():
    """The CPU's skinned and instanced triangles equal what the vertex shaders emit
    (transform feedback); a vertex-displacing surface is where only capture is right."""
    from shadergen.render.lpp.renderer import LightPrePass

    scene = load_render_scene(CONTACT)
    drawn = drawn_triangles(LightPrePass(scene, (32, 18)))
    assert np.abs(drawn - scene_triangles(scene)).max() < 1e-3
    figure = next(o for o in scene.objects if o.mesh == "skinned")
    row = next(o for o in scene.objects if o.mesh == "instanced")
    bent = object_triangles(figure)
    figure.bend = 0.0
    assert np.abs(bent - object_triangles(figure)).max() > 0.05
    assert len(object_triangles(row)) == 3 * 12
    room = load_render_scene(SAMPLES / "scenes" / "room.toml")
    renderer = LightPrePass(room, (32, 18))
    curtain = [o for o in room.objects if "vertex_displaced" in o.surface.name][:1]
    moved = np.abs(drawn_triangles(renderer, curtain) - scene_triangles(room, curtain)).max()
    assert 0.02 < moved < 0.2


def test_truth_command_traces_then_reads_the_cache(tmp_path, capsys):
    args = ["truth", "ao", "--scene", str(CONTACT), "--size", "32x18", "--rays", "4",
            "--cache-dir", str(tmp_path), "-o", str(tmp_path / "truth.png")]
    assert main(args) == 0
    assert capsys.readouterr().out.startswith("traced: ")
    assert main(args) == 0 and capsys.readouterr().out.startswith("cached: ")
    assert main([*args, "--force"]) == 0 and capsys.readouterr().out.startswith("traced: ")
    assert (tmp_path / "truth.png").is_file()


def test_arc_cosines_have_the_articles_errors():
    x = np.linspace(-1, 1, 200001)
    error = {mode: np.degrees(np.abs(acos_approx(x, mode) - np.arccos(x))).max()
             for mode in ("linear", "quadratic", "polynomial")}
    assert abs(error["linear"] - 18.946) < 0.01
    assert abs(error["quadratic"] - 9.473) < 0.01
    assert error["polynomial"] < 0.1


@pytest.fixture(scope="module")
def contact():
    return scene_buffers(load_render_scene(CONTACT), (96, 54))


def _targets(chain: AoChain):
    width, height = chain.ao_size

    def read(texture, components):
        return np.frombuffer(texture.read(), np.float32).reshape(height, width, components)

    return (read(chain.textures["positionTexture"], 4), read(chain.textures["normalTexture"], 4),
            read(chain._ao, chain._ao.components)[..., 0])


@pytest.mark.parametrize("name", ["exact", "linear", "quadratic", "exact-normals"])
def test_angle_shader_matches_the_numpy_reference(contact, name):
    method = METHODS[name]
    chain = AoChain(method, PARAMETERS, contact.chain)
    try:
        chain.run()
        positions, normals, gpu = _targets(chain)
    finally:
        chain.release()
    start, end = PARAMETERS.far_range()
    expected = angle_ao(positions, normals, contact.chain.camera.proj[1, 1], PARAMETERS.radius,
                        start, end, PARAMETERS.max_radius_screen * positions.shape[0],
                        acos=method.acos, use_normals=method.normals)
    assert np.abs(gpu - expected).max() < 1e-3
    assert gpu.min() < 0.7  # the corner and the contacts are occluded


@pytest.mark.parametrize("name", ["exact-normals", "gtao"])
def test_shadergen_translation_computes_what_spirv_cross_does(contact, name):
    """The renderer as a cross-check of `shadergen translate`: the same HLSL chain through
    glslang + SPIRV-Cross gives the same AO (float tolerance 1e-4)."""
    from shadergen.render.ssao.chain import run_chain
    from shadergen.render.ssao.programs import SHADERGEN, SPIRV_CROSS

    ours = run_chain(METHODS[name], PARAMETERS, contact.chain, SHADERGEN)
    oracle = run_chain(METHODS[name], PARAMETERS, contact.chain, SPIRV_CROSS)
    assert np.abs(ours - oracle).max() < 1e-4 and ours.min() < 0.8


@pytest.mark.parametrize("layout", [{"positions": "view-z"}, {"positions": "direct"},
                                    {"gather": True}])
def test_layout_knobs_change_the_cost_not_the_ao(contact, layout):
    """32-bit layouts read the same texels through other paths: the same AO to float rounding
    (a chain with normals, the plane-weighted blur and bilateral upsampling uses them all)."""
    from dataclasses import replace

    from shadergen.render.ssao.chain import run_chain

    method = METHODS["poly-normals-blur"]
    laid_out = run_chain(replace(method, **layout), PARAMETERS, contact.chain)
    reference = run_chain(method, PARAMETERS, contact.chain)
    assert np.abs(laid_out - reference).max() < 1e-5 and reference.min() < 0.8


@pytest.mark.parametrize("name", ["exact-lean", "gtao-lite-lean", "gtao-lean"])
def test_lean_methods_compute_what_their_default_layout_does(contact, name):
    """The fast layouts are not other methods: 16-bit targets and normals change the AO by
    their rounding only (about 1e-3; the methods differ from each other by 1e-2 and more)."""
    from shadergen.render.ssao.chain import run_chain

    method = METHODS[name]
    lean = run_chain(method, PARAMETERS, contact.chain)
    reference = run_chain(method.default_layout(), PARAMETERS, contact.chain)
    difference = np.abs(lean - reference)
    assert difference.max() < 1e-2 and difference.mean() < 2e-3 and reference.min() < 0.8


def _kernel_and_blurred(method, inputs):
    """The AO-resolution targets of one frame: the kernel's and the blur's (vis, depth)."""
    chain = AoChain(method, PARAMETERS, inputs)
    try:
        chain.run()
        width, height = chain.ao_size

        def read(texture):
            data = np.frombuffer(texture.read(), np.float32)
            return data.reshape(height, width, texture.components).copy()

        return read(chain._ao), read(chain._blurred)
    finally:
        chain.release()


def test_fast_gtao_kernel_computes_what_gtao_does(contact):
    """gtao_fast.ps.hlsl is gtao.ps.hlsl's integral with cheaper sample arithmetic (point
    samples at uvs, positions never divided out, table-free rotations): with G-buffer
    normals and two slices it gives the gtao kernel's AO to float rounding."""
    from dataclasses import replace

    fast = replace(METHODS["gtao-fast"], depth_normals=False, blur=False, blur_box=False,
                   slices=2, steps=3, half_float=False)
    reference = replace(METHODS["gtao-lean"], blur=False, half_float=False)
    found, _ = _kernel_and_blurred(fast, contact.chain)
    expected, _ = _kernel_and_blurred(reference, contact.chain)
    assert np.abs(found[..., 0] - expected[..., 0]).max() < 1e-4
    assert expected[..., 0].min() < 0.7


def test_box_blur_matches_the_numpy_box(contact):
    """blur_box.ps.hlsl: texels x-1..x+2, y-1..y+2 (edges clamped), each weighted by
    saturate(1 - |z - z0| / (tolerance z0)), 0 off geometry, the mean clamped to [0, 1];
    the unblurred one-slice estimates do exceed 1 (the kernel leaves them unclamped)."""
    from dataclasses import replace

    raw, blurred = _kernel_and_blurred(replace(METHODS["gtao-fast-box"], half_float=False),
                                       contact.chain)
    visibility, z = raw[..., 0], raw[..., 1]
    height, width = z.shape
    padded_v, padded_z = np.pad(visibility, 2, mode="edge"), np.pad(z, 2, mode="edge")
    total, weights = np.zeros_like(z), np.zeros_like(z)
    scale = PARAMETERS.blur_tolerance * np.where(z > 0, z, 1.0)
    for dy in range(-1, 3):
        for dx in range(-1, 3):
            tap_z = padded_z[2 + dy:2 + dy + height, 2 + dx:2 + dx + width]
            tap_v = padded_v[2 + dy:2 + dy + height, 2 + dx:2 + dx + width]
            weight = np.clip(1 - np.abs(tap_z - z) / scale, 0, 1) * (tap_z > 0)
            total += weight * tap_v
            weights += weight
    mean = np.clip(total / np.maximum(weights, 1e-30), 0, 1)
    expected = np.where(z > 0, mean, visibility)
    assert np.abs(blurred[..., 0] - expected).max() < 1e-5
    assert (visibility > 1).any() and blurred[..., 0].max() <= 1.0


def _similar(z, center):
    """blur_box / blur_quads' weight of depth `z` beside the centre's: 0 off geometry."""
    scale = PARAMETERS.blur_tolerance * np.where(center > 0, center, 1.0)
    return np.clip(1 - np.abs(z - center) / scale, 0, 1) * (z > 0)


def test_quad_mean_and_four_reads_match_the_numpy_box(contact):
    """gtao-fast's blur: the kernel's depth-weighted mean over its own 2x2 quad (rebuilt
    from fine derivatives, no read), then the texel and the same place in the three
    quads it leans towards (-2 texels when even, +2 when odd); checked against numpy on
    the unblurred kernel's output, wherever every quad read lies inside the image."""
    from dataclasses import replace

    method = replace(METHODS["gtao-fast"], half_float=False)
    _, blurred = _kernel_and_blurred(method, contact.chain)
    raw, _ = _kernel_and_blurred(replace(method, blur_quads=False), contact.chain)
    visibility, z = raw[..., 0], raw[..., 1]
    height, width = z.shape
    ys, xs = np.mgrid[0:height, 0:width]
    quad_mean = np.ones_like(z)
    for qy in range(0, height - 1, 2):
        for qx in range(0, width - 1, 2):
            zq = z[qy:qy + 2, qx:qx + 2]
            vq = visibility[qy:qy + 2, qx:qx + 2]
            for cy in range(2):
                for cx in range(2):
                    if zq[cy, cx] <= 0:
                        continue
                    weight = _similar(zq, zq[cy, cx])
                    quad_mean[qy + cy, qx + cx] = (weight * vq).sum() / weight.sum()
    step_x, step_y = 4 * (xs & 1) - 2, 4 * (ys & 1) - 2
    total, weights = quad_mean.copy(), np.ones_like(z)
    inside = np.ones(z.shape, bool)
    for dx, dy in ((step_x, 0), (0, step_y), (step_x, step_y)):
        tx, ty = xs + dx, ys + dy
        inside &= (tx >= 0) & (ty >= 0) & ((tx | 1) < width) & ((ty | 1) < height)
        tx, ty = np.clip(tx, 0, width - 1), np.clip(ty, 0, height - 1)
        weight = _similar(z[ty, tx], z)
        total += weight * quad_mean[ty, tx]
        weights += weight
    inside &= ((xs | 1) < width) & ((ys | 1) < height)
    expected = np.where(z > 0, np.clip(total / weights, 0, 1), 1.0)
    assert inside.mean() > 0.8
    assert np.abs(blurred[..., 0] - expected)[inside].max() < 1e-5
    assert blurred[..., 0].min() < 0.7 and np.isfinite(blurred).all()


def test_depth_normals_stand_in_for_the_gbuffer_normals(contact):
    """gtao-fast's normals from the depth's screen derivatives: the chain's AO stays near
    the one with G-buffer normals (they differ at depth edges, where the blur is cut)."""
    from dataclasses import replace

    from shadergen.render.ssao.chain import run_chain

    method = METHODS["gtao-fast"]
    derived = run_chain(method, PARAMETERS, contact.chain)
    read = run_chain(replace(method, depth_normals=False), PARAMETERS, contact.chain)
    covered = contact.covered
    difference = np.abs(derived - read)[covered]
    assert np.median(difference) < 0.01 and difference.mean() < 0.035, difference.mean()
    assert derived[covered].min() < 0.7


def test_every_method_is_finite_and_open_floor_is_unoccluded(contact):
    height, width = contact.covered.shape
    for name, method in METHODS.items():
        chain = AoChain(method, PARAMETERS, contact.chain)
        try:
            chain.run()
            ao = chain.result()
        finally:
            chain.release()
        assert ao.shape == (height, width) and np.isfinite(ao).all(), name
        assert (ao >= -1e-6).all() and (ao <= 1 + 1e-6).all(), name
        # bottom-centre rows: open floor in front of the objects
        assert ao[-4:, width // 3: 2 * width // 3].mean() > 0.95, name


def test_gtao_is_closer_to_the_truth_than_the_articles_recipe(contact, tmp_path):
    reference, _, _ = truth(contact, PARAMETERS, rays=64, cache_dir=tmp_path)
    found = {}
    for name in ("exact", "gtao"):
        chain = AoChain(METHODS[name], PARAMETERS, contact.chain)
        try:
            chain.run()
            found[name] = errors(chain.result(), reference, contact.covered)
        finally:
            chain.release()
    assert found["gtao"]["rmse"] < found["exact"]["rmse"]
    assert found["gtao"]["rmse"] < 0.12 and found["gtao"]["nonfinite"] == 0


def test_ao_darkens_only_the_ambient_term(tmp_path):
    out = {}
    for ao in ("none", "gtao"):
        out[ao] = tmp_path / f"{ao}.png"
        assert main(["render", "lpp", "--scene", str(CONTACT), "-o", str(out[ao]),
                     "--size", "64x36", "--ao", ao, "-q"]) == 0
    from PIL import Image

    plain = np.asarray(Image.open(out["none"]), float)
    occluded = np.asarray(Image.open(out["gtao"]), float)
    assert (occluded <= plain + 1).all() and (occluded < plain - 8).sum() > 20
    assert main(["render", "forward", "--scene", str(CONTACT), "-o", str(tmp_path / "f.png"),
                 "--size", "64x36", "--aov", "ao", "--ao", "exact", "-q"]) == 0


def test_ao_scales_exactly_the_ambient_light_in_both_renderers():
    """With no lights the frame is ambient only, so AO must scale it by the visibility:
    the light pre-pass's light buffer, and the forward path's colour (by linearity)."""
    from shadergen.render.forward.renderer import Forward
    from shadergen.render.lpp.renderer import LightPrePass

    scene = load_render_scene(CONTACT)
    scene.lights = []
    size = (48, 27)
    lpp = LightPrePass(scene, size, options={"ao": "exact"}).render()
    visibility = lpp.targets["ao"][..., 0]
    covered = lpp.targets["depth"] < 1.0
    assert visibility[covered].min() < 0.6
    expected = np.asarray(scene.ambient)[None, :] * visibility[covered][:, None]
    assert np.abs(lpp.targets["light"][covered][:, :3] - expected).max() < 1e-5
    plain = Forward(scene, size, options={"ao": "none"}).render().color[..., :3]
    occluded = Forward(scene, size, options={"ao": "exact"}).render()
    assert np.abs(occluded.targets["ao"] - lpp.targets["ao"]).max() < 1e-6
    assert np.abs(occluded.color[..., :3] - plain * visibility[..., None]).max() < 1e-4


def test_bad_ao_settings_are_diagnostics(tmp_path, capsys):
    scene = tmp_path / "bad.toml"
    scene.write_text(CONTACT.read_text().replace('method = "gtao"', 'method = "hbao"')
                     .replace('include_dirs = [".."]', f'include_dirs = ["{SAMPLES}"]')
                     .replace('"../seed.surf.hlsl"', f'"{SAMPLES / "seed.surf.hlsl"}"'))
    assert main(["render", "lpp", "--scene", str(scene), "-o", str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{scene}:13:") and "unknown AO method 'hbao'" in err, err
    assert not (tmp_path / "x.png").exists()
    with pytest.raises(SystemExit) as usage:
        main(["render", "lpp", "--scene", str(CONTACT), "-o", str(tmp_path / "y.png"),
              "--ao", "hbao"])
    assert usage.value.code == 2 and "invalid AO method" in capsys.readouterr().err


def test_ao_knobs_in_the_scene_file(tmp_path):
    from shadergen.render.ssao.apply import chosen_method
    from shadergen.render.ssao.settings import load_ao_settings

    scene = tmp_path / "knobs.toml"
    scene.write_text('[ao]\nmethod = "exact"\nradius = 0.3\npairs = 4\nrotations = 4\n'
                     'resolution = 1\nblur = true\n')
    settings = load_ao_settings(scene)
    method = settings.apply(settings.method)
    assert settings.parameters.radius == 0.3
    assert (method.pairs, method.rotations, method.scale, method.blur) == (4, 4, 1, True)
    assert method.kernel_defines()["PAIRS"] == 4
    loaded = load_render_scene(CONTACT)
    assert chosen_method(loaded, "exact").pairs == 6 and chosen_method(loaded, "none") is None
    assert chosen_method(loaded, None).name == "gtao"
    scene.write_text("[ao]\npairs = 40\n")
    with pytest.raises(CompileError, match="'pairs' must be an integer from 1 to 16"):
        load_ao_settings(scene)


def test_bench_ssao_bad_input_is_a_diagnostic_not_a_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(CONTACT.read_text().replace("radius = 0.5", "radius = -1")
                   .replace('include_dirs = [".."]', f'include_dirs = ["{SAMPLES}"]')
                   .replace('"../seed.surf.hlsl"', f'"{SAMPLES / "seed.surf.hlsl"}"'))
    for args, code, message in ((["--scene", str(bad)], 1, "'radius' must be a positive"),
                                (["--size", "10"], 2, "expected WxH"),
                                (["--methods", "hbao"], 2, "unknown AO method 'hbao'")):
        with pytest.raises(SystemExit) as stop:
            main(["bench", "ssao", *args])
        err = capsys.readouterr().err
        assert stop.value.code == code and message in err and "Traceback" not in err, err


def test_bench_ssao_writes_rows_json_and_plot(tmp_path, capsys):
    out, plot = tmp_path / "ssao.json", tmp_path / "ssao.png"
    assert main(["bench", "ssao", "--scene", str(CONTACT), "--size", "64x36", "--rays", "16",
                 "--frames", "5", "--methods", "exact,quadratic,gtao-lean", "--cache-dir",
                 str(tmp_path), "--json", str(out), "--plot", str(plot)]) == 0
    data = json.loads(out.read_text())
    assert [r["variant"] for r in data["rows"]] == ["exact", "quadratic", "gtao-lean"]
    for row in data["rows"]:
        assert row["ms"] > 0 and 0 <= row["rmse"] < 1 and row["nonfinite"] == 0
        assert {"bias", "rmse_power_fit"} <= set(row) and row["cpu_ms"] > 0
        assert row["wall_min"] <= row["wall_ms"]
    assert [p["pass"] for p in data["rows"][2]["passes"]] == [
        "gtao", "blur x", "blur y", "upsample"]
    assert [p["pass"] for p in data["rows"][0]["passes"]] == ["prepare", "angle_ao", "upsample"]
    assert data["size"] == [64, 36] and "llvmpipe" in data["device"]["gl_renderer"].lower() \
        or data["device"]["gl_renderer"]
    assert plot.is_file() and "rmse" in capsys.readouterr().out
