"""Voxel cone tracing (issue 16): the ground truths (Mitsuba scene, one-bounce indirect light)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from shadergen.render.core.scene_file import Light
from shadergen.render.core.transforms import scene_camera
from shadergen.render.truth.indirect import (
    IndirectSettings,
    LitTriangles,
    cached_indirect,
    face_normals,
    trace_indirect,
)
from shadergen.render.truth.raytrace import RayScene


def quad(center, u, v) -> np.ndarray:
    """Two triangles of the rectangle center ± u ± v, wound so the normal is u × v."""
    c, u, v = (np.asarray(x, float) for x in (center, u, v))
    a, b, d, e = c - u - v, c + u - v, c + u + v, c - u + v
    return np.array([[a, b, d], [a, d, e]])


def corner_scene() -> tuple[LitTriangles, list[Light]]:
    """A white floor (albedo 0.8) and a red wall at x = 1, lit by a sun from the left."""
    floor = quad([0, 0, 0], [0, 0, 3], [3, 0, 0])
    wall = quad([1, 1, 0], [0, 0, 3], [0, 1, 0])
    triangles = np.concatenate([floor, wall])
    normals = face_normals(triangles)
    albedo = np.array([[0.8, 0.8, 0.8]] * 2 + [[0.9, 0.1, 0.1]] * 2)
    sun = Light("directional", np.array([1.0, 1.0, 1.0]), np.array([0.8, -0.6, 0.0]), shadow=True)
    return LitTriangles(triangles, normals, albedo, np.zeros_like(albedo)), [sun]


def test_mitsuba_shows_a_lit_floor_at_the_engines_units_and_orientation():
    from shadergen.render.truth.mitsuba import MaterialGroup, PinholeCamera, render

    floor = quad([0, 0, 0], [0, 0, 3], [3, 0, 0])
    marker = quad([1.5, 0.01, 0], [0, 0, 0.4], [0.4, 0, 0])
    sun = Light("directional", np.array([0.5, 1.0, 2.0]), np.array([0.0, -1.0, 0.0]), shadow=True)
    image = render([MaterialGroup(floor, (0.5, 0.5, 0.5)), MaterialGroup(marker, (1.0, 0, 0))],
                   [sun], PinholeCamera((0, 3, -0.01), (0, 0, 0), 60, (32, 24)),
                   max_depth=2, spp=4)
    assert image[12, 4] == pytest.approx([0.25, 0.5, 1.0], abs=1e-4)  # albedo * colour * n.l
    # world +x is at the right of the engine's image (left-handed camera)
    assert image[12, 28] == pytest.approx([0.5, 0.0, 0.0], abs=1e-4)


def test_indirect_truth_of_an_emissive_wall_is_its_form_factor():
    """A floor point 1 from an emitting wall 100 high and 200 wide: the form factor is
    0.4943 (numerically integrated; 1/2 for an infinite wall), the light e * 0.4943."""
    floor = quad([0, 0, 0], [100, 0, 0], [0, 0, 100])
    wall = quad([1, 0, 0], [0, 100, 0], [0, 0, 100])
    triangles = np.concatenate([floor, wall])
    albedo = np.array([[1.0, 1.0, 1.0]] * 2 + [[0.0, 0.0, 0.0]] * 2)
    emission = np.array([[0.0, 0.0, 0.0]] * 2 + [[1.0, 0.5, 0.25]] * 2)
    lit = LitTriangles(triangles, face_normals(triangles), albedo, emission)
    got = trace_indirect(lit, [], np.zeros((1, 3)), np.array([[0.0, 1.0, 0.0]]),
                         IndirectSettings(rays=1024))
    assert got[0] == pytest.approx(0.4943 * np.array([1.0, 0.5, 0.25]), abs=0.015)


def test_indirect_truth_agrees_with_mitsuba_path_tracing(tmp_path):
    """One bounce off a sunlit red wall onto a white floor: the embree estimate at each
    floor pixel equals Mitsuba's (path, max_depth 3) minus its direct image (max_depth 2),
    divided by the floor's albedo."""
    from shadergen.render.truth.mitsuba import PinholeCamera, groups_by_material, render

    lit, lights = corner_scene()
    size = (24, 16)
    position, target, fov = (-2.0, 2.0, -2.5), (0.2, 0.2, 0.0), 50
    groups = groups_by_material(lit.triangles, lit.albedo, lit.emission)
    camera = PinholeCamera(position, target, fov, size)
    one = render(groups, lights, camera, max_depth=3, spp=256)
    direct = render(groups, lights, camera, max_depth=2, spp=256)
    engine = scene_camera(np.array(position), np.array(target), fov, size[0] / size[1], 0.1, 20)
    inverse = np.linalg.inv(engine.view_proj)
    x = (np.arange(size[0]) + 0.5) / size[0] * 2 - 1
    y = 1 - (np.arange(size[1]) + 0.5) / size[1] * 2
    xs, ys = np.meshgrid(x, y)
    far = np.stack([xs, ys, np.ones_like(xs), np.ones_like(xs)], axis=-1) @ inverse
    directions = far[..., :3] / far[..., 3:] - np.array(position)
    directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
    faces, distance = RayScene(lit.triangles).nearest(
        np.broadcast_to(np.array(position), directions.shape).reshape(-1, 3),
        directions.reshape(-1, 3))
    on_floor = (faces == 0) | (faces == 1)
    points = np.array(position) + directions.reshape(-1, 3) * distance[:, None]
    normals = np.broadcast_to([0.0, 1.0, 0.0], points.shape)
    truth, cache, traced = cached_indirect(lit, lights, points[on_floor], normals[on_floor],
                                           IndirectSettings(rays=256), tmp_path)
    assert traced and cache.is_file()
    again, _, traced_again = cached_indirect(lit, lights, points[on_floor], normals[on_floor],
                                             IndirectSettings(rays=256), tmp_path)
    assert not traced_again and np.array_equal(again, truth)
    reference = ((one - direct).reshape(-1, 3)[on_floor]) / 0.8
    assert on_floor.sum() > 100
    assert truth[:, 0].mean() > 5 * truth[:, 1].mean()      # red bleeds onto the floor
    assert truth.mean(axis=0) == pytest.approx(reference.mean(axis=0), rel=0.05, abs=2e-3)
    rmse = np.sqrt(np.mean((truth - reference) ** 2)) / reference.mean()
    assert rmse < 0.25


# ------------------------------------------------------------------ the VCT renderer

ROOT = Path(__file__).resolve().parent.parent
BLEED = ROOT / "samples" / "scenes" / "bleed.toml"
MESH_TYPES = ROOT / "tests" / "scenes" / "vct_mesh_types.toml"
FLOOR = ROOT / "tests" / "scenes" / "vct_floor.toml"


def pipeline_for(path: Path, variants=None, translator=None, **settings):
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.vct.pipeline import VctPipeline
    from shadergen.render.vct.programs import SHADERGEN
    from shadergen.render.vct.settings import VctSettings

    scene = load_render_scene(path)
    return scene, VctPipeline(scene, VctSettings(**settings), translator or SHADERGEN,
                              variants)


@pytest.fixture(scope="module")
def mesh_types():
    """The mesh-type scene voxelized and lit at 32^3."""
    from shadergen.render.vct.voxelize import read_voxels, voxelize

    scene, pipeline = pipeline_for(MESH_TYPES, voxels=32)
    voxelize(scene, pipeline.variants, pipeline.grid, pipeline.settings.emission_scale,
             pipeline.voxels)
    keep: list = []
    pipeline.inject(None, keep)
    data = read_voxels(pipeline.voxels, 32)
    data["radiance"] = pipeline.level_array(0)
    yield scene, pipeline, data
    pipeline.release()


def test_voxelize_covers_every_mesh_type_without_holes(mesh_types):
    """Points on every object's triangles (static, skinned, instanced) fall in written voxels:
    the conservative expansion leaves no pixel of a projection uncovered, so a wall is a
    closed layer (the voxel of each point, or its neighbour along the triangle's dominant
    axis: one fragment per pixel column)."""
    from shadergen.render.truth.raytrace import object_triangles

    scene, pipeline, data = mesh_types
    grid = pipeline.grid
    rng = np.random.default_rng(3)
    for obj in scene.objects:
        triangles = object_triangles(obj)
        normal = np.abs(face_normals(triangles))
        keep = np.linalg.norm(np.cross(triangles[:, 1] - triangles[:, 0],
                                       triangles[:, 2] - triangles[:, 0]), axis=1) > 1e-9
        triangles, normal = triangles[keep], normal[keep]
        weights = rng.dirichlet([1, 1, 1], size=(len(triangles), 8))
        points = np.einsum("tkc,tcd->tkd", weights, triangles).reshape(-1, 3)
        axis = np.repeat(np.argmax(normal, axis=1), 8)
        cell = np.floor((points - grid.origin) / grid.voxel).astype(int)
        found = data["count"][tuple(cell.T)] > 0
        for step in (-1, 1):
            other = cell.copy()
            other[np.arange(len(other)), axis] += step
            found |= data["count"][tuple(np.clip(other, 0, 31).T)] > 0
        assert found.all(), f"{obj.key} ({obj.mesh}): {np.count_nonzero(~found)} points uncovered"
    assert data["count"].max() <= 255


def test_voxels_hold_the_surfaces_albedo_normal_and_emission(mesh_types):
    _, _, data = mesh_types
    occupied = data["count"] > 0
    albedo, emission = data["albedo"][occupied], data["emission"][occupied]
    red = (albedo[:, 0] > 0.5) & (emission.sum(axis=1) == 0)
    assert np.median(albedo[red], axis=0) == pytest.approx([0.9, 0.1, 0.1], abs=2 / 255)
    # the tilted plane's normal: (0, 1, 0) turned 30 degrees about x, then 20 about y
    normal = data["normal"][occupied][red]
    assert np.median(normal[:, 1]) == pytest.approx(np.cos(np.radians(30)), abs=0.03)
    glowing = emission.sum(axis=1) > 0
    # emission 2 * (1, 0.5, 0.25), stored as a fraction of the scale 4
    assert np.median(emission[glowing], axis=0) == pytest.approx([0.5, 0.25, 0.125], abs=2 / 255)


def test_injection_is_the_engines_direct_light(mesh_types):
    """A white sun straight down: the plane's voxels send albedo * n.l (the light pre-pass's
    model); the boxes add their emission; empty voxels are transparent."""
    _, _, data = mesh_types
    occupied = data["count"] > 0
    radiance = data["radiance"]
    assert np.all(radiance[~occupied] == 0)
    assert np.all(radiance[occupied][:, 3] == 1)
    albedo = data["albedo"][occupied]
    normal = data["normal"][occupied]
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    red = (albedo[:, 0] > 0.5) & (data["emission"][occupied].sum(axis=1) == 0)
    expected = albedo[red] * np.clip(normal[red, 1:2], 0, 1)
    assert np.allclose(radiance[occupied][red, :3], expected, atol=1e-4)


def _mip_reference(level: np.ndarray, direction: int | None) -> np.ndarray:
    """The README's mip rules in numpy: the mean of the 2x2x2 children (isotropic), or per
    direction the front-to-back composite of each column's two children, averaged."""
    n = level.shape[0] // 2
    blocks = level.reshape(n, 2, n, 2, n, 2, 4)  # [x, i, y, j, z, k]
    if direction is None:
        return blocks.mean(axis=(1, 3, 5))
    axis = (1, 3, 5)[direction // 2]
    near = np.take(blocks, 0 if direction % 2 == 0 else 1, axis=axis)
    far = np.take(blocks, 1 if direction % 2 == 0 else 0, axis=axis)
    composite = near + (1 - near[..., 3:4]) * far
    remaining = {1: (2, 4), 3: (1, 4), 5: (1, 3)}[axis]  # the other two children axes
    return composite.mean(axis=remaining)


def test_mip_maps_follow_the_rules_and_both_anisotropic_kernels_agree():
    scene, pipeline = pipeline_for(BLEED, voxels=16, mips="aniso")
    simple = pipeline_for(BLEED, pipeline.variants, voxels=16, mips="aniso",
                          aniso_kernel="simple")[1]
    iso = pipeline_for(BLEED, pipeline.variants, voxels=16, mips="iso")[1]
    try:
        from shadergen.render.vct.voxelize import voxelize

        for each in (pipeline, simple, iso):
            keep: list = []
            voxelize(scene, each.variants, each.grid, 4.0, each.voxels)
            each.inject(None, keep)
            each.mips(keep)
        base = pipeline.level_array(0)
        assert base[..., 3].sum() > 100
        assert np.allclose(iso.level_array(1), _mip_reference(base, None), atol=1e-6)
        for direction in range(6):
            first = pipeline.level_array(0, direction)
            assert np.allclose(first, _mip_reference(base, direction), atol=1e-6)
            assert np.allclose(pipeline.level_array(1, direction),
                               _mip_reference(first, direction), atol=1e-6)
            for level in range(4):
                assert np.array_equal(pipeline.level_array(level, direction),
                                      simple.level_array(level, direction))
    finally:
        for each in (pipeline, simple, iso):
            each.release()


@pytest.fixture(scope="module")
def bleed_frame():
    """The open box's light pre-pass buffers at 64x48 and its one-bounce truth."""
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.vct.measure import indirect_truth, measured_frame

    scene = load_render_scene(BLEED)
    frame = measured_frame(scene, (64, 48))
    truth, _, _ = indirect_truth(frame, scene, rays=64)
    return scene, frame, truth


def test_both_translations_of_every_vct_shader_give_the_same_frame(bleed_frame):
    """shadergen's GLSL and glslang -> SPIR-V -> SPIRV-Cross's of every compute pass
    (inject, both mip kernels, trace, upsample) run the same frame to the same light."""
    from shadergen.render.vct.programs import SPIRV_CROSS

    scene, frame, _ = bleed_frame
    results = []
    variants = None
    # shadergen's simple kernel equals its optimised one (the mip test): not run again here
    for translator, kernel in ((None, "optimized"), (SPIRV_CROSS, "optimized"),
                               (SPIRV_CROSS, "simple")):
        _, pipeline = pipeline_for(BLEED, variants, translator, voxels=16, aniso_kernel=kernel,
                                   cones=4)
        variants = pipeline.variants
        try:
            results.append(pipeline.run(frame.buffers))
        finally:
            pipeline.release()
    reference = results[0]
    assert reference.indirect[frame.covered].mean() > 0.01
    for other in results[1:]:
        assert np.abs(other.indirect - reference.indirect).max() < 1e-4
        assert np.abs(other.ao - reference.ao).max() < 1e-4


def test_colour_bleeds_onto_the_floor_and_the_error_falls_with_resolution(bleed_frame):
    """The floor beside the red wall gets red light, beside the blue wall blue, as in the
    truth; the relative RMSE against the truth falls from 16^3 to 32^3."""
    from shadergen.render.vct.measure import errors

    scene, frame, truth = bleed_frame
    floor = frame.covered & (frame.normals[..., 1] > 0.9) & (frame.positions[..., 1] < 0.05)
    left = floor & (frame.positions[..., 0] < -0.9)
    right = floor & (frame.positions[..., 0] > 0.9)
    assert left.sum() > 20 and right.sum() > 20
    found = {}
    variants = None
    for voxels in (16, 32):
        _, pipeline = pipeline_for(BLEED, variants, voxels=voxels)
        variants = pipeline.variants
        try:
            result = pipeline.run(frame.buffers)
        finally:
            pipeline.release()
        found[voxels] = errors(result.indirect, result.ao, truth, np.ones_like(result.ao),
                               frame.covered)
        assert found[voxels]["nonfinite"] == 0
    indirect = result.indirect
    for image in (truth, indirect):
        red_left = image[left][:, 0].mean() / image[left][:, 2].mean()
        red_right = image[right][:, 0].mean() / image[right][:, 2].mean()
        assert red_left > 1.5 * red_right
    assert found[32]["rel_rmse"] < found[16]["rel_rmse"]
    assert found[32]["rel_rmse"] < 0.5


def test_a_lone_floor_does_not_light_itself():
    """A plane sees nothing of itself: the cones' footprint limit keeps trilinear filtering
    off the floor's own voxels (with a limit of 1/2 of the height instead of 1/3 the floor
    lit itself by ~0.13 at 64^3)."""
    from shadergen.render.vct.measure import measured_frame

    scene, pipeline = pipeline_for(FLOOR, voxels=64)
    frame = measured_frame(scene, (64, 48))
    found = {}
    try:
        for footprint in (0.33, 0.5):
            pipeline.settings = replace(pipeline.settings, footprint=footprint)
            found[footprint] = pipeline.run(frame.buffers).indirect[frame.covered]
    finally:
        pipeline.release()
    assert frame.covered.sum() > 500
    assert np.abs(found[0.33]).max() < 1e-4
    assert found[0.5].mean() > 0.05


def test_render_lpp_with_vct_through_the_cli(tmp_path):
    """`--gi vct --voxels N` adds the indirect light to the light buffer (AOV `indirect`)."""
    from shadergen.cli.main import main
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lpp.lighting import accumulate
    from shadergen.render.lpp.renderer import LightPrePass

    out = tmp_path / "indirect.npy"
    assert main(["render", "lpp", "--scene", str(BLEED), "--gi", "vct", "--voxels", "16",
                 "--size", "32x24", "--aov", "indirect", "-o", str(out)]) == 0
    indirect = np.load(out)
    assert indirect.shape == (24, 32, 3) and indirect.max() > 0.05
    scene = load_render_scene(BLEED)
    renderer = LightPrePass(scene, (32, 24), options={"gi": "vct", "voxels": 16})
    frame = renderer.render()
    assert np.allclose(frame.targets["indirect"], indirect, atol=1e-6)
    direct = accumulate(scene, renderer.camera, frame.targets["gbuffer"], frame.targets["depth"],
                        renderer.shadow_map(renderer.split_transparent()[0], 256),
                        frame.targets["ao"][..., 0])
    assert np.allclose(frame.targets["light"][..., :3] - direct[..., :3], indirect, atol=1e-5)
    with pytest.raises(SystemExit) as usage:
        main(["render", "lpp", "--scene", str(BLEED), "--gi", "vct", "--voxels", "48",
              "-o", str(tmp_path / "x.png")])
    assert usage.value.code == 2


def test_forward_refuses_vct_which_needs_the_light_buffer(tmp_path, capsys):
    """One `--gi` option serves both renderers; cone tracing feeds the light pre-pass's
    light buffer, so the forward renderer says so instead of ignoring it."""
    from shadergen.cli.main import main

    assert main(["render", "forward", "--scene", str(BLEED), "--gi", "vct", "--size", "16x12",
                 "-o", str(tmp_path / "x.png")]) == 1
    assert "--gi vct needs the light pre-pass renderer" in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


def test_voxelize_is_built_on_request_and_validates(tmp_path, monkeypatch):
    """`--pass voxelize` builds (HLSL and GLSL, validated by glslang) for samples with
    an alpha test, emission and vertex displacement, and skips the transparent one; a
    build that names no pass leaves it out (`default = false`)."""
    from shadergen.cli.main import main

    monkeypatch.chdir(ROOT)
    samples = [f"samples/{name}.surf.hlsl" for name in
               ("emissive", "foliage_alphatest", "glass", "vertex_displaced")]
    out = tmp_path / "out"
    assert main(["build", "-q", "--no-cache", "-I", "samples", "--pass", "voxelize", "--mesh",
                 "static", "--target", "all", "-o", str(out), *samples]) == 0
    built = sorted(p.parent.name for p in out.glob("*/voxelize.static.json"))
    opaque = [Path(s).name.split(".")[0] for s in samples if "glass" not in s]
    assert built == sorted(opaque)
    import json

    import jsonschema

    from shadergen.codegen.reflection import SCHEMA_PATH

    reflection = json.loads((out / "emissive" / "voxelize.static.json").read_text())
    jsonschema.validate(reflection, json.loads(SCHEMA_PATH.read_text()))
    image = reflection["glsl"]["images"][0]
    assert (image["name"], image["format"], image["binding"]) == ("voxelData", "r32ui", 4)
    plain = tmp_path / "plain"
    assert main(["build", "-q", "--no-cache", "-I", "samples", "--mesh", "static", "-o",
                 str(plain), "samples/seed.surf.hlsl"]) == 0
    assert not list(plain.glob("*/voxelize.*"))
