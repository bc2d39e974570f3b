"""Direction sampling around normals, vectorised: orthonormal frames, cosine and uniform lobes."""

from __future__ import annotations

import numpy as np


def frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents completing each unit normal (..., 3) to a frame (Duff et al. 2017)."""
    x, y, z = normals[..., 0], normals[..., 1], normals[..., 2]
    sign = np.where(z >= 0.0, 1.0, -1.0)
    a = -1.0 / (sign + z)
    b = x * y * a
    tangent = np.stack([1.0 + sign * x * x * a, sign * b, -sign * x], axis=-1)
    bitangent = np.stack([b, sign + y * y * a, -y], axis=-1)
    return tangent, bitangent


def cosine(normals: np.ndarray, u1: np.ndarray, u2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cosine-weighted directions about `normals` from uniforms; returns (directions, cos)."""
    r = np.sqrt(u1)
    phi = 2.0 * np.pi * u2
    cos = np.sqrt(np.maximum(1.0 - u1, 0.0))
    return _to_world(normals, r * np.cos(phi), r * np.sin(phi), cos), cos


def uniform_sphere(u1: np.ndarray, u2: np.ndarray) -> np.ndarray:
    z = 1.0 - 2.0 * u1
    r = np.sqrt(np.maximum(1.0 - z * z, 0.0))
    phi = 2.0 * np.pi * u2
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)


def stratified(rng: np.random.Generator, shape: tuple[int, ...],
               count: int) -> tuple[np.ndarray, np.ndarray]:
    """`count` jittered uniforms per leading index, on a sqrt(count) grid when square.

    Returns (u1, u2) of shape shape + (count,); a random shuffle per row keeps the
    strata unbiased when only some samples of a row are used.
    """
    side = int(np.sqrt(count))
    if side * side != count:
        return rng.random(shape + (count,)), rng.random(shape + (count,))
    cells = np.arange(count)
    u1 = (cells // side + rng.random(shape + (count,))) / side
    u2 = (cells % side + rng.random(shape + (count,))) / side
    return u1, u2


def _to_world(normals, a, b, c) -> np.ndarray:
    tangent, bitangent = frames(normals)
    return tangent * a[..., None] + bitangent * b[..., None] + normals * c[..., None]
