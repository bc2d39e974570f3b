"""Small bake scenes with known answers for the lightmap tests."""

from __future__ import annotations

import numpy as np

from shadergen.render.core.scene_file import Light
from shadergen.render.lightmap.scene import BakeScene, Chart
from shadergen.render.lightmap.texels import Texels


def quad(half: float, height: float, facing_up: bool) -> tuple[np.ndarray, np.ndarray]:
    """Two triangles of a square [-half, half]^2 at y = height, and their uv1 in [0, 1]^2."""
    corners = np.array([[-half, height, -half], [half, height, -half], [half, height, half],
                        [-half, height, half]])
    order = [[0, 2, 1], [0, 3, 2]] if facing_up else [[0, 1, 2], [0, 2, 3]]
    triangles = corners[order]
    uv = (triangles[..., [0, 2]] + half) / (2 * half)
    return triangles, uv


def scene(parts: list[tuple[np.ndarray, np.ndarray, tuple, tuple]],
          lights: list[Light]) -> BakeScene:
    """One chart per part (triangles, uv, albedo, emission)."""
    tris, uvs, albedo, emission, chart_of, charts = [], [], [], [], [], []
    first = 0
    for number, (t, uv, rho, e) in enumerate(parts):
        tris.append(t)
        uvs.append(uv)
        albedo.append(np.tile(rho, (len(t), 1)))
        emission.append(np.tile(e, (len(t), 1)))
        chart_of.append(np.full(len(t), number))
        charts.append(Chart(f"part{number}", f"object{number}", "test.surf.hlsl", None, first,
                            len(t)))
        first += len(t)
    triangles = np.concatenate(tris)
    normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    points = triangles.reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    return BakeScene(triangles.astype(np.float32), np.repeat(normal[:, None], 3, axis=1),
                     np.concatenate(uvs), np.concatenate(albedo), np.concatenate(emission),
                     np.concatenate(chart_of), charts, lights, (low + high) / 2,
                     float(np.linalg.norm(high - low) / 2) + 1e-3)


def probes(points: np.ndarray, normals: np.ndarray) -> Texels:
    """Texel-like probes in free space (chart 0, texel 0): the final gather needs only these."""
    n = len(points)
    zeros = np.zeros(n, np.int64)
    return Texels(1, zeros, zeros, zeros, zeros, np.asarray(points, float),
                  np.asarray(normals, float), np.asarray(normals, float))


def square_view_factor(half: float, height: float) -> float:
    """A point facing a parallel square (half-width `half`, `height` away, centred): 4 corner
    rectangles, each (1/2pi)(A/sqrt(1+A^2) atan(B/sqrt(1+A^2)) + B/sqrt(1+B^2) atan(...))."""
    a = b = half / height
    corner = (a / np.sqrt(1 + a * a) * np.arctan(b / np.sqrt(1 + a * a)) +
              b / np.sqrt(1 + b * b) * np.arctan(a / np.sqrt(1 + b * b))) / (2 * np.pi)
    return 4 * corner
