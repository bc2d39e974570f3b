"""Global illumination at run time, chosen with `render lpp|forward --gi METHOD`.

Light on purpose (the registry lists these options without loading a renderer).  A
method is an object the renderer asks, per drawn object, how to draw it (`parts`) and
which passes replace the renderer's own (`substitutes`); it replaces the scene's
constant ambient term.  `lightmap` (render/lightmap/runtime.py): the L1 SH lightmaps
of `shadergen bake lightmap`, from `--lightmaps DIR`, reconstructed per pixel with
`--sh-reconstruction`.  `vct` (render/vct): voxel cone tracing, which the light
pre-pass renderer runs itself between its passes (with `--voxels N`), so it asks
nothing of the draws here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from shadergen.render.registry import RendererOption

METHODS = ("none", "lightmap", "vct")
RECONSTRUCTIONS = ("linear", "geomerics", "zh3")  # render/lightmap/sh.py's, by name


def _choice(choices: tuple[str, ...]):
    def parse(text: str) -> str:
        if text not in choices:
            raise ValueError(text)
        return text
    parse.__name__ = "one of " + ", ".join(choices)
    return parse


GI_OPTIONS = (
    RendererOption("gi", _choice(METHODS), "none",
                   "indirect light: none (the scene's ambient term), lightmap (baked L1 SH "
                   "lightmaps from --lightmaps DIR, replacing the ambient term) or vct (voxel "
                   "cone tracing into the light buffer; lpp only)"),
    RendererOption("lightmaps", str, None,
                   "the folder `shadergen bake lightmap -o DIR` wrote (with --gi lightmap)"),
    RendererOption("sh-reconstruction", _choice(RECONSTRUCTIONS), "geomerics",
                   "irradiance from the L1 SH: linear, geomerics (default) or zh3"),
)


class IndirectLight(Protocol):
    substitutes: dict[str, str]   # the renderer's pass -> the pass that draws it instead
    dark: dict[str, Any]          # extra textures that turn the method's light off

    def parts(self, obj: Any) -> list[tuple[Any, dict[str, Any], dict[str, Any]]]:
        """(object to draw, extra textures, extra constants) for each draw of `obj`."""


def indirect_light(scene: Any, options: dict[str, Any]) -> IndirectLight | None:
    """The method the options ask for (None: the scene's ambient term); input errors raise
    CompileError."""
    method = options.get("gi") or "none"
    if method == "none" or (method == "vct" and "voxels" in options):
        return None  # vct: the light pre-pass renderer (the one with --voxels) runs it
    if method == "vct":
        from shadergen.util.diagnostics import CompileError, Diagnostic

        raise CompileError(Diagnostic.error(
            "--gi vct needs the light pre-pass renderer: `shadergen render lpp`"))
    from shadergen.render.lightmap.runtime import Lightmaps
    from shadergen.util.diagnostics import CompileError, Diagnostic

    folder = options.get("lightmaps")
    if not folder:
        raise CompileError(Diagnostic.error(
            "--gi lightmap needs --lightmaps DIR (a folder written by `shadergen bake "
            "lightmap --scene S -o DIR`)"))
    return Lightmaps.load(Path(folder), scene, options.get("sh_reconstruction") or "geomerics")
