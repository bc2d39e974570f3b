"""The float data each AOV writes to an HDR file (.exr, .npy): what every channel holds.

A PNG of an AOV is a picture (tone-mapped, sRGB, 8-bit); these are the numbers behind
it, linear and unclipped, rows top to bottom, shape (height, width, channels).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class AovLayout:
    """The channels of one AOV (EXR channel names, in array order) and what they hold."""

    channels: tuple[str, ...]
    meaning: str


AOV_DATA: dict[str, AovLayout] = {
    "color": AovLayout(("R", "G", "B"), "linear HDR colour of the final frame, before tone "
                       "mapping (the background is the scene's background colour)"),
    "normal": AovLayout(("R", "G", "B"), "unit world-space normal x, y, z decoded from the "
                        "G-buffer; 0 where nothing is drawn"),
    "depth": AovLayout(("Z",), "view-space depth: distance along the camera's view axis, "
                       "in scene units; 0 where nothing is drawn (every surface is at least "
                       "`near` away)"),
    "light": AovLayout(("R", "G", "B", "A"), "the light buffer the material pass reads: rgb "
                       "ambient + diffuse light, a specular intensity; 0 where nothing is "
                       "drawn"),
    "albedo": AovLayout(("R", "G", "B"), "the material pass under a white light buffer "
                        "(rgb 1, specular 0): the linear diffuse colour; 0 where nothing is "
                        "drawn"),
}


def aov_data(frame: Any, aov: str, proj: np.ndarray) -> np.ndarray:
    """The float32 (h, w, channels) data of `aov` from a frame (`color` and `targets`);
    `proj` is the camera's projection matrix (row vectors), which depth is undone with."""
    if aov not in AOV_DATA:
        raise ValueError(f"unknown AOV '{aov}'; known: {', '.join(AOV_DATA)}")
    if aov == "color":
        return np.ascontiguousarray(frame.color[..., :3], np.float32)
    needed = "gbuffer" if aov == "normal" else aov
    if needed not in frame.targets:
        raise ValueError(f"this renderer's frame has no '{aov}' AOV")
    covered = frame.targets["depth"] < 1.0
    if aov == "normal":
        data = frame.targets["gbuffer"][..., :3].astype(np.float64) * 2.0 - 1.0
        length = np.linalg.norm(data, axis=-1, keepdims=True)
        data = np.where(length > 1e-8, data / np.maximum(length, 1e-8), 0.0)
    elif aov == "depth":
        data = _view_depth(frame.targets["depth"], proj)[..., None]
    else:
        data = frame.targets[aov][..., :len(AOV_DATA[aov].channels)]
    return np.where(covered[..., None], data, 0.0).astype(np.float32)


def _view_depth(depth: np.ndarray, proj: np.ndarray) -> np.ndarray:
    """View-space z from GL window depth of D3D clip z (z_ndc = 2 d - 1), through the
    inverse projection, so any projection matrix the renderer used is undone exactly."""
    height, width = depth.shape
    x = (np.arange(width) + 0.5) / width * 2 - 1
    y = 1 - (np.arange(height) + 0.5) / height * 2
    xs, ys = np.meshgrid(x, y)
    clip = np.stack([xs, ys, 2.0 * depth.astype(np.float64) - 1.0, np.ones_like(xs)], axis=-1)
    view = clip @ np.linalg.inv(proj)
    with np.errstate(divide="ignore", invalid="ignore"):
        return view[..., 2] / view[..., 3]
