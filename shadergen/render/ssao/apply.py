"""The SSAO renderer's hook into the reference renderers: visibility for the ambient term.

`scene_ao` runs the AO chain a scene asks for (its `[ao]` table, or the renderers'
`--ao METHOD` option; "none" turns the scene's method off) on a G-buffer and returns
full-resolution visibility, 1 where no geometry is; the light pre-pass multiplies
its light buffer's ambient term by it, the forward path its ambient colour's share
(render/forward/renderer.py).  `ao_target` is the `ao` AOV's target.
"""

from __future__ import annotations

import numpy as np

from shadergen.render.core.scene_file import RenderScene
from shadergen.render.core.transforms import Camera
from shadergen.render.ssao.chain import ChainInputs, run_chain
from shadergen.render.ssao.methods import METHODS, AoMethod
from shadergen.render.ssao.settings import load_ao_settings


def chosen_method(scene: RenderScene, choice: str | None) -> AoMethod | None:
    """The AO method to run: `choice` (a name, "none" or None for the scene's own), with
    the scene's `[ao]` knobs applied."""
    if choice == "none":
        return None
    settings = load_ao_settings(scene.path)
    method = METHODS[choice] if choice else settings.method
    return None if method is None else settings.apply(method)


def scene_ao(scene: RenderScene, camera: Camera, gbuffer: np.ndarray, depth: np.ndarray,
             choice: str | None) -> np.ndarray | None:
    """(H, W) visibility from the G-buffer, or None when the scene has no AO."""
    method = chosen_method(scene, choice)
    if method is None:
        return None
    parameters = load_ao_settings(scene.path).parameters
    visibility = run_chain(method, parameters, ChainInputs(depth, gbuffer, camera,
                                                           scene.camera.near, scene.camera.far))
    return np.where(depth < 1.0, visibility, 1.0)


def ao_target(visibility: np.ndarray | None, shape: tuple[int, int]) -> np.ndarray:
    """The `ao` AOV's (H, W, 3) target: the visibility in grey, white when AO is off."""
    values = np.ones(shape, np.float32) if visibility is None else visibility.astype(np.float32)
    return np.repeat(values[..., None], 3, axis=-1)
