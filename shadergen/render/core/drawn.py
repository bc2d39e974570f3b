"""World-space triangles exactly as a renderer's `gbuffer` pass draws them, per object:
what ray-traced ground truths (AO, indirect light) trace against."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np


def drawn_triangles_by_object(renderer: Any, objects: Sequence[Any] | None = None
                              ) -> Iterator[tuple[Any, np.ndarray]]:
    """(object, its (T, 3, 3) world-space triangles) for each opaque object drawn.

    Captured from each variant's vertex (or domain) stage by transform feedback
    (core/draw.py `capture_positions`), so skinning, instancing, tessellation and
    vertex displacement are exactly what was rasterised; clip space back to world
    through the camera.
    """
    from shadergen.render.core.draw import capture_positions
    from shadergen.render.core.object_inputs import object_inputs
    from shadergen.render.core.program import variant_sources

    if objects is None:
        objects = renderer.split_transparent()[0]
    clip_to_world = np.linalg.inv(renderer.camera.view_proj)
    for obj in objects:
        variant = renderer.variants.get(obj, "gbuffer")
        if variant is None:
            continue
        inputs = object_inputs(renderer.scene, obj, renderer.camera, variant.reflection,
                               renderer.size)
        clip = capture_positions(variant_sources(variant.files, variant.stem),
                                 variant.reflection, inputs).reshape(-1, 4)
        world = clip.astype(np.float64) @ clip_to_world
        yield obj, (world[:, :3] / world[:, 3:4]).reshape(-1, 3, 3)
