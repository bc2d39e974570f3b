"""Voxel cone tracing (issue 16): the ground truths (Mitsuba scene, one-bounce indirect light)."""

from __future__ import annotations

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
