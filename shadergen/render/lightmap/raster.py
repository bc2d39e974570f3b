"""CPU rasterization in lightmap UV space: which triangle covers each texel, and where.

Texel `[j, i]` of an R x R lightmap has its centre at uv `((i + 0.5) / R, (j + 0.5) / R)`
(row 0 at v = 0).  Coverage is conservative: a texel whose square a triangle
touches (its centre within half a texel diagonal of the triangle) belongs to the
nearest such triangle, at the closest point of that triangle, so chart edges and
seams get a world position too.  `dilate` then spreads baked values outwards so a
bilinear lookup anywhere inside a chart reads no empty texel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

REACH = 0.5 * np.sqrt(2.0)  # half a texel diagonal, in texels


@dataclass
class Coverage:
    """Per texel of one chart: triangle (-1 none), barycentrics, distance in texels (0 inside)."""

    triangle: np.ndarray    # (R, R) int
    bary: np.ndarray        # (R, R, 3)
    distance: np.ndarray    # (R, R)

    @property
    def covered(self) -> np.ndarray:
        return self.triangle >= 0


def rasterize(uv: np.ndarray, size: int, conservative: bool = True) -> Coverage:
    """Cover an R x R grid with the UV triangles `uv` (K, 3, 2); triangle numbers index `uv`."""
    triangle = np.full((size, size), -1, np.int64)
    bary = np.zeros((size, size, 3))
    distance = np.full((size, size), np.inf)
    reach = REACH if conservative else 0.0
    texel = np.asarray(uv, np.float64) * size - 0.5       # corners in texel-centre units
    for k, (a, b, c) in enumerate(texel):
        low = np.floor(np.minimum(np.minimum(a, b), c) - reach).astype(int)
        high = np.ceil(np.maximum(np.maximum(a, b), c) + reach).astype(int)
        low, high = np.maximum(low, 0), np.minimum(high, size - 1)
        if np.any(high < low):
            continue
        xs, ys = np.meshgrid(np.arange(low[0], high[0] + 1), np.arange(low[1], high[1] + 1))
        points = np.stack([xs, ys], axis=-1).astype(np.float64)
        weights, gap = _closest(points, a, b, c)
        if weights is None:
            continue
        better = (gap <= reach + 1e-9) & (gap < distance[ys, xs] - 1e-12)
        if not conservative:
            better &= gap <= 0.0
        triangle[ys[better], xs[better]] = k
        bary[ys[better], xs[better]] = weights[better]
        distance[ys[better], xs[better]] = gap[better]
    return Coverage(triangle, bary, distance)


def _closest(points: np.ndarray, a, b, c) -> tuple[np.ndarray | None, np.ndarray]:
    """Barycentrics of the closest point of triangle abc to each point, and the distance."""
    e1, e2 = b - a, c - a
    area = e1[0] * e2[1] - e1[1] * e2[0]
    if abs(area) < 1e-12:
        return None, np.empty(0)
    d = points - a
    l1 = (d[..., 0] * e2[1] - d[..., 1] * e2[0]) / area
    l2 = (e1[0] * d[..., 1] - e1[1] * d[..., 0]) / area
    weights = np.stack([1.0 - l1 - l2, l1, l2], axis=-1)
    inside = np.all(weights >= 0.0, axis=-1)
    gap = np.where(inside, 0.0, np.inf)
    best = weights.copy()
    corners = (a, b, c)
    for i in range(3):
        p, q = corners[i], corners[(i + 1) % 3]
        edge = q - p
        t = np.clip(np.sum((points - p) * edge, axis=-1) / max(float(edge @ edge), 1e-30), 0, 1)
        near = p + t[..., None] * edge
        dist = np.linalg.norm(points - near, axis=-1)
        take = ~inside & (dist < gap)
        gap = np.where(take, dist, gap)
        on_edge = np.zeros_like(weights)
        on_edge[..., i] = 1.0 - t
        on_edge[..., (i + 1) % 3] = t
        best = np.where(take[..., None], on_edge, best)
    return best, gap


def dilate(values: np.ndarray, filled: np.ndarray,
           passes: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """Give empty texels next to filled ones the mean of their filled 8-neighbours, `passes` times.

    `values` (R, R, ...) and `filled` (R, R) bool; returns both, grown.
    """
    values, filled = values.copy(), filled.copy()
    size_y, size_x = filled.shape
    for _ in range(passes):
        total = np.zeros_like(values, dtype=np.float64)
        count = np.zeros(filled.shape)
        padded_v = np.pad(values, [(1, 1), (1, 1)] + [(0, 0)] * (values.ndim - 2))
        padded_f = np.pad(filled, 1)
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                if dx == 0 and dy == 0:
                    continue
                f = padded_f[1 + dy:1 + dy + size_y, 1 + dx:1 + dx + size_x]
                v = padded_v[1 + dy:1 + dy + size_y, 1 + dx:1 + dx + size_x]
                total += np.where(f.reshape(f.shape + (1,) * (values.ndim - 2)), v, 0.0)
                count += f
        grow = ~filled & (count > 0)
        shape = (-1,) + values.shape[2:]
        values[grow] = (total[grow].reshape(shape) /
                        count[grow].reshape((-1,) + (1,) * (values.ndim - 2)))
        filled |= grow
    return values, filled
