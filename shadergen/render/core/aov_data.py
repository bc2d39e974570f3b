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
    masked: bool = True   # 0 where nothing is drawn (else the target's own value there)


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
    "ao": AovLayout(("Y",), "ambient visibility from the scene's AO method (render/ssao): "
                    "1 unoccluded, 0 fully occluded; 1 where nothing is drawn and when the "
                    "scene has no AO", masked=False),
    "indirect": AovLayout(("R", "G", "B"), "voxel cone traced indirect light (`--gi vct`, "
                          "render/vct) as the light buffer holds it: what a white surface "
                          "shows; 0 where nothing is drawn and without GI"),
    "voxels": AovLayout(("R", "G", "B", "A"), "inspection of the VCT volume: one horizontal "
                        "slice (at the camera target's height) of every mip level side by "
                        "side, rgb premultiplied radiance, a opacity; 0 without GI",
                        masked=False),
}


def aov_layout(frame: Any, aov: str) -> AovLayout:
    """The layout of `aov`: from AOV_DATA, else from how the frame displays it (a
    renderer's own AOV: `hdr` and `unit` targets as stored, `depth` as view depth)."""
    if aov in AOV_DATA:
        return AOV_DATA[aov]
    target, display = _shown(frame, aov)
    if display == "depth":
        return AovLayout(("Z",), "view-space depth; 0 where nothing is drawn")
    data = frame.color if target == "color" else frame.targets[target]
    count = 1 if data.ndim == 2 else min(data.shape[-1], 4)
    return AovLayout(("Y",) if count == 1 else ("R", "G", "B", "A")[:count],
                     f"the '{target}' target as stored")


def aov_data(frame: Any, aov: str, proj: np.ndarray) -> np.ndarray:
    """The float32 (h, w, channels) data of `aov` from a frame (`color` and `targets`);
    `proj` is the camera's projection matrix (row vectors), which depth is undone with."""
    if aov == "color":
        return np.ascontiguousarray(frame.color[..., :3], np.float32)
    target, display = _shown(frame, aov)
    data = frame.color if target == "color" else frame.targets[target]
    if display == "depth":
        return np.where(data < 1.0, _view_depth(data, proj), 0.0)[..., None].astype(np.float32)
    if aov == "normal":
        data = _unit_normals(data[..., :3])
    data = (data[..., None] if data.ndim == 2 else data)[..., :len(aov_layout(frame, aov).channels)]
    if aov in AOV_DATA and AOV_DATA[aov].masked and "depth" in frame.targets:
        data = np.where((frame.targets["depth"] < 1.0)[..., None], data, 0.0)
    return data.astype(np.float32)


def _unit_normals(packed: np.ndarray) -> np.ndarray:
    """G-buffer `n * 0.5 + 0.5` back to unit vectors (0 where the target holds none)."""
    normal = packed.astype(np.float64) * 2.0 - 1.0
    length = np.linalg.norm(normal, axis=-1, keepdims=True)
    return np.where(length > 1e-8, normal / np.maximum(length, 1e-8), 0.0)


def _shown(frame: Any, aov: str) -> tuple[str, str]:
    """(target, display) of an AOV, from the frame's own table."""
    aovs = getattr(frame, "aovs", None) or {}
    if aov not in aovs:
        raise ValueError(f"unknown AOV '{aov}'; this frame has: {', '.join(aovs) or 'none'}")
    return aovs[aov]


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
