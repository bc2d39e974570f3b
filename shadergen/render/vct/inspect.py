"""The `voxels` inspection AOV: a horizontal slice of every mip level, side by side."""

from __future__ import annotations

import numpy as np


def slices_mosaic(pipeline, size: tuple[int, int], height: float) -> np.ndarray:
    """(H, W, 4): the base volume's level 0, then each level of the +y chain (anisotropic)
    or of the base (isotropic), each sliced at world height `height` and shown as a square
    cell (nearest texels, -z at the bottom, -x at the left) in one row across the frame."""
    width, frame_height = size
    grid = pipeline.grid
    fraction = float(np.clip((height - grid.origin[1]) / grid.extent, 0.0, 1.0))
    levels = [pipeline.slice(0, None, fraction)]
    chain = pipeline.settings.levels
    if pipeline.aniso:
        levels += [pipeline.slice(level, 2, fraction) for level in range(chain)]
    else:
        levels += [pipeline.slice(level, None, fraction) for level in range(1, chain + 1)]
    out = np.zeros((frame_height, width, 4), np.float32)
    cell = max(1, min(width // len(levels), frame_height))
    top = (frame_height - cell) // 2
    for number, image in enumerate(levels):
        n = image.shape[0]
        index = np.minimum((np.arange(cell) * n) // cell, n - 1)
        # texel (x, z) of the slice; rows of the picture run from +z (top) to -z
        shown = image[index][:, index][::-1]
        out[top:top + cell, number * cell:(number + 1) * cell] = shown
    return out
