"""Final gather: M rays per texel read the photon map's irradiance where they land.

Gather rays would need a k-nearest query of the photon map at every hit, millions
of them (each ~50 neighbours); as Christensen ("Faster photon map global
illumination", 1999) the density estimate is instead computed once per lightmap
texel (both sides of the surface) and a gather ray reads it at its hit, bilinearly
in the hit chart's uv1.  The radiance a gather ray brings back is the hit
surface's emission plus its diffuse reflection `albedo / pi * E`; projected onto
L1 SH, that is the texel's *indirect* incoming radiance (everything but the
scene's own lights, which the run-time passes add directly).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadergen.render.lightmap import sh
from shadergen.render.lightmap.photons import PhotonMap
from shadergen.render.lightmap.raster import dilate
from shadergen.render.lightmap.sampling import frames, stratified
from shadergen.render.lightmap.scene import BakeScene
from shadergen.render.lightmap.texels import Texels
from shadergen.render.truth.raytrace import RayScene

SAMPLING = ("cosine", "uniform")


@dataclass
class IrradianceCache:
    """The photon map's irradiance per chart texel, front and back (C, R, R, 3), dilated."""

    front: np.ndarray
    back: np.ndarray
    filled: np.ndarray  # (C, R, R) bool

    @staticmethod
    def build(texels: Texels, charts: int, front: np.ndarray, back: np.ndarray,
              passes: int = 2) -> IrradianceCache:
        size = texels.resolution
        maps = np.zeros((2, charts, size, size, 3))
        filled = np.zeros((charts, size, size), bool)
        maps[0, texels.chart, texels.row, texels.col] = front
        maps[1, texels.chart, texels.row, texels.col] = back
        filled[texels.chart, texels.row, texels.col] = True
        grown = np.zeros_like(filled)
        for c in range(charts):
            both = np.concatenate([maps[0, c], maps[1, c]], axis=-1)
            both, grown[c] = dilate(both, filled[c], passes)
            maps[0, c], maps[1, c] = both[..., :3], both[..., 3:]
        return IrradianceCache(maps[0], maps[1], grown)

    def lookup(self, chart: np.ndarray, uv: np.ndarray, front: np.ndarray) -> np.ndarray:
        """Bilinear irradiance at `uv` (N, 2) of `chart`, front or back; empty texels skipped."""
        size = self.front.shape[1]
        x = uv[:, 0] * size - 0.5
        y = uv[:, 1] * size - 0.5
        x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
        fx, fy = x - x0, y - y0
        total = np.zeros((len(uv), 3))
        weight = np.zeros(len(uv))
        sides = self._sides()
        side = np.where(front, 0, 1)
        for dx, dy, w in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)),
                          (0, 1, (1 - fx) * fy), (1, 1, fx * fy)):
            xi = np.clip(x0 + dx, 0, size - 1)
            yi = np.clip(y0 + dy, 0, size - 1)
            w = np.where(self.filled[chart, yi, xi], w, 0.0)
            total += w[:, None] * sides[side, chart, yi, xi]
            weight += w
        return total / np.maximum(weight, 1e-12)[:, None]

    def _sides(self) -> np.ndarray:
        """Front and back stacked (2, C, R, R, 3), made once: one gather per bilinear tap."""
        if getattr(self, "_stacked", None) is None:
            self._stacked = np.stack([self.front, self.back]).astype(np.float32)
        return self._stacked


def density(photon_map: PhotonMap, texels: Texels) -> tuple[np.ndarray, np.ndarray]:
    """The Simpson-kernel irradiance estimate at texels, front and back of the surface."""
    return photon_map.irradiance(texels.position, texels.face_normal)


def gather(scene: BakeScene, tracer: RayScene, cache: IrradianceCache, texels: Texels, rays: int,
           seed: int, sampling: str = "uniform") -> tuple[np.ndarray, int]:
    """L1 SH coefficients (X, 3, 4) of the indirect incoming radiance, and the count of
    rejected (non-finite) samples.  Sampling is cosine-weighted (pdf cos / pi) or uniform
    over the hemisphere (pdf 1 / 2 pi) about the texel's normal, stratified per texel."""
    rng = np.random.default_rng([seed, int(texels.chart[0]) if len(texels) else 0,
                                 int(texels.row[0]) if len(texels) else 0])
    count = len(texels)
    u1, u2 = stratified(rng, (count,), rays)
    if sampling == "cosine":
        r, cos = np.sqrt(u1), np.sqrt(np.maximum(1.0 - u1, 0.0))
        weight = np.pi / (rays * np.maximum(cos, 1e-6))
    elif sampling == "uniform":
        cos = u1
        r = np.sqrt(np.maximum(1.0 - cos * cos, 0.0))
        weight = np.full(cos.shape, 2.0 * np.pi / rays)
    else:
        raise ValueError(f"unknown gather sampling '{sampling}'; known: {', '.join(SAMPLING)}")
    tangent, bitangent = frames(texels.normal)       # one frame per texel, not per ray
    phi = 2.0 * np.pi * u2
    direction = (tangent[:, None, :] * (r * np.cos(phi))[..., None] +
                 bitangent[:, None, :] * (r * np.sin(phi))[..., None] +
                 texels.normal[:, None, :] * cos[..., None])
    origin = texels.ray_origins()
    origin = np.broadcast_to(origin[:, None, :], direction.shape).reshape(-1, 3)
    flat = direction.reshape(-1, 3)
    radiance = incoming(scene, tracer, cache, origin, flat).reshape(count, rays, 3)
    bad = ~np.all(np.isfinite(radiance), axis=-1)
    radiance[bad] = 0.0
    return sh.project(direction, radiance, weight), int(bad.sum())


def incoming(scene: BakeScene, tracer: RayScene, cache: IrradianceCache, origin: np.ndarray,
             direction: np.ndarray) -> np.ndarray:
    """Radiance arriving along each ray: emission + albedo / pi * cached irradiance at its hit."""
    hits = tracer.intersect(origin, direction)
    radiance = np.zeros((len(origin), 3))
    where = np.nonzero(hits.hit)[0]
    tri = hits.triangle[where]
    u, v = hits.u[where], hits.v[where]
    corners = scene.uv[tri]
    uv = (1 - u - v)[:, None] * corners[:, 0] + u[:, None] * corners[:, 1] + \
        v[:, None] * corners[:, 2]
    front = np.sum(scene.face_normals[tri] * direction[where], axis=1) < 0.0
    irradiance = cache.lookup(scene.chart_of[tri], uv, front)
    radiance[where] = (scene.albedo[tri] / np.pi * irradiance +
                       np.where(front[:, None], scene.emission[tri] / np.pi, 0.0))
    return radiance
