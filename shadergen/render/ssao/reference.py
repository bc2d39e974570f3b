"""The article's paired-angle AO in numpy, step for step as angle_ao.ps.hlsl does it.

Not a renderer: the unit test's second opinion on the shader's math (pattern,
pink points, pair weights, tangent clamping, the arc-cosines) on small images.
Inputs and output are in the chain's GL texel order (row 0 at the bottom):
the AO-resolution position (h, w, 4) and normal (h, w, 4) targets of prepare.
"""

from __future__ import annotations

import numpy as np

BAYER4 = np.array([0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5], float)


def acos_approx(x: np.ndarray, mode: str) -> np.ndarray:
    """The four arc-cosines of common.hlsli."""
    x = np.clip(x, -1.0, 1.0)
    if mode == "linear":
        return np.pi * (1 - x) / 2
    if mode == "quadratic":
        return np.pi * (1 - np.sign(x) * x * x) / 2
    if mode == "polynomial":
        a = np.abs(x)
        r = np.sqrt(1 - a) * (1.5707288 + a * (-0.2121144 + a * (0.0742610 - 0.0187293 * a)))
        return np.where(x >= 0, r, np.pi - r)
    return np.arccos(x)


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.sqrt(np.maximum(np.sum(v * v, axis=-1, keepdims=True), 1e-12))


def _plane_point(p, valid, far):
    u = p - valid
    ru = np.cross(far, u)
    denominator = np.sum(ru * ru, axis=-1, keepdims=True)
    t = np.where(denominator > 1e-12,
                 np.sum(np.cross(p, u) * ru, axis=-1, keepdims=True)
                 / np.maximum(denominator, 1e-30), -1.0)
    return np.where(t > 0, far * t, 2 * p - valid)


def angle_ao(positions: np.ndarray, normals: np.ndarray, proj_y: float, radius: float,
             far_start: float, far_end: float, max_pixels: float, min_pixels: float = 1.0,
             pairs: int = 6, rotations: int = 16, acos: str = "exact",
             use_normals: bool = False) -> np.ndarray:
    """(h, w) visibility of every texel, as the kernel computes it."""
    height, width = positions.shape[:2]
    ys, xs = np.mgrid[0:height, 0:width]
    p = positions[..., :3].astype(np.float64)
    covered = positions[..., 3] > 0
    v = _normalize(-p)
    z = np.where(covered, p[..., 2], 1.0)
    radius_pixels = np.clip(radius * proj_y * 0.5 * height / z, min_pixels, max_pixels)
    rotation = np.mod(BAYER4[(ys & 3) * 4 + (xs & 3)], rotations) / rotations
    n = normals[..., :3].astype(np.float64)

    def load(x, y):
        inside = (x >= 0) & (y >= 0) & (x < width) & (y < height)
        value = positions[np.clip(y, 0, height - 1), np.clip(x, 0, width - 1)].astype(float)
        return np.where(inside[..., None], value, 0.0)

    def farness(sample):
        difference = np.abs(sample[..., 2] - p[..., 2])
        far = np.clip((difference - far_start) / max(far_end - far_start, 1e-6), 0, 1)
        return np.where(sample[..., 3] <= 0, 1.0, far)

    def cosine_to(s):
        d = s - p
        return np.sum(d * v, axis=-1) / np.sqrt(np.maximum(np.sum(d * d, axis=-1), 1e-12))

    total = np.zeros((height, width))
    weights = np.zeros((height, width))
    for k in range(pairs):
        angle = np.pi * (k + rotation) / pairs
        direction = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
        distance = 0.15 + 0.85 * ((0.5 + 0.618034 * k) % 1.0)
        offset = np.round(direction * np.maximum(distance * radius_pixels, 1.0)[..., None])
        offset = offset.astype(int)
        a = load(xs + offset[..., 0], ys + offset[..., 1])
        b = load(xs - offset[..., 0], ys - offset[..., 1])
        far_a, far_b = farness(a), farness(b)
        weight = np.where(far_a >= 1, 0.0, 0.5) + np.where(far_b >= 1, 0.0, 0.5)
        sa, sb = a[..., :3], b[..., :3]
        a_side = (far_a >= far_b)[..., None]
        moved_a = np.where((far_a > 0)[..., None],
                           sa + (_plane_point(p, sb, sa) - sa) * far_a[..., None], sa)
        moved_b = sb + (_plane_point(p, sa, sb) - sb) * far_b[..., None]
        sa, sb = np.where(a_side, moved_a, sa), np.where(a_side, sb, moved_b)
        cos_a, cos_b = cosine_to(sa), cosine_to(sb)
        if use_normals:
            d3 = np.concatenate([direction, np.zeros((height, width, 1))], axis=-1)
            slice_normal = _normalize(np.cross(p, d3))
            projected = n - slice_normal * np.sum(n * slice_normal, axis=-1, keepdims=True)
            tangent = np.cross(slice_normal, projected)
            side = d3 - v * np.sum(d3 * v, axis=-1, keepdims=True)
            sign = np.where(np.sum(tangent * side, axis=-1) >= 0, 1.0, -1.0)
            tangent = tangent * (sign / np.sqrt(np.maximum(np.sum(tangent * tangent, -1),
                                                           1e-12)))[..., None]
            cos_a = np.maximum(cos_a, np.sum(tangent * v, axis=-1))
            cos_b = np.maximum(cos_b, -np.sum(tangent * v, axis=-1))
        ao = np.minimum((acos_approx(cos_a, acos) + acos_approx(cos_b, acos)) / np.pi, 1.0)
        used = weight > 0
        total += np.where(used, weight * ao, 0.0)
        weights += np.where(used, weight, 0.0)
    result = np.where(weights > 0, total / np.maximum(weights, 1e-30), 1.0)
    return np.where(covered, result, 1.0)
