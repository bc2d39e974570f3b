"""Lightmap UVs (`uv1`): unique and non-overlapping, from the mesh or from xatlas.

The primitives carry them (geometry.py: the plane and sphere map one-to-one, the
box lays its faces on a 3 x 2 grid).  A mesh whose `uv1` is degenerate, leaves
[0, 1] or overlaps itself (an OBJ file without `vt`, or with tiled UVs) gets a new
unwrap from xatlas, with its vertices split where xatlas cuts seams.
"""

from __future__ import annotations

import numpy as np

_CHECK_SIZE = 128


def overlap_fraction(uv: np.ndarray, size: int = _CHECK_SIZE) -> float:
    """The fraction of covered texel centres strictly inside more than one triangle."""
    centres = (np.arange(size) + 0.5) / size
    u, v = np.meshgrid(centres, centres)
    hits = np.zeros((size, size), np.int64)
    for a, b, c in np.asarray(uv, np.float64):
        e1, e2 = b - a, c - a
        area = e1[0] * e2[1] - e1[1] * e2[0]
        if abs(area) < 1e-14:
            continue
        du, dv = u - a[0], v - a[1]
        l1 = (du * e2[1] - dv * e2[0]) / area
        l2 = (e1[0] * dv - e1[1] * du) / area
        hits += (l1 > 1e-9) & (l2 > 1e-9) & (l1 + l2 < 1 - 1e-9)
    return float((hits > 1).sum() / max((hits > 0).sum(), 1))


def has_unique_uvs(mesh: dict[str, np.ndarray]) -> bool:
    uv = mesh["uv1"].astype(np.float64)[mesh["indices"].astype(np.int64).reshape(-1, 3)]
    if np.any(uv < -1e-6) or np.any(uv > 1 + 1e-6):
        return False
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    area = np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]) / 2
    if area.sum() < 1e-3:
        return False
    return overlap_fraction(uv) < 1e-3


_CACHE: dict[int, dict[str, np.ndarray] | None] = {}  # None: the mesh's own uv1 will do


def lightmap_mesh(mesh: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """`mesh` itself when its uv1 is a unique unwrap, else a copy unwrapped by xatlas (the
    same mesh always gets the same unwrap, so a renderer can rebuild it)."""
    cache_key = hash((mesh["position"].tobytes(), mesh["indices"].tobytes(),
                      mesh["uv1"].tobytes()))  # the verdict too: every lightmapped draw asks
    if cache_key not in _CACHE:
        _CACHE[cache_key] = None if has_unique_uvs(mesh) else unwrap(mesh)
    return _CACHE[cache_key] or mesh


def unwrap(mesh: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """A copy of `mesh` with xatlas's charts in uv1 (vertices split along its seams)."""
    import xatlas

    atlas = xatlas.Atlas()
    atlas.add_mesh(mesh["position"].astype(np.float32),
                   mesh["indices"].astype(np.uint32).reshape(-1, 3),
                   mesh["normal"].astype(np.float32))
    pack = xatlas.PackOptions()
    pack.padding = 2
    pack.resolution = 256
    pack.bilinear = True
    atlas.generate(pack_options=pack)
    mapping, indices, uvs = atlas[0] if hasattr(atlas, "__getitem__") else atlas.get_mesh(0)
    out = {name: np.asarray(values)[mapping] for name, values in mesh.items()
           if name != "indices" and len(values) == len(mesh["position"])}
    out["uv1"] = np.asarray(uvs, np.float32)
    out["indices"] = np.asarray(indices, np.uint32).reshape(-1)
    return out
