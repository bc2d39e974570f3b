"""`--check-finite`: where a frame first holds NaN or Inf, target by target, in the order
the passes made them, so the first finding names the pass that went wrong."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

# (target, the pass that writes it) of each renderer (by registry name), in the order
# they run.  A target
# a frame has that is not listed is scanned after these, its pass unnamed.
TARGET_PASSES: dict[str, tuple[tuple[str, str], ...]] = {
    "light-pre-pass": (("shadow", "depth (shadow map)"), ("gbuffer", "gbuffer"),
                       ("depth", "gbuffer"), ("ao", "ambient occlusion (render/ssao)"),
                       ("voxels", "voxel cone tracing (render/vct)"),
                       ("indirect", "voxel cone tracing (render/vct)"),
                       ("light", "light accumulation"),
                       ("color", "material + forward (transparent)"),
                       ("albedo", "material under a white light buffer")),
    "forward": (("color", "forward"),),
}


@dataclass(frozen=True)
class NonFinite:
    """The first non-finite value of one target (rows top to bottom)."""

    target: str
    pass_name: str
    x: int
    y: int
    channel: int | None
    value: float
    count: int      # values in the target that are not finite

    def message(self) -> str:
        channel = "" if self.channel is None else f", channel {self.channel}"
        return (f"target '{self.target}' (pass: {self.pass_name}) is not finite: "
                f"{self.value} at pixel x={self.x} y={self.y}{channel}; "
                f"{self.count} non-finite values in all")


def targets_in_order(frame: Any, renderer: str) -> list[tuple[str, str, np.ndarray]]:
    """(target, pass, data) of every target the frame holds, its colour included."""
    arrays = {"color": frame.color, **frame.targets}
    listed = [(t, p) for t, p in TARGET_PASSES.get(renderer, ()) if t in arrays]
    known = {t for t, _ in listed}
    listed += [(t, "unnamed") for t in arrays if t not in known]
    return [(t, p, arrays[t]) for t, p in listed]


def non_finite(frame: Any, renderer: str) -> list[NonFinite]:
    """Every target holding NaN or Inf, in pass order, each with its first bad pixel."""
    return [found for target, pass_name, data in targets_in_order(frame, renderer)
            if (found := _first(target, pass_name, np.asarray(data))) is not None]


def _first(target: str, pass_name: str, data: np.ndarray) -> NonFinite | None:
    bad = ~np.isfinite(data)
    if not bad.any():
        return None
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    channel = index[2] if len(index) > 2 else None
    return NonFinite(target, pass_name, index[1], index[0], channel, float(data[index]),
                     int(bad.sum()))

