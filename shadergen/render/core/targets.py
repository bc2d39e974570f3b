"""Offscreen render targets: float32 colour targets by the reflection, a depth buffer,
and reading them back as arrays with row 0 at the top (as D3D has it)."""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from shadergen.render.core.context import HarnessError
from shadergen.render.core.scene_inputs import parse_type

Reflection = Mapping[str, Any]


@dataclass
class RenderResult:
    """What one draw produced.

    `targets` maps each reflected render target's name to a float32 array
    (height, width, components) -- (H, W, 4) for a float4 target; a variant with
    no render targets gets {"depth": (H, W)} instead.  Row 0 is the top row of the
    image.  `depth` is the window-space depth buffer in every case (1.0 where
    nothing was drawn; GL maps the D3D clip z in [0, 1] to depth in [0.5, 1]).
    """

    targets: dict[str, np.ndarray]
    depth: np.ndarray
    renderer: str
    version: str


_TARGET_INDEX = re.compile(r"SV_Target(\d*)$", re.IGNORECASE)


def render_targets(reflection: Reflection) -> dict[int, tuple[str, int]]:
    """Render-target index (= fragment output location) -> (name, components)."""
    targets: dict[int, tuple[str, int]] = {}
    for target in reflection.get("render_targets") or ():
        match = _TARGET_INDEX.match(target["semantic"])
        if match is None:
            raise HarnessError(f"render target '{target['name']}': semantic "
                               f"'{target['semantic']}' is not SV_TargetN")
        value_type = parse_type(target["type"])
        if value_type.kind != "float" or value_type.matrix or value_type.array is not None:
            raise HarnessError(f"render target '{target['name']}': only float targets are "
                               f"supported, not '{target['type']}'")
        targets[int(match.group(1) or 0)] = (target["name"], value_type.cols)
    return targets



def read(texture: Any, width: int, height: int, components: int) -> np.ndarray:
    """A float32 texture as (height, width, components), row 0 at the top."""
    data = np.frombuffer(texture.read(), dtype=np.float32).reshape(height, width, components)
    return data[::-1].copy()


class Targets:
    """A framebuffer of one colour texture per render-target index and a depth texture.

    `colors` is (width, height, components) per target; `keep` collects the GL
    objects for the caller to release.
    """

    def __init__(self, ctx: Any, size: tuple[int, int], colors: list[int],
                 keep: list[Any], depth: bool = True) -> None:
        self.size = size
        self.colors = [ctx.texture(size, components, dtype="f4") for components in colors]
        self.depth = ctx.depth_texture(size) if depth else None
        keep += [*self.colors, *([self.depth] if depth else [])]
        self.framebuffer = ctx.framebuffer(color_attachments=self.colors,
                                           depth_attachment=self.depth)
        keep.append(self.framebuffer)

    def color(self, index: int) -> np.ndarray:
        width, height = self.size
        return read(self.colors[index], width, height, self.colors[index].components)

    def depth_image(self) -> np.ndarray:
        width, height = self.size
        return read(self.depth, width, height, 1)[..., 0]


def for_reflection(ctx: Any, reflection: Reflection, size: tuple[int, int],
                   keep: list[Any]) -> tuple[Targets, dict[int, tuple[str, int]]]:
    """Targets for a variant's render targets (gaps in the indices get an unread float4)."""
    targets = render_targets(reflection)
    colors = [targets[i][1] if i in targets else 4 for i in range(max(targets, default=-1) + 1)]
    return Targets(ctx, size, colors, keep), targets


def result(made: Targets, targets: dict[int, tuple[str, int]], renderer: str,
           version: str) -> RenderResult:
    """Read the targets back as a RenderResult (depth as the target when there is none)."""
    images = {name: made.color(index) for index, (name, _) in sorted(targets.items())}
    depth = made.depth_image()
    if not targets:
        images["depth"] = depth
    return RenderResult(images, depth, renderer, version)
