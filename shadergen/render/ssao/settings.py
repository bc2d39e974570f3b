"""The scene file's `[ao]` table: which AO method and which knobs, checked by key.

    [ao]
    method = "gtao"            # a name from render/ssao/methods.py METHODS
    radius = 0.5               # view-space units, the truth's ray length too
    far_start = 0.5            # depth difference where far samples start being replaced
    far_end = 1.0              # ... and count as far (pair weights 1 / 0.5 / 0)
    max_radius_screen = 0.2    # largest sampling radius, a fraction of the image height
    blur_tolerance = 0.05      # bilateral weights: plane distance relative to depth

`--ao METHOD` on the command line overrides `method`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from shadergen.render.ssao.methods import METHODS, AoMethod, AoParameters
from shadergen.util.toml_file import TomlFile

_KEYS = {"method", "radius", "far_start", "far_end", "max_radius_screen", "blur_tolerance"}


@dataclass(frozen=True)
class AoSettings:
    method: AoMethod | None
    parameters: AoParameters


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
    for key in _KEYS - {"method"}:
        if key in table:
            value = table[key]
            if not isinstance(value, int | float) or isinstance(value, bool) or value <= 0:
                raise reader.fail(f"'{key}' must be a positive number", key)
            numbers[key] = float(value)
    return AoSettings(method, AoParameters(**numbers))
