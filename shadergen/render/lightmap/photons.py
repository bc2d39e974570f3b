"""Photon tracing and the photon map: emission with PBRT-style power weights, diffuse bounces
with Russian roulette, records in a k-d tree, the Simpson-kernel density estimate.

Units follow the engine's lights (render/lpp/renderer.py): a directional light's
colour is the irradiance it gives a surface facing it; a point light gives
`colour * (1 - d / range)^2 * cos` (its photons carry `4 pi colour / n` and are
weighted by `(1 - d / range)^2 d^2` at their first hit, which turns the inverse
square of a photon density into that falloff); an emissive triangle of displayed
emission e has physical radiance e / pi.  A photon's power is its share of the
emitted flux, `Le cos / (pdf_area pdf_direction n)` as in PBRT.  At every hit the
photon is recorded (position, travel direction, power), then it is reflected
with probability `min(1, lum(power * albedo) / lum(power))` into a cosine-weighted
direction and its power becomes `power * albedo / probability`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadergen.render.lightmap.sampling import cosine, uniform_sphere
from shadergen.render.lightmap.scene import BakeScene
from shadergen.render.truth.raytrace import EPSILON, RayScene

LUMINANCE = np.array([0.2126, 0.7152, 0.0722])
MAX_BOUNCES = 32


@dataclass(frozen=True)
class Emitter:
    """One source of photons: a scene light (its index) or the emissive triangles (-1)."""

    light: int
    photons: int


@dataclass
class Photons:
    position: np.ndarray    # (P, 3) float32
    direction: np.ndarray   # (P, 3) float32, the way the photon travelled
    power: np.ndarray       # (P, 3) float32

    @staticmethod
    def join(parts: list[Photons]) -> Photons:
        if not parts:
            empty = np.zeros((0, 3), np.float32)
            return Photons(empty, empty, empty)
        return Photons(*(np.concatenate([getattr(p, k) for p in parts])
                         for k in ("position", "direction", "power")))


def plan(scene: BakeScene, photons: int) -> list[Emitter]:
    """Split `photons` over the lights and the emissive triangles by their estimated flux."""
    flux = []
    for light in scene.lights:
        brightness = float(np.asarray(light.color) @ LUMINANCE)
        if light.kind == "directional":
            flux.append(brightness * np.pi * scene.radius ** 2)
        else:
            flux.append(brightness * 4.0 * np.pi * (light.range / 4.0) ** 2)
    emissive = float(np.sum(scene.emission @ LUMINANCE * scene.areas))
    flux.append(emissive)
    total = sum(flux)
    if total <= 0.0:
        return []
    indices = [*range(len(scene.lights)), -1]
    return [Emitter(i, max(int(round(photons * f / total)), 64)) for i, f in zip(indices, flux,
                                                                              strict=True)
            if f > 0.0]


def trace(scene: BakeScene, tracer: RayScene, emitters: list[Emitter], chunk: int, chunks: int,
          seed: int) -> Photons:
    """Chunk `chunk` of `chunks` of every emitter's photons, traced through all bounces."""
    rng = np.random.default_rng([seed, chunk])
    parts = []
    for emitter in emitters:
        count = emitter.photons // chunks + (chunk < emitter.photons % chunks)
        if count == 0:
            continue
        origin, direction, power, falloff = _emit(scene, emitter, count, rng)
        parts.append(_bounce(scene, tracer, origin, direction, power, falloff, rng))
    return Photons.join(parts)


def _emit(scene: BakeScene, emitter: Emitter, count: int, rng: np.random.Generator):
    """Origins, directions and powers of `count` photons; a point light's range (or None)."""
    total = emitter.photons
    if emitter.light < 0:
        weights = scene.emission @ LUMINANCE * scene.areas
        chance = weights / weights.sum()
        tri = rng.choice(len(chance), size=count, p=chance)
        r1, r2 = np.sqrt(rng.random(count)), rng.random(count)
        corners = scene.triangles[tri].astype(np.float64)
        origin = ((1 - r1)[:, None] * corners[:, 0] + (r1 * (1 - r2))[:, None] * corners[:, 1]
                  + (r1 * r2)[:, None] * corners[:, 2])
        normal = scene.face_normals[tri]
        direction, _ = cosine(normal, rng.random(count), rng.random(count))
        power = scene.emission[tri] * (scene.areas[tri] / (chance[tri] * total))[:, None]
        return origin + normal * EPSILON, direction, power, None
    light = scene.lights[emitter.light]
    colour = np.asarray(light.color, np.float64)
    if light.kind == "directional":
        travel = np.asarray(light.direction, np.float64)
        travel = travel / np.linalg.norm(travel)
        tangent = np.cross(travel, [0.0, 1.0, 0.0] if abs(travel[1]) < 0.9 else [1.0, 0.0, 0.0])
        tangent /= np.linalg.norm(tangent)
        bitangent = np.cross(travel, tangent)
        radius = scene.radius * np.sqrt(rng.random(count))
        angle = 2.0 * np.pi * rng.random(count)
        disc = (radius * np.cos(angle))[:, None] * tangent + (radius * np.sin(angle))[:, None] * \
            bitangent
        origin = scene.center - travel * 2.0 * scene.radius + disc
        power = np.tile(colour * np.pi * scene.radius ** 2 / total, (count, 1))
        return origin, np.tile(travel, (count, 1)), power, None
    direction = uniform_sphere(rng.random(count), rng.random(count))
    power = np.tile(colour * 4.0 * np.pi / total, (count, 1))
    return np.tile(np.asarray(light.position, np.float64), (count, 1)), direction, power, \
        light.range


def _bounce(scene: BakeScene, tracer: RayScene, origin, direction, power, falloff,
            rng: np.random.Generator) -> Photons:
    records = []
    normals = scene.face_normals
    for bounce in range(MAX_BOUNCES):
        if len(origin) == 0:
            break
        hits = tracer.intersect(origin, direction)
        keep = hits.hit
        origin, direction, power = origin[keep], direction[keep], power[keep]
        distance, tri = hits.distance[keep], hits.triangle[keep]
        if bounce == 0 and falloff is not None:
            power = power * (np.clip(1.0 - distance / falloff, 0.0, 1.0) ** 2 *
                             distance ** 2)[:, None]
            alive = np.any(power > 0.0, axis=1)
            origin, direction, power = origin[alive], direction[alive], power[alive]
            distance, tri = distance[alive], tri[alive]
        position = origin + direction * distance[:, None]
        records.append(Photons(position.astype(np.float32), direction.astype(np.float32),
                               power.astype(np.float32)))
        reflected = power * scene.albedo[tri]
        chance = np.minimum(1.0, (reflected @ LUMINANCE) / np.maximum(power @ LUMINANCE, 1e-30))
        go = rng.random(len(chance)) < chance
        normal = normals[tri[go]]
        normal = np.where((np.sum(normal * direction[go], axis=1) > 0.0)[:, None], -normal,
                          normal)
        power = reflected[go] / chance[go][:, None]
        origin = position[go] + normal * EPSILON
        direction, _ = cosine(normal, rng.random(len(normal)), rng.random(len(normal)))
    return Photons.join(records)


class PhotonMap:
    """Photon records in a k-d tree (scipy's cKDTree) and the Simpson-kernel estimate."""

    def __init__(self, photons: Photons, nearest: int = 64) -> None:
        from scipy.spatial import cKDTree

        self.photons = photons
        self.nearest = max(1, min(nearest, len(photons.position)))
        self.tree = cKDTree(photons.position, leafsize=16, balanced_tree=False,
                            compact_nodes=False) if len(photons.position) else None

    def irradiance(self, points: np.ndarray, normals: np.ndarray,
                   batch: int = 8192) -> tuple[np.ndarray, np.ndarray]:
        """Irradiance (front, back) at points with unit normals: the N nearest photons, the
        radius r that of the farthest, Simpson's kernel K(t) = 3/pi (1 - t^2)^2, t = d / r,
        E = sum(K power) / r^2 over photons that arrived from the normal's (or its back's) side."""
        front = np.zeros((len(points), 3))
        back = np.zeros((len(points), 3))
        if self.tree is None:
            return front, back
        for start in range(0, len(points), batch):
            stop = start + batch
            distance, index = self.tree.query(points[start:stop], k=self.nearest)
            distance = distance.reshape(len(distance), -1)
            index = index.reshape(len(index), -1)
            radius = np.maximum(distance[:, -1:], 1e-12)
            t = distance / radius
            kernel = 3.0 / np.pi * (1.0 - t * t) ** 2 / radius ** 2
            arrive = np.einsum("pkc,pc->pk", self.photons.direction[index],
                               normals[start:stop])
            power = self.photons.power[index].astype(np.float64)
            front[start:stop] = np.einsum("pk,pkc->pc", kernel * (arrive < 0.0), power)
            back[start:stop] = np.einsum("pk,pkc->pc", kernel * (arrive > 0.0), power)
        return front, back
