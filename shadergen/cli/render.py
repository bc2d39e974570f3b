"""`shadergen render`: draw a scene with a reference renderer."""

from __future__ import annotations

import argparse
import contextlib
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
    rendering.add_argument("-o", "--output", required=True, metavar="FILE",
                           help="out.png: tone-mapped 8-bit; out.exr or out.npy: the AOV's "
                                "linear float32 data (see the README)")
    rendering.add_argument("--size", default="256x192", metavar="WxH")
    rendering.add_argument("--aov", default="color",
                           choices=("color", "normal", "depth", "light", "albedo"))
    rendering.add_argument("--check-finite", action="store_true",
                           help="scan every target of the frame for NaN and Inf: on any, "
                                "name the target, its pass and the first pixel, write "
                                "nothing and exit 1")
    rendering.add_argument("-q", "--quiet", action="store_true", help="no progress display")
    rendering.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
    rendering.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import re

    import numpy as np

    from shadergen.render.core.image_io import exr_missing, image_format
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lpp.renderer import Renderer

    size = re.fullmatch(r"(\d+)x(\d+)", args.size)
    if size is None or not (8 <= int(size[1]) <= 4096 and 8 <= int(size[2]) <= 4096):
        sys.stderr.write(f"shadergen: error: --size {args.size!r}: expected WxH, 8 to 4096\n")
        return EXIT_USAGE
    output = Path(args.output)
    try:
        suffix = image_format(output)
    except ValueError as error:
        sys.stderr.write(f"shadergen: error: -o {error}\n")
        return EXIT_USAGE
    if suffix == ".exr" and exr_missing():
        sys.stderr.write(f"shadergen: error: {exr_missing()}\n")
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
        # with --check-finite the scan below names what overflowed: no numpy warnings
        with np.errstate(all="ignore") if args.check_finite else contextlib.nullcontext():
            frame = renderer.render() if args.renderer == "lpp" else renderer.render_forward()
    except CompileError as error:
        if show:
            sys.stderr.write("\r\033[K")
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if show:
        sys.stderr.write("\r\033[K")
    if args.check_finite:
        from shadergen.render.core.finite import non_finite
        from shadergen.util.diagnostics import Diagnostic

        findings = non_finite(frame, args.renderer)
        if findings:
            report([Diagnostic.error(f"--check-finite: {f.message()}") for f in findings],
                   args.diagnostics_format)
            return EXIT_INPUT
    _write(output, suffix, frame, args.aov, renderer.camera.proj, args.renderer)
    return EXIT_OK


def _write(path: Path, suffix: str, frame, aov: str, proj, renderer: str) -> None:
    """The AOV as a tone-mapped PNG, or its linear float data as EXR / NPY."""
    from shadergen.render.core.aov_data import AOV_DATA, aov_data
    from shadergen.render.core.image_io import write_float, write_png

    if suffix == ".png":
        write_png(path, frame.image(aov))
        return
    write_float(path, aov_data(frame, aov, proj), AOV_DATA[aov].channels,
                {"shadergen:aov": aov, "shadergen:renderer": renderer})
