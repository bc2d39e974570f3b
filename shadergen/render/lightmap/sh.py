"""L1 spherical harmonics: the basis, Monte Carlo projection, irradiance reconstructions, fp16.

Coefficients per colour channel are `(c0, cx, cy, cz)` against the real SH basis
`Y00 = 1/(2 sqrt(pi))`, `Y1i = sqrt(3/(4 pi)) * w_i` (w the unit direction), so a
radiance field is approximated as `L(w) = c0 Y00 + sum_i c1i Y1 w_i`.  Arrays of
coefficients have shape `(..., 3, 4)`: channel (R, G, B) then coefficient.

Irradiance for a normal n is `E(n) = integral L(w) max(0, n.w) dw`; the
reconstructions below approximate it from the four coefficients:

- `linear`: the exact convolution of the L1 radiance with the clamped cosine
  (Ramamoorthi-Hanrahan bands 0 and 1): `E = pi Y00 c0 + 2 pi / 3 Y1 c1 . n`.  It
  goes negative opposite a strong direction.
- `geomerics`: Hazel's non-linear reconstruction (Geomerics, "Reconstructing
  diffuse lighting from SH"): a `q^p` lobe along the L1 direction whose sharpness
  follows |L1| / L0, never negative, exact for the DC term.
- `zh3`: Roughton's "ZH3" (2024) with a hallucinated quadratic zonal coefficient
  along the L1 direction, `c2 = c0 (0.08 r + 0.6 r^2)`, r = |c1| / c0.
"""

from __future__ import annotations

import numpy as np

Y00 = 0.5 / np.sqrt(np.pi)
Y1 = np.sqrt(3.0 / (4.0 * np.pi))
FP16_MAX = float(np.finfo(np.float16).max)
RECONSTRUCTIONS = ("linear", "geomerics", "zh3")


def basis(directions: np.ndarray) -> np.ndarray:
    """The four basis functions at unit `directions` (..., 3) -> (..., 4)."""
    return np.concatenate([np.full(directions.shape[:-1] + (1,), Y00), Y1 * directions], axis=-1)


def project(directions: np.ndarray, radiance: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Monte Carlo projection: sum over samples of radiance * Y(w) * weight (weight = 1/(n pdf)).

    `directions` (T, M, 3), `radiance` (T, M, 3), `weights` (T, M) -> (T, 3, 4), in
    float64 so millions of samples accumulate without loss.
    """
    weighted = radiance.astype(np.float64) * weights[..., None]
    out = np.empty(weighted.shape[:1] + (3, 4))
    out[..., 0] = Y00 * weighted.sum(axis=1)
    out[..., 1:] = Y1 * np.einsum("tmc,tmi->tci", weighted, directions.astype(np.float64))
    return out


def irradiance(coefficients: np.ndarray, normals: np.ndarray, method: str = "linear") -> np.ndarray:
    """Irradiance (..., 3) for unit `normals` (..., 3) from `coefficients` (..., 3, 4)."""
    c = np.asarray(coefficients, np.float64)
    n = np.asarray(normals, np.float64)[..., None, :]
    c0, c1 = c[..., 0], c[..., 1:]
    if method == "linear":
        return np.pi * Y00 * c0 + 2.0 * np.pi / 3.0 * Y1 * np.sum(c1 * n, axis=-1)
    length = np.linalg.norm(c1, axis=-1)
    axis = c1 / np.maximum(length, 1e-30)[..., None]
    cos = np.sum(axis * n, axis=-1)
    if method == "geomerics":
        mean = Y00 * c0                       # the mean radiance over the sphere
        r1 = Y1 * length / 3.0                # Hazel's |R1|: linear E / pi = R0 + 2 R1.n
        ratio = np.clip(r1 / np.maximum(mean, 1e-30), 0.0, 1.0)
        q = 0.5 * (1.0 + cos)
        p = 1.0 + 2.0 * ratio
        a = (1.0 - ratio) / (1.0 + ratio)
        value = np.pi * mean * (a + (1.0 - a) * (p + 1.0) * np.power(q, p))
        return np.where(mean > 0.0, value, 0.0)
    if method == "zh3":
        ratio = length / np.maximum(np.abs(c0), 1e-30)
        c2 = c0 * (0.08 * ratio + 0.6 * ratio * ratio)
        y20 = np.sqrt(5.0 / (16.0 * np.pi)) * (3.0 * cos * cos - 1.0)
        return irradiance(c, normals, "linear") + np.pi / 4.0 * c2 * y20
    raise ValueError(f"unknown SH reconstruction '{method}'; known: {', '.join(RECONSTRUCTIONS)}")


def to_fp16(coefficients: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Coefficients as float16: non-finite texels zeroed, the rest clamped to +-65504.

    Returns the array and the counts of rejected (non-finite) and clamped texels, so
    no overflow or NaN ever reaches a texture and the bake can say how often it happened.
    """
    c = np.asarray(coefficients, np.float64)
    bad = ~np.all(np.isfinite(c), axis=(-2, -1))
    c = np.where(bad[..., None, None], 0.0, c)
    over = np.any(np.abs(c) > FP16_MAX, axis=(-2, -1))
    return np.clip(c, -FP16_MAX, FP16_MAX).astype(np.float16), int(bad.sum()), int(over.sum())
