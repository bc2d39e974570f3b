"""Ground truth: brute-force indirect irradiance per texel by path tracing with embree.

Independent of the photon map: from each texel, `paths` cosine-weighted paths
(stratified); at every vertex the hit's emission is added (front side only) and
each scene light is sampled directly with a shadow ray (next-event estimation:
the lights are delta lights, no path can hit them); paths continue diffusely with
Russian roulette after the second bounce.  The light the texel gets *directly*
from the scene's lights is left out, as in the bake: both are "indirect" light.
The irradiance is pi times the mean path radiance (cosine pdf); the same first
directions give the texel's own L1 SH projection, whose reconstruction is the
*L1 floor* (the error the basis alone makes).

Results are cached in `cache_dir/<hash>.npz`, the hash of every input (geometry,
materials, lights, texels, paths, seed, this module's version).
"""

from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shadergen.render.lightmap import sh
from shadergen.render.lightmap.sampling import cosine, stratified
from shadergen.render.lightmap.scene import BakeScene
from shadergen.render.lightmap.texels import OFFSET, Texels
from shadergen.render.truth.raytrace import EPSILON, RayScene

VERSION = 2
MAX_DEPTH = 16


@dataclass
class Reference:
    """Per texel: irradiance (X, 3), its standard error (X, 3), the L1 projection (X, 3, 4)."""

    irradiance: np.ndarray
    error: np.ndarray
    coefficients: np.ndarray


def direct(scene: BakeScene, tracer: RayScene, points: np.ndarray,
           normals: np.ndarray) -> np.ndarray:
    """Irradiance from the scene's lights at points with unit normals, shadowed (engine model)."""
    total = np.zeros((len(points), 3))
    origin = points + normals * EPSILON
    for light in scene.lights:
        colour = np.asarray(light.color, np.float64)
        if light.kind == "directional":
            to_light = -np.asarray(light.direction, np.float64)
            to_light = np.tile(to_light / np.linalg.norm(to_light), (len(points), 1))
            falloff = np.ones(len(points))
            cos = np.sum(normals * to_light, axis=1)
            lit = cos > 0.0
            seen = np.zeros(len(points), bool)
            seen[lit] = tracer.unblocked(origin[lit], to_light[lit])
        else:
            offset = np.asarray(light.position, np.float64) - points
            distance = np.linalg.norm(offset, axis=1)
            to_light = offset / np.maximum(distance, 1e-30)[:, None]
            falloff = np.clip(1.0 - distance / light.range, 0.0, 1.0) ** 2
            cos = np.sum(normals * to_light, axis=1)
            lit = (cos > 0.0) & (falloff > 0.0)
            seen = np.zeros(len(points), bool)
            target = np.broadcast_to(np.asarray(light.position, np.float64), origin[lit].shape)
            seen[lit] = tracer.visible(origin[lit], target)
        total += colour * (np.maximum(cos, 0.0) * falloff * seen)[:, None]
    return total


def trace_paths(scene: BakeScene, tracer: RayScene, positions: np.ndarray, normals: np.ndarray,
                face_normals: np.ndarray, paths: int, seed: int) -> Reference:
    """The reference at texels (position, normal, oriented face normal), `paths` each.

    `normals` may differ from the surface's (a normal map's): paths are cosine-weighted
    about them and those leaving below the surface bring nothing (the surface blocks them);
    the SH projection is then about that normal's hemisphere.
    """
    rng = np.random.default_rng([seed, len(positions)])
    count = len(positions)
    u1, u2 = stratified(rng, (count,), paths)
    first, cos = cosine(np.broadcast_to(normals[:, None, :], (count, paths, 3)), u1, u2)
    origin = np.broadcast_to((positions + face_normals * OFFSET)[:, None, :], first.shape)
    above = np.einsum("tmc,tc->tm", first, face_normals) > 0.0
    radiance = np.zeros((count * paths, 3))
    flat = above.reshape(-1)
    radiance[flat] = path_radiance(scene, tracer, origin.reshape(-1, 3)[flat],
                                   first.reshape(-1, 3)[flat], rng)
    radiance = radiance.reshape(count, paths, 3)
    samples = np.pi * radiance
    weight = np.pi / (paths * np.maximum(cos, 1e-6))
    return Reference(samples.mean(axis=1), samples.std(axis=1) / np.sqrt(paths),
                     sh.project(first, radiance, weight))


def path_radiance(scene: BakeScene, tracer: RayScene, origin: np.ndarray, direction: np.ndarray,
                  rng: np.random.Generator) -> np.ndarray:
    """Radiance arriving at `origin` from `direction` (N rays), excluding the lights' own."""
    total = np.zeros((len(origin), 3))
    throughput = np.ones((len(origin), 3))
    alive = np.arange(len(origin))
    normals = scene.face_normals
    for depth in range(MAX_DEPTH):
        if len(alive) == 0:
            break
        hits = tracer.intersect(origin, direction)
        keep = hits.hit
        alive, origin, direction = alive[keep], origin[keep], direction[keep]
        throughput, tri, distance = throughput[keep], hits.triangle[keep], hits.distance[keep]
        point = origin + direction * distance[:, None]
        normal = normals[tri]
        front = np.sum(normal * direction, axis=1) < 0.0
        normal = np.where(front[:, None], normal, -normal)
        emitted = np.where(front[:, None], scene.emission[tri] / np.pi, 0.0)
        albedo = scene.albedo[tri]
        lit = direct(scene, tracer, point, normal)
        np.add.at(total, alive, throughput * (emitted + albedo / np.pi * lit))
        throughput = throughput * albedo
        go = np.ones(len(alive), bool)
        if depth >= 2:
            chance = np.clip(throughput.max(axis=1), 0.05, 1.0)
            go = rng.random(len(alive)) < chance
            throughput = throughput / chance[:, None]
        alive, throughput, normal = alive[go], throughput[go], normal[go]
        origin = point[go] + normal * EPSILON
        direction, _ = cosine(normal, rng.random(len(normal)), rng.random(len(normal)))
    return total


def cache_key(scene: BakeScene, positions: np.ndarray, normals: np.ndarray, paths: int,
              seed: int) -> str:
    import hashlib

    digest = hashlib.sha256()
    digest.update(f"lightmap-reference-{VERSION}-{paths}-{seed}-{MAX_DEPTH}".encode())
    for array in (scene.triangles, scene.albedo, scene.emission, positions, normals):
        digest.update(np.ascontiguousarray(array, np.float64).tobytes())
    for light in scene.lights:
        digest.update(repr((light.kind, list(np.asarray(light.color, float)),
                            list(np.asarray(light.direction, float)),
                            list(np.asarray(light.position, float)), light.range)).encode())
    return digest.hexdigest()[:32]


def load_cached(cache_dir: Path, key: str) -> Reference | None:
    path = cache_dir / f"{key}.npz"
    if not path.is_file():
        return None
    with np.load(path) as data:
        return Reference(data["irradiance"], data["error"], data["coefficients"])


def save_cached(cache_dir: Path, key: str, reference: Reference) -> None:
    import io

    from shadergen.util.atomic import write_atomically

    buffer = io.BytesIO()
    np.savez(buffer, irradiance=reference.irradiance, error=reference.error,
             coefficients=reference.coefficients)
    write_atomically(cache_dir / f"{key}.npz", buffer.getvalue())


def reference(scene: BakeScene, texels: Texels, paths: int, seed: int,
              executor: Executor | None = None, cache_dir: Path | None = None,
              refresh: bool = False, tile: int = 64,
              normals: np.ndarray | None = None) -> tuple[Reference, bool]:
    """The reference at `texels` (for `normals` if given, else the texels' own), from the
    cache unless `refresh`; returns it and whether it came from the cache.  Tiles of texels
    run through `executor` (inline without one)."""
    normals = texels.normal if normals is None else normals
    key = cache_key(scene, np.concatenate([texels.position, texels.face_normal]), normals,
                    paths, seed)
    if cache_dir is not None and not refresh:
        cached = load_cached(cache_dir, key)
        if cached is not None and len(cached.irradiance) == len(texels):
            return cached, True
    tasks = []
    for start in range(0, len(texels), tile):
        part = slice(start, start + tile)
        tasks.append((scene, texels.position[part], normals[part], texels.face_normal[part],
                       paths, seed * 1_000_003 + start))
    if executor is None:
        results = [_task(*t) for t in tasks]
    else:
        results = [f.result() for f in [executor.submit(_task, *t) for t in tasks]]
    joined = Reference(*(np.concatenate([getattr(r, k) for r in results])
                         for k in ("irradiance", "error", "coefficients")))
    if cache_dir is not None:
        save_cached(cache_dir, key, joined)
    return joined, False


def _task(scene: BakeScene, positions, normals, face_normals, paths: int,
          seed: int) -> Reference:
    return trace_paths(scene, RayScene(scene.triangles), positions, normals, face_normals,
                       paths, seed)
