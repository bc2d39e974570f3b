"""Ray-traced ambient occlusion: the ground truth screen-space AO is measured against.

At each covered pixel's G-buffer position p and normal n, the visibility is the
fraction of cosine-weighted hemisphere rays from p that meet no triangle within
the AO radius R:

    V(p) = 1/pi * integral over the hemisphere of [no hit within R along w] (n . w) dw

which is what a cosine-weighted horizon integral (GTAO) estimates and what the
ambient term is multiplied by.  1 = unoccluded, 0 = fully occluded; pixels with
no geometry are NaN.  Traced by embree (`raytrace.RayScene`) against the scene's
world-space triangles: independent of the rasteriser and of any SSAO code.

Results are cached on disk (`~/.cache/shadergen/truth/ao`, or a given folder) as
.npy files keyed by a content hash of everything they depend on: the triangles,
the positions and normals, the settings and this module's version.  `shadergen
truth ao --scene S` (cli/truth.py) regenerates one.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from shadergen.render.truth.cache import cached_array, truth_cache_dir
from shadergen.render.truth.raytrace import RayScene, cosine_hemisphere, offset_origins

VERSION = 1  # bump when the estimator changes: old cache entries stop matching
PIXELS_PER_BATCH = 4096


@dataclass(frozen=True)
class AoTruthSettings:
    """What the estimate depends on besides the geometry."""

    radius: float
    rays: int = 256
    seed: int = 0
    epsilon: float = 0.0  # origin offset along n; 0: 1e-3 of the radius, at most 1e-3

    def offset(self) -> float:
        return self.epsilon if self.epsilon > 0 else min(1e-3 * self.radius, 1e-3)


def trace_ao(rays: RayScene, positions: np.ndarray, normals: np.ndarray,
             settings: AoTruthSettings) -> np.ndarray:
    """(N,) visibility for (N, 3) world positions and unit normals."""
    rng = np.random.default_rng(settings.seed)
    out = np.empty(len(positions))
    for start in range(0, len(positions), PIXELS_PER_BATCH):
        part = slice(start, start + PIXELS_PER_BATCH)
        p, n = positions[part], normals[part]
        directions = cosine_hemisphere(n, settings.rays, rng)
        origins = np.repeat(offset_origins(p, n, settings.offset()), settings.rays, axis=0)
        blocked = rays.occluded(origins, directions.reshape(-1, 3), settings.radius)
        out[part] = 1.0 - blocked.reshape(len(p), settings.rays).mean(axis=1)
    return out


def ao_image(rays: RayScene, positions: np.ndarray, normals: np.ndarray,
             covered: np.ndarray, settings: AoTruthSettings) -> np.ndarray:
    """(H, W) visibility from (H, W, 3) world positions and normals; NaN where uncovered."""
    image = np.full(covered.shape, np.nan)
    n = normals[covered]
    n = n / np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
    image[covered] = trace_ao(rays, positions[covered], n, settings)
    return image


def cache_key(triangles: np.ndarray, positions: np.ndarray, normals: np.ndarray,
              covered: np.ndarray, settings: AoTruthSettings) -> str:
    """The content hash of every input of `ao_image`."""
    digest = hashlib.sha256(f"ao-truth v{VERSION} {sorted(asdict(settings).items())}".encode())
    for array in (triangles, positions, normals, covered):
        data = np.ascontiguousarray(array)
        digest.update(f"{data.dtype}{data.shape}".encode())
        digest.update(data.tobytes())
    return digest.hexdigest()[:32]


def default_cache_dir() -> Path:
    return truth_cache_dir("ao")


def cached_ao_image(triangles: np.ndarray, positions: np.ndarray, normals: np.ndarray,
                    covered: np.ndarray, settings: AoTruthSettings,
                    cache_dir: Path | None = None, force: bool = False
                    ) -> tuple[np.ndarray, Path, bool]:
    """(image, cache file, whether it was traced now): read from the cache or trace and store."""
    folder = cache_dir or default_cache_dir()
    path = folder / f"{cache_key(triangles, positions, normals, covered, settings)}.npy"
    return cached_array(path, lambda: ao_image(RayScene(triangles), positions, normals,
                                               covered, settings), force)
