"""The SSAO renderer's hook into the light pre-pass: an AO function of the G-buffer.

`occlusion_for(method, parameters)` returns what `render/lpp/renderer.Renderer`
takes as `occlusion`: given the G-buffer and depth it runs the method's chain on
the GPU and returns full-resolution visibility (NaN where no geometry), which
the renderer multiplies the ambient term by (AOV `ao`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from shadergen.render.core.transforms import Camera
from shadergen.render.ssao.chain import ChainInputs, run_chain
from shadergen.render.ssao.methods import AoMethod, AoParameters


def occlusion_for(method: AoMethod, parameters: AoParameters
                  ) -> Callable[[np.ndarray, np.ndarray, Camera, float, float], np.ndarray]:
    def occlusion(gbuffer: np.ndarray, depth: np.ndarray, camera: Camera, near: float,
                  far: float) -> np.ndarray:
        visibility = run_chain(method, parameters,
                               ChainInputs(depth, gbuffer, camera, near, far))
        return np.where(depth < 1.0, visibility, np.nan)

    return occlusion
