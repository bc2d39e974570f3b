"""A lightmapped frame against Mitsuba 3's path tracer: the image-space check of the bake.

Mitsuba (render/truth/mitsuba.py, the VCT helper's export) renders the bake scene's
triangles (world space, as drawn when no vtxFunc moves them) with the bake's albedo and
emission, the scene's lights and the engine's camera, all bounces (`path`, max_depth
16 by default): the light the engine shows is direct light from the light pre-pass
plus `albedo x E(n)` from the lightmap, which in the engine's units is Mitsuba's
radiance (mitsuba.py's docstring).  The error is over the pixels the engine covers: the
relative RMSE (RMSE / mean of the reference, all channels) and the relative bias.
Mitsuba images are cached like the other truths (`~/.cache/shadergen/truth/
mitsuba-lightmap/<hash>.npy`, the hash over every input and this module's VERSION).
"""

from __future__ import annotations

import hashlib
import io
import os
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_file import RenderScene
from shadergen.render.lightmap.scene import bake_scene
from shadergen.util.atomic import write_atomically

VERSION = 1


def default_cache() -> Path:
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "shadergen" / "truth" / "mitsuba-lightmap"


def mitsuba_image(scene: RenderScene, size: tuple[int, int], spp: int = 256,
                  max_depth: int = 16, seed: int = 0, cache_dir: Path | None = None,
                  refresh: bool = False) -> tuple[np.ndarray, bool]:
    """(H, W, 3) path-traced radiance in the engine's orientation, and whether it was cached."""
    from shadergen.render.truth.mitsuba import PinholeCamera, groups_by_material, render

    bake = bake_scene(scene)
    camera = scene.camera
    pinhole = PinholeCamera(tuple(map(float, camera.position)), tuple(map(float, camera.target)),
                            float(camera.fov), size)
    digest = hashlib.sha256()
    for array in (bake.triangles, bake.albedo, bake.emission):
        digest.update(np.ascontiguousarray(array, np.float64).tobytes())
    for light in scene.lights:
        digest.update(repr((light.kind, np.asarray(light.color).tolist(),
                            np.asarray(light.direction).tolist(), light.shadow)).encode())
    digest.update(repr((pinhole, spp, max_depth, seed, VERSION, _mitsuba_version())).encode())
    path = (cache_dir or default_cache()) / f"{digest.hexdigest()[:32]}.npy"
    if path.is_file() and not refresh:
        return np.load(path), True
    groups = groups_by_material(bake.triangles.astype(np.float64), bake.albedo, bake.emission)
    image = render(groups, scene.lights, pinhole, max_depth=max_depth, spp=spp, seed=seed)
    buffer = io.BytesIO()
    np.save(buffer, image)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, buffer.getvalue())
    return image, False


def _mitsuba_version() -> str:
    import mitsuba

    return mitsuba.__version__


def image_error(color: np.ndarray, reference: np.ndarray, covered: np.ndarray) -> dict:
    """Relative RMSE and bias of the engine's linear colour against the reference."""
    a = np.asarray(color, np.float64)[..., :3][covered]
    b = np.asarray(reference, np.float64)[..., :3][covered]
    mean = max(float(b.mean()), 1e-30)
    return {"rel_rmse": float(np.sqrt(np.mean((a - b) ** 2)) / mean),
            "rel_bias": float((a.mean() - b.mean()) / mean), "pixels": int(covered.sum())}
