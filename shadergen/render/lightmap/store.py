"""The baked lightmaps on disk: three fp16 textures per chart and a JSON index.

For every chart (object instance) `NAME`, `NAME.sh_r.npy`, `NAME.sh_g.npy` and
`NAME.sh_b.npy` hold the red, green and blue channel's L1 SH coefficients: NumPy
arrays of dtype `<f2` (IEEE half), shape (R, R, 4), RGBA = (c0, cx, cy, cz) of
sh.py's basis (incoming radiance, physical units), row j at v = (j + 0.5) / R.
`index.json` (format `shadergen-lightmap-1`) lists the charts with their object,
surface, instance and files, the basis, the settings and the bake's statistics.
Every file is written atomically and the index last (any old one is removed
first), so a reader that finds an index finds the complete bake it describes.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.render.lightmap.bake import BakeResult
from shadergen.util.atomic import write_atomically

FORMAT = "shadergen-lightmap-1"
CHANNELS = ("r", "g", "b")


def write(result: BakeResult, out: Path, scene_path: Path | None = None) -> Path:
    """Write the textures and then the index into `out`; returns the index's path."""
    out.mkdir(parents=True, exist_ok=True)
    index_path = out / "index.json"
    index_path.unlink(missing_ok=True)
    charts = []
    for number, chart in enumerate(result.scene.charts):
        files = {}
        for channel, name in enumerate(CHANNELS):
            file_name = f"{chart.name}.sh_{name}.npy"
            buffer = io.BytesIO()
            np.save(buffer, np.ascontiguousarray(result.maps[number, :, :, channel, :],
                                                 np.dtype("<f2")))
            write_atomically(out / file_name, buffer.getvalue())
            files[name] = file_name
        charts.append({"name": chart.name, "object": chart.object_key,
                       "surface": chart.surface, "instance": chart.instance,
                       "covered_texels": int(np.sum(result.texels.chart == number)),
                       "textures": files})
    index: dict[str, Any] = {
        "format": FORMAT,
        "scene": str(scene_path) if scene_path else None,
        "resolution": result.settings.resolution,
        "texel_layout": "array[j, i] at uv ((i + 0.5) / R, (j + 0.5) / R)",
        "texture_format": "npy <f2 (R, R, 4): c0, cx, cy, cz of one colour channel",
        "basis": {"Y00": 0.282095, "Y1": 0.488603, "order": ["1", "x", "y", "z"],
                  "quantity": "indirect incoming radiance (everything but the scene's lights)"},
        "charts": charts,
        "stats": result.stats,
    }
    write_atomically(index_path, json.dumps(index, indent=2) + "\n")
    return index_path


def read(out: Path) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
    """The index and every chart's coefficients as float16 (R, R, 3, 4)."""
    index = json.loads((out / "index.json").read_text(encoding="utf-8"))
    if index.get("format") != FORMAT:
        raise ValueError(f"{out / 'index.json'}: not a {FORMAT} index")
    maps = {}
    for chart in index["charts"]:
        maps[chart["name"]] = np.stack([np.load(out / chart["textures"][c]) for c in CHANNELS],
                                       axis=2)
    return index, maps
