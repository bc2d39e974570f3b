"""The bake's scene: world-space triangles of a render scene with albedo, emission and charts.

Every object of the scene becomes triangles in world space: its mesh (a
primitive or an OBJ file), bent on the CPU with the scene's two-bone palette when
skinned, once per instance when instanced.  Each (object, instance) is one
*chart*: one lightmap, addressed by the mesh's `uv1` (uvs.py makes sure it is
unique).  Vertex functions are not run: displacement (the curtains' wave, the
foliage's wind) is not in the bake; the GPU `lightmap` pass will run vtxFunc.

Materials, as best the CPU can tell without running sufFunc (README, "Photon-mapped
lightmaps"): the diffuse albedo is the mean colour of the `diffuseTex` texture (1
without one) times the `tint` or `baseColor` constant (scene value, else the
surface's default), clamped to [0, 1]; emission is `emissiveColor * intensity`
times the mean of `emissiveTex`, in the engine's displayed units (a white
surface under an infinite emitter of emission e shows e).  Transparent surfaces
(RenderType transparent) neither block light nor get a lightmap.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import Light, RenderScene, SceneObject
from shadergen.render.core.transforms import bone_palette, world_matrix
from shadergen.render.lightmap.uvs import lightmap_mesh


@dataclass
class Chart:
    """One lightmap: the triangles `first:first+count` of the bake scene."""

    name: str
    object_key: str
    surface: str
    instance: int | None
    first: int
    count: int


@dataclass
class BakeScene:
    """Triangles (T, 3, 3) in world space and what the bake needs per triangle."""

    triangles: np.ndarray
    vertex_normals: np.ndarray      # (T, 3, 3), unit, world space
    uv: np.ndarray                  # (T, 3, 2) lightmap uv1 of the corners
    albedo: np.ndarray              # (T, 3) diffuse reflectance in [0, 1]
    emission: np.ndarray            # (T, 3) displayed emission (physical radiance * pi)
    chart_of: np.ndarray            # (T,) chart index
    charts: list[Chart]
    lights: list[Light]
    center: np.ndarray = field(default_factory=lambda: np.zeros(3))
    radius: float = 1.0
    # (T,) each triangle's number in its chart's mesh (the draw's SV_PrimitiveID); empty:
    # the triangles are the meshes' own, none dropped
    source: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))

    @cached_property
    def face_normals(self) -> np.ndarray:
        """Unit geometric normals on the side the vertex normals point to (the front), whatever
        the winding: emission leaves the front, and a ray hitting it from there sees it."""
        t = self.triangles.astype(np.float64)
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-30)
        flip = np.sum(n * self.vertex_normals.sum(axis=1), axis=1) < 0.0
        return np.where(flip[:, None], -n, n)

    @cached_property
    def areas(self) -> np.ndarray:
        t = self.triangles.astype(np.float64)
        return 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)


@dataclass
class Material:
    albedo: np.ndarray
    emission: np.ndarray
    transparent: bool


def bake_scene(scene: RenderScene) -> BakeScene:
    """The scene's opaque objects as world-space triangles, one chart per object instance."""
    parts: list[dict[str, np.ndarray]] = []
    charts: list[Chart] = []
    first = 0
    for obj in scene.objects:
        material = material_of(obj, scene.include_dirs)
        if material.transparent:
            continue
        mesh = lightmap_mesh(obj.geometry)
        positions, normals = _skinned(obj, mesh)
        placements = obj.instances or [obj.position]
        for number, position in enumerate(placements):
            world = world_matrix(position, obj.rotation, obj.scale)
            part = _placed(positions, normals, mesh, world)
            count = len(part["triangles"])
            part["albedo"] = np.tile(material.albedo, (count, 1))
            part["emission"] = np.tile(material.emission, (count, 1))
            part["chart_of"] = np.full(count, len(charts))
            part["source"] = np.arange(count)
            instance = number if obj.instances else None
            name = obj.key if instance is None else f"{obj.key}.i{number}"
            charts.append(Chart(name, obj.key, obj.surface.name, instance, first, count))
            first += count
            parts.append(part)
    if not parts:
        raise ValueError("the scene has no opaque object to bake")
    joined = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    joined, charts = _without_degenerate(joined, charts)
    points = joined["triangles"].reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    center = (low + high) / 2
    return BakeScene(joined["triangles"].astype(np.float32), joined["vertex_normals"],
                     joined["uv"], joined["albedo"], joined["emission"], joined["chart_of"],
                     charts, list(scene.lights), center,
                     float(np.linalg.norm(high - low) / 2) + 1e-3, joined["source"])


def _without_degenerate(joined: dict[str, np.ndarray],
                        charts: list[Chart]) -> tuple[dict[str, np.ndarray], list[Chart]]:
    """Drop triangles without area in world space (a sphere's pole row): no ray hits them and
    no pixel samples their texels, and they have no normal to shoot gather rays about."""
    t = joined["triangles"]
    area = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    keep = area > 1e-10 * max(float(area.max()), 1e-30)
    if keep.all():
        return joined, charts
    kept = np.cumsum(np.concatenate([[0], keep.astype(np.int64)]))
    charts = [replace(c, first=int(kept[c.first]),
                      count=int(kept[c.first + c.count] - kept[c.first])) for c in charts]
    return {key: value[keep] for key, value in joined.items()}, charts


def material_of(obj: SceneObject, include_dirs: list[Path]) -> Material:
    """Albedo, emission and transparency of an object's surface with the scene's values."""
    from shadergen.frontend.parse import parse
    from shadergen.semantics.material_params import material_params, render_state

    unit = parse(obj.surface, include_dirs=[str(d) for d in include_dirs])
    params, _ = material_params(unit)
    state, _ = render_state(unit)
    values = {p.name: p.default for p in params}
    values.update(obj.constants)

    def colour(name: str) -> np.ndarray | None:
        value = values.get(name)
        if isinstance(value, list | tuple) and len(value) >= 3:
            return np.asarray(value[:3], float)
        if isinstance(value, int | float) and not isinstance(value, bool):
            return np.full(3, float(value))
        return None

    def texture_mean(name: str) -> np.ndarray:
        texture = obj.textures.get(name)
        if texture is None or texture.data.ndim != 3:
            return np.ones(3)
        return texture.data[..., :3].reshape(-1, 3).mean(axis=0).astype(float)

    tint = colour("tint")
    if tint is None:
        tint = colour("baseColor")
    albedo = np.clip(texture_mean("diffuseTex") * (np.ones(3) if tint is None else tint), 0, 1)
    emissive = colour("emissiveColor")
    emission = np.zeros(3)
    if emissive is not None:
        intensity = values.get("intensity", 1.0)
        intensity = float(intensity) if isinstance(intensity, int | float) else 1.0
        emission = np.maximum(emissive * intensity * texture_mean("emissiveTex"), 0.0)
    return Material(albedo, emission, state.type == "transparent")


def _skinned(obj: SceneObject, mesh: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Object-space positions and normals, blended by the bone palette for skinned meshes."""
    positions = mesh["position"].astype(np.float64)
    normals = mesh["normal"].astype(np.float64)
    if obj.mesh != "skinned":
        return positions, normals
    palette = bone_palette(obj.bend, obj.pivot_y)
    skin = np.einsum("vk,vkij->vij", mesh["boneWeights"].astype(np.float64),
                     palette[mesh["boneIndices"].astype(np.int64)])
    ones = np.ones((len(positions), 1))
    moved = np.einsum("vi,vij->vj", np.concatenate([positions, ones], axis=1), skin)[:, :3]
    turned = np.einsum("vi,vij->vj", np.concatenate([normals, 0 * ones], axis=1), skin)[:, :3]
    return moved, turned


def _placed(positions: np.ndarray, normals: np.ndarray, mesh: dict[str, np.ndarray],
            world: np.ndarray) -> dict[str, np.ndarray]:
    tri = mesh["indices"].astype(np.int64).reshape(-1, 3)
    p = positions @ world[:3, :3] + world[3, :3]
    n = normals @ np.linalg.inv(world[:3, :3]).T
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return {"triangles": p[tri], "vertex_normals": n[tri],
            "uv": mesh["uv1"].astype(np.float64)[tri]}
