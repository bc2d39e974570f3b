"""Ray-traced one-bounce indirect irradiance: the ground truth voxel cone tracing approximates.

At a surface point p with normal n the indirect light, in the light buffer's units
(lpp/lighting.py: rgb is what a white surface shows, i.e. irradiance / pi), is

    I(p) = 1/pi * integral over the hemisphere of L1(hit(p, w)) (n . w) dw

where L1(x) is the light the surface at x sends out after one bounce, by the engine's own
direct-light model: albedo(x) * sum over lights of colour * max(0, n_x . l) * v + emission(x)
(directional lights: v = 1 or, with `shadow`, whether a ray towards the light is free;
point lights: v = (1 - d / range)^2, unshadowed, as the light pre-pass draws them).  The
ambient term is not light and is left out.  Surfaces look the same from both sides (as
the engine's planes do).  Estimated with stratified cosine-weighted rays through embree
(raytrace.py), independent of the rasteriser and of any voxel; cross-validated against
Mitsuba 3's path tracer (mitsuba.py) in tests/test_vct.py.

Cached like the AO truth (`~/.cache/shadergen/truth/indirect`) by a content hash of every
input.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import Light
from shadergen.render.truth.cache import cached_array, truth_cache_dir
from shadergen.render.truth.raytrace import RayScene, cosine_hemisphere, offset_origins

VERSION = 1
PIXELS_PER_BATCH = 2048


@dataclass(frozen=True)
class IndirectSettings:
    rays: int = 256
    seed: int = 0
    epsilon: float = 1e-3  # origin offset along normals (scene units)


@dataclass
class LitTriangles:
    """Triangles (T, 3, 3) with their front normal, albedo and emission (each (T, 3))."""

    triangles: np.ndarray
    normals: np.ndarray
    albedo: np.ndarray
    emission: np.ndarray

    def arrays(self) -> tuple[np.ndarray, ...]:
        return self.triangles, self.normals, self.albedo, self.emission


def face_normals(triangles: np.ndarray) -> np.ndarray:
    t = triangles.astype(np.float64)
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)


def outgoing(rays: RayScene, lit: LitTriangles, lights: Sequence[Light], points: np.ndarray,
             faces: np.ndarray, epsilon: float) -> np.ndarray:
    """(N, 3) L1 at `points` on triangles `faces`: one bounce of the engine's direct light."""
    normal = lit.normals[faces]
    direct = np.zeros((len(points), 3))
    for light in lights:
        if light.kind == "directional":
            to_light = -np.asarray(light.direction, float)
            to_light = np.broadcast_to(to_light / np.linalg.norm(to_light), points.shape)
            weight = np.ones(len(points))
        else:
            offset = np.asarray(light.position, float) - points
            distance = np.linalg.norm(offset, axis=1)
            to_light = offset / np.maximum(distance[:, None], 1e-12)
            weight = np.clip(1.0 - distance / light.range, 0.0, 1.0) ** 2
        cosine = np.sum(normal * to_light, axis=1)
        # both sides look alike: a ray may land on the back; the light sees the front
        ndl = np.clip(cosine, 0.0, 1.0)
        if light.kind == "directional" and light.shadow:
            lit_now = ndl > 0
            if lit_now.any():
                origins = offset_origins(points[lit_now], normal[lit_now], epsilon)
                blocked = rays.occluded(origins, np.ascontiguousarray(to_light[lit_now]))
                weight = weight.copy()
                weight[np.flatnonzero(lit_now)[blocked]] = 0.0
        direct += np.asarray(light.color, float) * (ndl * weight)[:, None]
    return lit.albedo[faces] * direct + lit.emission[faces]


def trace_indirect(lit: LitTriangles, lights: Sequence[Light], positions: np.ndarray,
                   normals: np.ndarray, settings: IndirectSettings) -> np.ndarray:
    """(N, 3) one-bounce indirect light at (N, 3) positions with unit normals."""
    rays = RayScene(lit.triangles)
    rng = np.random.default_rng(settings.seed)
    out = np.zeros((len(positions), 3))
    for start in range(0, len(positions), PIXELS_PER_BATCH):
        part = slice(start, start + PIXELS_PER_BATCH)
        p, n = positions[part], normals[part]
        directions = cosine_hemisphere(n, settings.rays, rng).reshape(-1, 3)
        origins = np.repeat(offset_origins(p, n, settings.epsilon), settings.rays, axis=0)
        face, distance = rays.nearest(origins, directions)
        hit = face >= 0
        radiance = np.zeros((len(origins), 3))
        if hit.any():
            points = origins[hit] + directions[hit] * distance[hit, None]
            radiance[hit] = outgoing(rays, lit, lights, points, face[hit], settings.epsilon)
        out[part] = radiance.reshape(len(p), settings.rays, 3).mean(axis=1)
    return out


def cache_key(lit: LitTriangles, lights: Sequence[Light], positions: np.ndarray,
              normals: np.ndarray, settings: IndirectSettings) -> str:
    digest = hashlib.sha256(f"indirect-truth v{VERSION} {sorted(asdict(settings).items())}"
                            .encode())
    for light in lights:
        digest.update(repr((light.kind, np.asarray(light.color).tolist(),
                            np.asarray(light.direction).tolist(),
                            np.asarray(light.position).tolist(), light.range,
                            light.shadow)).encode())
    for array in (*lit.arrays(), positions, normals):
        data = np.ascontiguousarray(array)
        digest.update(f"{data.dtype}{data.shape}".encode())
        digest.update(data.tobytes())
    return digest.hexdigest()[:32]


def default_cache_dir() -> Path:
    return truth_cache_dir("indirect")


def cached_indirect(lit: LitTriangles, lights: Sequence[Light], positions: np.ndarray,
                    normals: np.ndarray, settings: IndirectSettings,
                    cache_dir: Path | None = None, force: bool = False
                    ) -> tuple[np.ndarray, Path, bool]:
    """(values (N, 3), cache file, traced now?)."""
    folder = cache_dir or default_cache_dir()
    path = folder / f"{cache_key(lit, lights, positions, normals, settings)}.npy"
    return cached_array(path, lambda: trace_indirect(lit, lights, positions, normals, settings),
                        force)
