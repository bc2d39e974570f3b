"""A render scene in Mitsuba 3: the independent path tracer ground truths are checked against.

`mitsuba_scene` turns triangles (as drawn: world space, one group per material) with
Lambertian albedo and emission, the scene's lights and the engine's camera into a Mitsuba
scene dictionary; `render` path-traces it (`path` integrator, `scalar_rgb` by default) and
returns the image in the engine's orientation.

Units: the engine's lights are "displayed" values: a white Lambertian surface facing a
directional light of colour c shows c (lpp/lighting.py: light buffer = colour * n.l, the
material multiplies by the albedo), i.e. outgoing radiance L = albedo * c * cos.  Mitsuba's
directional emitter takes the irradiance E on a perpendicular surface, which a diffuse
BSDF turns into L = albedo / pi * E * cos: so E = pi * c.  Emission e (what an emissive
surface shows) is Mitsuba's area-emitter radiance e.  Diffuse BSDFs are two-sided, as the
engine draws planes (a G-buffer normal does not depend on the side seen).

Not representable, refused with ValueError: point lights (the engine's falloff is
`(1 - d / range)^2` with no inverse square, Mitsuba's point emitter is `1 / d^2`) and
directional lights without shadows (Mitsuba's lights always cast them).

The engine's camera is left-handed (world +x to the right of an image looking along +z
with +y up); Mitsuba's `look_at` puts +x on the left, so `render` mirrors the image
left-right: pixel (row, column) of the result is the engine's pixel (row, column).
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import Light

DEFAULT_VARIANT = "scalar_rgb"


@dataclass(frozen=True)
class MaterialGroup:
    """Triangles (T, 3, 3) in world space sharing one Lambertian albedo and emission."""

    triangles: np.ndarray
    albedo: tuple[float, float, float]
    emission: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class PinholeCamera:
    """The engine's perspective camera: eye, target, vertical field of view, image size."""

    position: tuple[float, float, float]
    target: tuple[float, float, float]
    fov: float
    size: tuple[int, int]  # (width, height)


def groups_by_material(triangles: np.ndarray, albedo: np.ndarray,
                       emission: np.ndarray | None = None) -> list[MaterialGroup]:
    """Per-triangle (T, 3) albedo and emission folded into one group per distinct pair."""
    if emission is None:
        emission = np.zeros_like(albedo)
    keys = np.concatenate([albedo, emission], axis=1).round(6)
    unique, inverse = np.unique(keys, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    return [MaterialGroup(triangles[inverse == k], tuple(map(float, row[:3])),
                          tuple(map(float, row[3:]))) for k, row in enumerate(unique)]


def write_ply(path: Path, triangles: np.ndarray) -> None:
    """A binary little-endian PLY of an unindexed triangle soup (what Mitsuba's `ply` loads)."""
    vertices = np.ascontiguousarray(triangles, "<f4").reshape(-1, 3)
    count = len(vertices) // 3
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(vertices)}\nproperty float x\nproperty float y\n"
              f"property float z\nelement face {count}\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    faces = np.zeros(count, dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"] = 3
    faces["i"] = np.arange(3 * count, dtype=np.int32).reshape(-1, 3)
    path.write_bytes(header + vertices.tobytes() + faces.tobytes())


def light_dict(light: Light) -> dict:
    """One engine light as a Mitsuba emitter (see the module docstring for the units)."""
    if light.kind != "directional":
        raise ValueError(f"a {light.kind} light has the engine's (1 - d/range)^2 falloff, "
                         "which Mitsuba's point emitter (1/d^2) cannot represent")
    if not light.shadow:
        raise ValueError("a directional light without shadows cannot be represented in "
                         "Mitsuba (its lights always cast shadows)")
    direction = np.asarray(light.direction, float)
    return {"type": "directional", "direction": (direction / np.linalg.norm(direction)).tolist(),
            "irradiance": {"type": "rgb", "value": (np.pi * np.asarray(light.color)).tolist()}}


def mitsuba_scene(groups: Sequence[MaterialGroup], lights: Sequence[Light],
                  camera: PinholeCamera | None, folder: Path, max_depth: int = 3,
                  spp: int = 64, seed: int = 0) -> dict:
    """The Mitsuba scene dictionary; meshes are written as PLY files into `folder`."""
    import mitsuba as mi

    scene: dict = {"type": "scene",
                   "integrator": {"type": "path", "max_depth": max_depth, "hide_emitters": False}}
    for number, group in enumerate(groups):
        if not len(group.triangles):
            continue
        path = Path(folder) / f"group{number}.ply"
        write_ply(path, group.triangles)
        shape = {"type": "ply", "filename": str(path), "face_normals": True,
                 "bsdf": {"type": "twosided", "bsdf": {
                     "type": "diffuse",
                     "reflectance": {"type": "rgb", "value": list(group.albedo)}}}}
        if any(group.emission):
            shape["emitter"] = {"type": "area",
                                "radiance": {"type": "rgb", "value": list(group.emission)}}
        scene[f"group{number}"] = shape
    for number, light in enumerate(lights):
        scene[f"light{number}"] = light_dict(light)
    if camera is not None:
        width, height = camera.size
        scene["sensor"] = {
            "type": "perspective", "fov": float(camera.fov), "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(origin=list(camera.position),
                                                       target=list(camera.target),
                                                       up=[0.0, 1.0, 0.0]),
            "sampler": {"type": "independent", "sample_count": spp, "seed": seed},
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"}}
    return scene


def render(groups: Sequence[MaterialGroup], lights: Sequence[Light], camera: PinholeCamera,
           max_depth: int = 3, spp: int = 64, seed: int = 0,
           variant: str = DEFAULT_VARIANT) -> np.ndarray:
    """(H, W, 3) float64 radiance seen by the engine's camera, in the engine's orientation."""
    import mitsuba as mi

    mi.set_variant(variant)
    with tempfile.TemporaryDirectory(prefix="shadergen-mitsuba-") as folder:
        loaded = mi.load_dict(mitsuba_scene(groups, lights, camera, Path(folder), max_depth,
                                            spp, seed))
        image = np.array(mi.render(loaded, spp=spp, seed=seed), dtype=np.float64)
    return image[:, ::-1, :3]

