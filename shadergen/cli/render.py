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
                           choices=("color", "normal", "depth", "light", "albedo"))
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
    if args.renderer == "forward" and args.aov != "color":
        sys.stderr.write("shadergen: error: the forward renderer has only the color AOV\n")
        return EXIT_USAGE
    show = not args.quiet and sys.stderr.isatty()

    def progress(message: str) -> None:
        if show:
            sys.stderr.write(f"\r\033[K{args.renderer}: {message}")
            sys.stderr.flush()

    try:
        scene = load_render_scene(Path(args.scene))
        renderer = Renderer(scene, (int(size[1]), int(size[2])), progress)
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
