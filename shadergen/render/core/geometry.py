"""Meshes for the reference renderer: procedural primitives and OBJ files, in object space.

Every mesh carries all the surface vertex inputs (position, normal, tangent with
handedness in w, uv0, uv1, color) plus bone indices and weights for the skinned
mesh type (two bones along y: the lower half follows bone 0, the upper half bone 1,
blended across the middle), so one mesh serves every mesh type.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

Arrays = dict[str, np.ndarray]


def _finish(position: np.ndarray, normal: np.ndarray, uv: np.ndarray,
            indices: np.ndarray, uv1: np.ndarray | None = None) -> Arrays:
    """All vertex inputs; `uv1` (the unique lightmap UVs) defaults to uv0 with u, v swapped."""
    count = len(position)
    tangent = np.zeros((count, 4), np.float32)
    tangent[:, :3] = _tangents(position, normal, uv, indices)
    tangent[:, 3] = 1.0
    low, high = float(position[:, 1].min()), float(position[:, 1].max())
    t = np.clip((position[:, 1] - low) / max(high - low, 1e-6) * 2 - 0.5, 0, 1)
    weights = np.zeros((count, 4), np.float32)
    weights[:, 0] = 1 - t
    weights[:, 1] = t
    bones = np.zeros((count, 4), np.uint32)
    bones[:, 1] = 1
    return {
        "position": position.astype(np.float32), "normal": normal.astype(np.float32),
        "tangent": tangent, "uv0": uv.astype(np.float32),
        "uv1": (uv[:, ::-1] if uv1 is None else uv1).astype(np.float32),
        "color": np.concatenate([np.ones((count, 3)), np.full((count, 1), 1.0)],
                                axis=1).astype(np.float32),
        "boneIndices": bones, "boneWeights": weights, "indices": indices.astype(np.uint32),
    }


def _tangents(position, normal, uv, indices) -> np.ndarray:
    """Per-vertex tangents from the uv gradient (Lengyel), orthogonalised to the normal."""
    tangent = np.zeros_like(position)
    tri = indices.reshape(-1, 3)
    p0, p1, p2 = position[tri[:, 0]], position[tri[:, 1]], position[tri[:, 2]]
    w0, w1, w2 = uv[tri[:, 0]], uv[tri[:, 1]], uv[tri[:, 2]]
    e1, e2 = p1 - p0, p2 - p0
    d1, d2 = w1 - w0, w2 - w0
    r = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    r = np.where(np.abs(r) < 1e-12, 1.0, r)
    t = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) / r[:, None]
    for corner in range(3):
        np.add.at(tangent, tri[:, corner], t)
    tangent -= normal * np.sum(tangent * normal, axis=1, keepdims=True)
    length = np.linalg.norm(tangent, axis=1, keepdims=True)
    fallback = np.cross(normal, np.array([0.0, 0.0, 1.0]))
    fallback[np.linalg.norm(fallback, axis=1) < 1e-6] = [1.0, 0.0, 0.0]
    return np.where(length > 1e-8, tangent / np.maximum(length, 1e-8), fallback)


def plane(size: float = 1.0, segments: int = 8) -> Arrays:
    """A square in the xz plane facing +y, `size` wide, centred on the origin."""
    steps = np.linspace(-0.5, 0.5, segments + 1) * size
    x, z = np.meshgrid(steps, steps)
    position = np.stack([x.ravel(), np.zeros(x.size), z.ravel()], axis=1)
    normal = np.tile([0.0, 1.0, 0.0], (len(position), 1))
    uv = np.stack([(x.ravel() / size + 0.5), (z.ravel() / size + 0.5)], axis=1)
    indices = _grid_indices(segments, segments)
    return _finish(position, normal, uv, indices)


def _grid_indices(columns: int, rows: int) -> np.ndarray:
    out = []
    for j in range(rows):
        for i in range(columns):
            a = j * (columns + 1) + i
            b, c, d = a + 1, a + columns + 1, a + columns + 2
            out += [a, c, b, b, c, d]
    return np.array(out, np.uint32)


def box(size: float = 1.0) -> Arrays:
    """A cube with flat faces (24 vertices), `size` on each side.

    uv0 spans [0, 1] on every face; uv1 lays the faces out on a 3 x 2 grid with a
    gutter of 1/16 of a cell, so a lightmap texel belongs to one face only.
    """
    faces = [((1, 0, 0), (0, 0, -1)), ((-1, 0, 0), (0, 0, 1)), ((0, 1, 0), (1, 0, 0)),
             ((0, -1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 0)), ((0, 0, -1), (-1, 0, 0))]
    positions, normals, uvs, uv1s, indices = [], [], [], [], []
    gutter = 1.0 / 16.0
    for face, (normal, right) in enumerate(faces):
        n, r = np.array(normal, float), np.array(right, float)
        up = np.cross(n, r)
        base = len(positions)
        for u, v in ((0, 0), (1, 0), (0, 1), (1, 1)):
            positions.append((n * 0.5 + r * (u - 0.5) + up * (v - 0.5)) * size)
            normals.append(n)
            uvs.append((u, v))
            uv1s.append(((face % 3 + gutter + u * (1 - 2 * gutter)) / 3,
                         (face // 3 + gutter + v * (1 - 2 * gutter)) / 2))
        indices += [base, base + 2, base + 1, base + 1, base + 2, base + 3]
    return _finish(np.array(positions), np.array(normals), np.array(uvs),
                   np.array(indices, np.uint32), np.array(uv1s))


def sphere(radius: float = 0.5, rings: int = 12, segments: int = 16) -> Arrays:
    theta = np.linspace(0, np.pi, rings + 1)
    phi = np.linspace(0, 2 * np.pi, segments + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    normal = np.stack([np.sin(t) * np.cos(p), np.cos(t), np.sin(t) * np.sin(p)],
                      axis=-1).reshape(-1, 3)
    uv = np.stack([p / (2 * np.pi), t / np.pi], axis=-1).reshape(-1, 2)
    return _finish(normal * radius, normal, uv, _grid_indices(segments, rings))


def load_obj(path: Path) -> Arrays:
    """Triangles of a Wavefront OBJ file (v, vt, vn, f; polygons fanned)."""
    positions, uvs, normals = [], [], []
    out_p, out_t, out_n = [], [], []
    for raw in path.read_text(encoding="utf-8", errors="replace").splitlines():
        parts = raw.split()
        if not parts:
            continue
        if parts[0] == "v":
            positions.append([float(x) for x in parts[1:4]])
        elif parts[0] == "vt":
            uvs.append([float(x) for x in parts[1:3]])
        elif parts[0] == "vn":
            normals.append([float(x) for x in parts[1:4]])
        elif parts[0] == "f":
            corners = [c.split("/") for c in parts[1:]]
            for k in range(1, len(corners) - 1):
                for corner in (corners[0], corners[k], corners[k + 1]):
                    out_p.append(positions[int(corner[0]) - 1])
                    out_t.append(uvs[int(corner[1]) - 1] if len(corner) > 1 and corner[1]
                                 else [0.0, 0.0])
                    out_n.append(normals[int(corner[2]) - 1] if len(corner) > 2 and corner[2]
                                 else [0.0, 1.0, 0.0])
    if not out_p:
        raise ValueError(f"{path}: no faces")
    position = np.array(out_p, float)
    normal = np.array(out_n, float)
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-8)
    indices = np.arange(len(position), dtype=np.uint32)
    return _finish(position, normal, np.array(out_t, float), indices)


PRIMITIVES = {"plane": plane, "box": box, "sphere": sphere}
