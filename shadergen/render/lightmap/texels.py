"""The texels to bake: every covered texel of every chart with its world position and normals."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadergen.render.lightmap.raster import Coverage, rasterize
from shadergen.render.lightmap.scene import BakeScene

OFFSET = 1e-3  # rays from a texel leave the surface by this much (scene units)


@dataclass
class Texels:
    """Covered texels of all charts, flattened (X entries), and the charts' resolution."""

    resolution: int
    chart: np.ndarray        # (X,) chart index
    row: np.ndarray          # (X,) j: v = (j + 0.5) / R
    col: np.ndarray          # (X,) i: u = (i + 0.5) / R
    triangle: np.ndarray     # (X,) bake-scene triangle
    position: np.ndarray     # (X, 3) world space, on the triangle
    normal: np.ndarray       # (X, 3) interpolated vertex normal, unit
    face_normal: np.ndarray  # (X, 3) the triangle's normal, on the side of `normal`

    def __len__(self) -> int:
        return len(self.chart)

    def ray_origins(self) -> np.ndarray:
        """Where rays from the texels start: just off the surface, on the normal's side."""
        return self.position + self.face_normal * OFFSET

    def take(self, index: np.ndarray | slice) -> Texels:
        return Texels(self.resolution, *(getattr(self, k)[index] for k in (
            "chart", "row", "col", "triangle", "position", "normal", "face_normal")))


def texels(scene: BakeScene, resolution: int) -> Texels:
    """Rasterize each chart's uv1 (conservatively) and place its texels in the world."""
    return place(scene, resolution, [rasterize(uv, resolution) for uv in chart_uvs(scene)])


def chart_uvs(scene: BakeScene) -> list[np.ndarray]:
    return [scene.uv[c.first:c.first + c.count] for c in scene.charts]


def place(scene: BakeScene, resolution: int, coverages: list[Coverage]) -> Texels:
    """The covered texels of every chart's coverage, in world space."""
    columns: dict[str, list[np.ndarray]] = {k: [] for k in ("chart", "row", "col", "tri", "bary")}
    for number, (chart, coverage) in enumerate(zip(scene.charts, coverages, strict=True)):
        rows, cols = np.nonzero(coverage.covered)
        columns["chart"].append(np.full(len(rows), number))
        columns["row"].append(rows)
        columns["col"].append(cols)
        columns["tri"].append(coverage.triangle[rows, cols] + chart.first)
        columns["bary"].append(coverage.bary[rows, cols])
    chart, row, col, tri = (np.concatenate(columns[k]).astype(np.int64)
                            for k in ("chart", "row", "col", "tri"))
    bary = np.concatenate(columns["bary"])
    corners = scene.triangles[tri].astype(np.float64)
    position = np.einsum("xk,xkc->xc", bary, corners)
    normal = np.einsum("xk,xkc->xc", bary, scene.vertex_normals[tri])
    face = scene.face_normals[tri]
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.where(length > 1e-8, normal / np.maximum(length, 1e-30), face)
    face = np.where((np.sum(face * normal, axis=1) < 0.0)[:, None], -face, face)
    return Texels(resolution, chart, row, col, tri, position, normal, face)
