"""The scene file's `[ao]` table: which AO method and which knobs, checked by key.

    [ao]
    method = "gtao"            # a name from render/ssao/methods.py METHODS
    radius = 0.5               # view-space units, the truth's ray length too
    far_start = 0.5            # depth difference where far samples start being replaced
    far_end = 1.0              # ... and count as far (pair weights 1 / 0.5 / 0)
    max_radius_screen = 0.2    # largest sampling radius, a fraction of the image height
    blur_tolerance = 0.05      # bilateral weights: plane distance relative to depth
    # the method's own knobs, overriding its definition:
    pairs = 6                  # angle kernel: sample pairs
    slices = 2                 # gtao: directions per pixel
    steps = 3                  # gtao: samples per side
    rotations = 16             # pattern rotations over the 4x4 block (1..16)
    resolution = 2             # AO resolution divisor (1: full, 2: half, 4: quarter)
    blur = true                # bilateral blur and bilateral upsampling

`--ao METHOD` on the command line overrides `method`; the knobs apply to it too.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from shadergen.render.ssao.methods import METHODS, AoMethod, AoParameters
from shadergen.util.toml_file import TomlFile

_NUMBERS = {"radius", "far_start", "far_end", "max_radius_screen", "blur_tolerance"}
_INTEGERS = {"pairs": (1, 16), "slices": (1, 8), "steps": (1, 16), "rotations": (1, 16),
             "resolution": (1, 4)}
_KEYS = {"method", "blur", *_NUMBERS, *_INTEGERS}


@dataclass(frozen=True)
class AoSettings:
    method: AoMethod | None
    parameters: AoParameters
    knobs: dict[str, Any] = field(default_factory=dict)

    def apply(self, method: AoMethod) -> AoMethod:
        """`method` with this scene's knobs."""
        return replace(method, **self.knobs)


def load_ao_settings(path: Path) -> AoSettings:
    """The `[ao]` table of a scene file (defaults when it has none); diagnostics on bad keys."""
    reader = TomlFile(path, "scene file")
    table = reader.load().get("ao", {})
    if not isinstance(table, dict):
        raise reader.fail("'ao' must be a table", "ao")
    reader.check_keys(table, _KEYS, "[ao]")
    method = None
    if "method" in table:
        name = table["method"]
        if name not in METHODS:
            raise reader.fail(f"unknown AO method '{name}'; known: {', '.join(METHODS)}",
                              "method")
        method = METHODS[name]
    numbers = {}
    for key in sorted(_NUMBERS & set(table)):
        value = table[key]
        if not isinstance(value, int | float) or isinstance(value, bool) or value <= 0:
            raise reader.fail(f"'{key}' must be a positive number", key)
        numbers[key] = float(value)
    knobs: dict[str, Any] = {}
    for key in sorted(set(_INTEGERS) & set(table)):
        low, high = _INTEGERS[key]
        value = table[key]
        if not isinstance(value, int) or isinstance(value, bool) or not low <= value <= high:
            raise reader.fail(f"'{key}' must be an integer from {low} to {high}", key)
        knobs["scale" if key == "resolution" else key] = value
    if "blur" in table:
        if not isinstance(table["blur"], bool):
            raise reader.fail("'blur' must be true or false", "blur")
        knobs["blur"] = knobs["bilateral_upsample"] = table["blur"]
    return AoSettings(method, AoParameters(**numbers), knobs)
