"""`shadergen render`: draw a scene with a reference renderer."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    EXIT_USAGE,
    missing_file,
    report,
)
from shadergen.util.diagnostics import CompileError


def add_parser(commands: argparse._SubParsersAction) -> None:
    rendering = commands.add_parser("render", help="render a scene with a reference renderer")
    rendering.add_argument("renderer", choices=("lpp", "forward"),
                           help="lpp: the light pre-pass; forward: the forward pass only")
    rendering.add_argument("--scene", required=True, metavar="FILE")
    rendering.add_argument("-o", "--output", required=True, metavar="PNG")
    rendering.add_argument("--size", default="256x192", metavar="WxH")
    rendering.add_argument("--aov", default="color",
                           choices=("color", "normal", "depth", "light", "albedo", "ao"))
    rendering.add_argument("--ao", metavar="METHOD", default=None,
                           help="ambient occlusion on the ambient term (render/ssao methods: "
                                "exact, linear, quadratic, gtao, ...; 'none' turns the "
                                "scene's [ao] off); default: the scene's [ao] method")
    rendering.add_argument("-q", "--quiet", action="store_true", help="no progress display")
    rendering.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
    rendering.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import re

    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lpp.renderer import Renderer

    size = re.fullmatch(r"(\d+)x(\d+)", args.size)
    if size is None or not (8 <= int(size[1]) <= 4096 and 8 <= int(size[2]) <= 4096):
        sys.stderr.write(f"shadergen: error: --size {args.size!r}: expected WxH, 8 to 4096\n")
        return EXIT_USAGE
    missing = missing_file(args.scene)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    if args.renderer == "forward" and args.aov not in ("color", "ao"):
        sys.stderr.write("shadergen: error: the forward renderer has only the color and ao "
                         "AOVs\n")
        return EXIT_USAGE
    from shadergen.render.ssao.methods import METHODS

    if args.ao not in (None, "none", *METHODS):
        sys.stderr.write(f"shadergen: error: --ao {args.ao!r}: known methods: none, "
                         f"{', '.join(METHODS)}\n")
        return EXIT_USAGE
    show = not args.quiet and sys.stderr.isatty()

    def progress(message: str) -> None:
        if show:
            sys.stderr.write(f"\r\033[K{args.renderer}: {message}")
            sys.stderr.flush()

    try:
        scene = load_render_scene(Path(args.scene))
        occlusion = _occlusion(Path(args.scene), args.ao)
        if args.aov == "ao" and occlusion is None:
            sys.stderr.write("shadergen: error: --aov ao needs an AO method (--ao METHOD or "
                             "the scene's [ao] method)\n")
            return EXIT_USAGE
        renderer = Renderer(scene, (int(size[1]), int(size[2])), progress, occlusion)
        frame = renderer.render() if args.renderer == "lpp" else renderer.render_forward()
    except CompileError as error:
        if show:
            sys.stderr.write("\r\033[K")
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if show:
        sys.stderr.write("\r\033[K")
    from PIL import Image

    path = Path(args.output)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp.png")
    Image.fromarray(frame.image(args.aov)).save(temporary)
    os.replace(temporary, path)
    return EXIT_OK


def _occlusion(scene_path: Path, name: str | None):
    """The AO function the renderer multiplies its ambient term by, or None."""
    from shadergen.render.ssao.apply import occlusion_for
    from shadergen.render.ssao.methods import METHODS
    from shadergen.render.ssao.settings import load_ao_settings

    settings = load_ao_settings(scene_path)
    if name == "none":
        return None
    method = METHODS[name] if name else settings.method
    return None if method is None else occlusion_for(method, settings.parameters)
