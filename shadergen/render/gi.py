"""Global illumination at run time, chosen with `render lpp|forward --gi METHOD`.

Light on purpose (the registry lists these options without loading a renderer).  A
method is an object the renderer asks, per drawn object, how to draw it (`parts`) and
which passes replace the renderer's own (`substitutes`); it replaces the scene's
constant ambient term.  `lightmap` (render/lightmap/runtime.py): the L1 SH lightmaps
of `shadergen bake lightmap`, from `--lightmaps DIR`, reconstructed per pixel with
`--sh-reconstruction`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from shadergen.render.registry import RendererOption

METHODS = ("none", "lightmap")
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
                   "indirect light: none (the scene's ambient term) or lightmap (baked L1 SH "
                   "lightmaps from --lightmaps DIR, replacing the ambient term)"),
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
    if method == "none":
        return None
    from shadergen.render.lightmap.runtime import Lightmaps
    from shadergen.util.diagnostics import CompileError, Diagnostic

    folder = options.get("lightmaps")
    if not folder:
        raise CompileError(Diagnostic.error(
            "--gi lightmap needs --lightmaps DIR (a folder written by `shadergen bake "
            "lightmap --scene S -o DIR`)"))
    return Lightmaps.load(Path(folder), scene, options.get("sh_reconstruction") or "geomerics")
