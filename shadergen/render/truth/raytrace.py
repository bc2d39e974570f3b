"""A render scene's world-space triangles in embree, and the ray queries renderers need.

Shared by every ground truth that traces the scene (ambient occlusion here; lightmaps
can reuse it).  Three pieces, each usable alone:

- `object_triangles` / `scene_triangles`: the triangles every object draws, in world
  space, computed on the CPU from the scene file -- one copy per instance for
  instanced meshes, linear-blend skinned with the scene's `bend` (the same bone
  palette the renderer uploads) for skinned ones.  Limit: a surface whose vtxFunc
  moves vertices (e.g. `vertex_displaced.surf.hlsl`) comes out undisplaced, since
  the displacement lives in shader code; a renderer that needs those traces the
  positions its vertex shaders emit instead (render/ssao/measure.py `drawn_triangles`,
  transform feedback), which tests/test_ssao.py checks against these.
- `RayScene`: an embree scene over (T, 3, 3) triangles with occlusion, distance and
  closest-hit queries (triangle, distance, barycentrics: `intersect`), segment and
  escape visibility, over arrays of rays (float32, chunked so memory stays bounded).
  The lightmap bake (photons, final gather, its reference) traces with it too.
- `cosine_hemisphere`: stratified cosine-weighted directions about given normals.

Ray origins should be offset off the surface by the caller (`offset_origins`):
embree's Python binding has no per-ray `tnear`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.core.transforms import bone_palette, world_matrix

CHUNK = 1 << 20  # rays per embree call
EPSILON = 1e-4   # `visible` stops a segment this short of its target (scene units)


@dataclass
class Hits:
    """Per ray: triangle (-1 for a miss), distance and embree's barycentrics u, v."""

    triangle: np.ndarray
    distance: np.ndarray
    u: np.ndarray
    v: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        return self.triangle >= 0


def object_triangles(obj: SceneObject) -> np.ndarray:
    """(T, 3, 3) world-space triangles of one object, every instance, skinned if skinned."""
    geometry = obj.geometry
    points = np.concatenate([geometry["position"].astype(np.float64),
                             np.ones((len(geometry["position"]), 1))], axis=1)
    if obj.mesh == "skinned":
        palette = bone_palette(obj.bend, obj.pivot_y)
        bones = geometry["boneIndices"].astype(int)
        weights = geometry["boneWeights"].astype(np.float64)
        skin = np.einsum("vk,vkij->vij", weights, palette[bones])
        points = np.einsum("vi,vij->vj", points, skin)
    positions = obj.instances if obj.mesh == "instanced" and obj.instances else [obj.position]
    corners = geometry["indices"].reshape(-1, 3)
    out = []
    for position in positions:
        world = points @ world_matrix(position, obj.rotation, obj.scale)
        out.append(world[:, :3][corners])
    return np.concatenate(out)


def scene_triangles(scene: RenderScene, objects: Iterable[SceneObject] | None = None
                    ) -> np.ndarray:
    """(T, 3, 3) world-space triangles of the scene's objects (all by default)."""
    chosen = list(scene.objects if objects is None else objects)
    if not chosen:
        return np.zeros((0, 3, 3))
    return np.concatenate([object_triangles(o) for o in chosen])


class RayScene:
    """Embree over a triangle soup; queries take (N, 3) origins and directions.  Not
    picklable: each process (a bake's worker) builds its own."""

    def __init__(self, triangles: np.ndarray) -> None:
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        triangles = np.ascontiguousarray(triangles, np.float32).reshape(-1, 3, 3)
        self.triangle_count = len(triangles)
        self._scene = rtcore_scene.EmbreeScene()
        if self.triangle_count:
            self._mesh = TriangleMesh(self._scene, triangles)

    def occluded(self, origins: np.ndarray, directions: np.ndarray,
                 max_distance: float | np.ndarray = np.inf) -> np.ndarray:
        """(N,) bool: does any triangle cross the ray within `max_distance`?"""
        count = len(origins)
        out = np.zeros(count, bool)
        if not self.triangle_count:
            return out
        far = np.broadcast_to(np.asarray(max_distance, np.float64), (count,))
        far = np.minimum(far, 1e30).astype(np.float32)
        for start in range(0, count, CHUNK):
            part = slice(start, start + CHUNK)
            hit = self._scene.run(np.ascontiguousarray(origins[part], np.float32),
                                  np.ascontiguousarray(directions[part], np.float32),
                                  dists=np.ascontiguousarray(far[part]), query="OCCLUDED")
            out[part] = np.asarray(hit) >= 0
        return out

    def nearest(self, origins: np.ndarray, directions: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """((N,) triangle index or -1, (N,) distance or inf) of the first hit."""
        count = len(origins)
        faces = np.full(count, -1, np.int64)
        far = np.full(count, np.inf)
        if not self.triangle_count:
            return faces, far
        for start in range(0, count, CHUNK):
            part = slice(start, start + CHUNK)
            found = self._scene.run(np.ascontiguousarray(origins[part], np.float32),
                                    np.ascontiguousarray(directions[part], np.float32),
                                    output=1)
            prim = np.asarray(found["primID"], np.int64)
            faces[part] = prim
            far[part] = np.where(prim >= 0, np.asarray(found["tfar"], np.float64), np.inf)
        return faces, far

    def intersect(self, origins: np.ndarray, directions: np.ndarray,
                  far: np.ndarray | None = None) -> Hits:
        """Closest hits of rays (origins and unit directions (N, 3)), up to `far` if given."""
        count = len(origins)
        hits = Hits(np.full(count, -1, np.int64), np.full(count, np.inf), np.zeros(count),
                    np.zeros(count))
        if not self.triangle_count:
            return hits
        for start in range(0, count, CHUNK):
            part = slice(start, start + CHUNK)
            dists = None if far is None else np.ascontiguousarray(far[part], np.float32)
            found = self._scene.run(np.ascontiguousarray(origins[part], np.float32),
                                    np.ascontiguousarray(directions[part], np.float32),
                                    dists=dists, output=1)
            triangle = np.asarray(found["primID"], np.int64)
            triangle[np.asarray(found["geomID"]) < 0] = -1
            hits.triangle[part] = triangle
            hits.distance[part] = np.asarray(found["tfar"], np.float64)
            hits.u[part] = np.asarray(found["u"], np.float64)
            hits.v[part] = np.asarray(found["v"], np.float64)
        return hits

    def visible(self, origins: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """Whether each segment origin -> target is free of geometry (shadow rays)."""
        offset = targets - origins
        length = np.linalg.norm(offset, axis=1)
        direction = offset / np.maximum(length, 1e-30)[:, None]
        return ~self.intersect(origins, direction, np.maximum(length - EPSILON, 0.0)).hit

    def unblocked(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Whether rays escape the scene (directional light visibility)."""
        return ~self.intersect(origins, directions).hit

    def distance(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """(N,) distance to the nearest hit along unit directions; inf on a miss."""
        count = len(origins)
        out = np.full(count, np.inf)
        if not self.triangle_count:
            return out
        for start in range(0, count, CHUNK):
            part = slice(start, start + CHUNK)
            found = np.asarray(self._scene.run(
                np.ascontiguousarray(origins[part], np.float32),
                np.ascontiguousarray(directions[part], np.float32), query="DISTANCE"),
                np.float64)
            out[part] = np.where(found < 1e36, found, np.inf)
        return out


def tangent_frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents per unit normal (Duff et al. 2017, branchless ONB)."""
    x, y, z = normals[..., 0], normals[..., 1], normals[..., 2]
    sign = np.where(z >= 0, 1.0, -1.0)
    a = -1.0 / (sign + z)
    b = x * y * a
    t = np.stack([1 + sign * x * x * a, sign * b, -sign * x], axis=-1)
    s = np.stack([b, sign + y * y * a, -y], axis=-1)
    return t, s


def cosine_hemisphere(normals: np.ndarray, count: int, rng: np.random.Generator
                      ) -> np.ndarray:
    """(N, count, 3) cosine-weighted unit directions about each of (N, 3) unit normals.

    Stratified: a jittered sqrt(count) x sqrt(count) grid (or `count` strata in one
    dimension when count is not a square) mapped to the disk and lifted (Malley),
    with a random rotation per point, so the estimate's variance is far below
    independent sampling's.
    """
    side = int(round(np.sqrt(count)))
    n = len(normals)
    if side * side == count:
        i, j = np.divmod(np.arange(count), side)
        u1 = (i[None] + rng.random((n, count))) / side
        u2 = (j[None] + rng.random((n, count))) / side
    else:
        u1 = (np.arange(count)[None] + rng.random((n, count))) / count
        u2 = rng.random((n, count))
    u2 = (u2 + rng.random((n, 1))) % 1.0
    radius = np.sqrt(u1)
    phi = 2 * np.pi * u2
    dx, dy = radius * np.cos(phi), radius * np.sin(phi)
    dz = np.sqrt(np.maximum(0.0, 1.0 - u1))
    t, s = tangent_frames(normals)
    return (dx[..., None] * t[:, None] + dy[..., None] * s[:, None]
            + dz[..., None] * normals[:, None])


def offset_origins(positions: np.ndarray, normals: np.ndarray, epsilon: float) -> np.ndarray:
    """Points pushed `epsilon` along their normals, so rays do not hit their own surface."""
    return positions + normals * epsilon
