"""A rendered frame: its linear HDR colour, every intermediate target, and its AOVs as images.

An AOV is a target shown one of three ways: `hdr` (Reinhard tone mapping), `unit`
(values already in [0, 1], e.g. a packed normal or an albedo) or `depth` (near bright,
far dark, nothing drawn black).  A renderer says which target each of its AOVs shows;
`color` is the frame's colour.  Every image is 8-bit sRGB.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

DISPLAYS = ("hdr", "unit", "depth")


@dataclass
class Frame:
    """Every target of one frame, for AOVs and for checking (no NaN/Inf anywhere)."""

    color: np.ndarray                 # linear HDR, (h, w, 4)
    targets: dict[str, np.ndarray] = field(default_factory=dict)
    renderer: str = ""
    aovs: Mapping[str, tuple[str, str]] = field(
        default_factory=lambda: {"color": ("color", "hdr")})   # AOV -> (target, display)

    def image(self, aov: str = "color") -> np.ndarray:
        """8-bit sRGB (h, w, 3) of an AOV."""
        if aov not in self.aovs:
            raise ValueError(f"unknown AOV '{aov}'; known: {', '.join(self.aovs)}")
        target, display = self.aovs[aov]
        data = self.color if target == "color" else self.targets[target]
        if display == "hdr":
            rgb = data[..., :3]
            rgb = rgb / (1.0 + rgb)  # Reinhard
        elif display == "unit":
            rgb = data[..., :3]
        elif display == "depth":
            covered = data < 1.0
            low = data[covered].min() if covered.any() else 0.0
            rgb = np.repeat(np.where(covered, 1 - (data - low) / max(1 - low, 1e-6), 0)[..., None],
                            3, axis=-1)
        else:
            raise ValueError(f"unknown AOV display '{display}'; known: {', '.join(DISPLAYS)}")
        rgb = np.clip(rgb, 0.0, 1.0)
        srgb = np.where(rgb <= 0.0031308, rgb * 12.92, 1.055 * rgb ** (1 / 2.4) - 0.055)
        return (srgb * 255 + 0.5).astype(np.uint8)
