"""Baked L1 SH lightmaps at run time: `render lpp|forward --gi lightmap --lightmaps DIR`.

The renderer draws its `material` (light pre-pass) or `forward` pass as the
`material-lightmap` / `forward-lightmap` pass (templates/passes/), which adds
`albedo x occlusion x E(n)` for sufFunc's normal-mapped normal, E from the object's
three SH textures (resources.hlsli, `lightmapIrradiance`) with the chosen
reconstruction.  Each object is drawn with its lightmap mesh (uvs.py: the same uv1
the bake rasterized) and its own textures; an instanced object once per instance,
each with its chart.  Surfaces without a chart (transparent ones) keep their pass.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.render.core.scene_file import RenderScene, SceneObject
from shadergen.render.core.scene_inputs import TextureData
from shadergen.render.lightmap import store
from shadergen.render.lightmap.sh import RECONSTRUCTIONS
from shadergen.render.lightmap.uvs import lightmap_mesh
from shadergen.util.diagnostics import CompileError, Diagnostic

SUBSTITUTES = {"material": "material-lightmap", "forward": "forward-lightmap"}
TEXTURES = ("lightmapR", "lightmapG", "lightmapB")


@dataclass
class Lightmaps:
    """A bake's charts by (object key, instance), float32 (R, R, 3, 4), and the reconstruction."""

    folder: Path
    charts: dict[tuple[str, int | None], np.ndarray]
    reconstruction: str
    substitutes: dict[str, str]

    @staticmethod
    def load(folder: Path, scene: RenderScene, reconstruction: str = "geomerics") -> Lightmaps:
        """The bake in `folder`; a missing or foreign bake is an input error."""
        if reconstruction not in RECONSTRUCTIONS:
            raise CompileError(Diagnostic.error(
                f"unknown SH reconstruction '{reconstruction}'; known: "
                f"{', '.join(RECONSTRUCTIONS)}"))
        if not (folder / "index.json").is_file():
            raise CompileError(Diagnostic.error(
                f"--lightmaps {folder}: no index.json there; bake one with `shadergen bake "
                f"lightmap --scene {scene.path} -o {folder}`"))
        try:
            index, maps = store.read(folder)
        except (OSError, ValueError, KeyError) as error:
            raise CompileError(Diagnostic.error(f"--lightmaps {folder}: {error}")) from None
        keys = {o.key for o in scene.objects}
        charts = {}
        for chart in index["charts"]:
            if chart["object"] not in keys:
                raise CompileError(Diagnostic.error(
                    f"--lightmaps {folder}: chart '{chart['name']}' is for '{chart['object']}', "
                    f"which {scene.path} does not have (baked from another scene?)"))
            charts[(chart["object"], chart["instance"])] = \
                maps[chart["name"]].astype(np.float32)
        return Lightmaps(folder, charts, reconstruction, dict(SUBSTITUTES))

    @property
    def dark(self) -> dict[str, TextureData]:
        """Textures that turn the indirect term off (the albedo AOV)."""
        return {name: TextureData("Texture2D", np.zeros((1, 1, 4), np.float32))
                for name in TEXTURES}

    def parts(self, obj: SceneObject) -> list[tuple[SceneObject, dict[str, Any], dict[str, Any]]]:
        """One draw per instance, each with its chart's textures and the lightmap mesh."""
        mesh = lightmap_mesh(obj.geometry)
        placed = [(None, obj)] if not obj.instances else \
            [(n, replace(obj, instances=[p])) for n, p in enumerate(obj.instances)]
        constants = {"lightmapReconstruction": float(RECONSTRUCTIONS.index(self.reconstruction))}
        out = []
        for instance, part in placed:
            chart = self.charts.get((obj.key, instance))
            if chart is None:
                raise CompileError(Diagnostic.error(
                    f"--lightmaps {self.folder}: no lightmap for {obj.key}"
                    + (f" instance {instance}" if instance is not None else "")
                    + f" ('{obj.surface.name}'); bake the scene again"))
            textures = {name: TextureData("Texture2D", np.ascontiguousarray(chart[:, :, c]))
                        for c, name in enumerate(TEXTURES)}
            out.append((replace(part, geometry=mesh), textures, constants))
        return out
