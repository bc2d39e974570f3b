"""Ray casting against the bake scene with embree (embreex), in batches of numpy rays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EPSILON = 1e-4  # ray origins move this far off a surface (scene units)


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


class Tracer:
    """An embree scene of triangles (T, 3, 3); not picklable, so each process builds its own."""

    def __init__(self, triangles: np.ndarray) -> None:
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        self._scene = rtcore_scene.EmbreeScene()
        self._mesh = TriangleMesh(self._scene, np.ascontiguousarray(triangles, np.float32))

    def intersect(self, origins: np.ndarray, directions: np.ndarray,
                  far: np.ndarray | None = None) -> Hits:
        """Closest hits of rays (origins and unit directions (N, 3)), up to `far` if given."""
        count = len(origins)
        if count == 0:
            empty = np.empty(0)
            return Hits(np.empty(0, np.int64), empty, empty, empty)
        o = np.ascontiguousarray(origins, np.float32)
        d = np.ascontiguousarray(directions, np.float32)
        dists = None if far is None else np.ascontiguousarray(far, np.float32)
        result = self._scene.run(o, d, dists=dists, output=1)
        triangle = result["primID"].astype(np.int64)
        triangle[result["geomID"] < 0] = -1
        return Hits(triangle, result["tfar"].astype(np.float64),
                    result["u"].astype(np.float64), result["v"].astype(np.float64))

    def visible(self, origins: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """Whether each segment origin -> target is free of geometry (shadow rays)."""
        offset = targets - origins
        length = np.linalg.norm(offset, axis=1)
        direction = offset / np.maximum(length, 1e-30)[:, None]
        hits = self.intersect(origins, direction, np.maximum(length - EPSILON, 0.0))
        return ~hits.hit

    def unblocked(self, origins: np.ndarray, directions: np.ndarray) -> np.ndarray:
        """Whether rays escape the scene (directional light visibility)."""
        return ~self.intersect(origins, directions).hit
