"""`shadergen render RENDERER`: draw a scene with a reference renderer.

The renderers, their aliases, AOV choices and own options all come from the renderer
registry (shadergen/render/registry.py), which loads no renderer to list them.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    EXIT_USAGE,
    ArgumentParser,
    missing_file,
    report,
)
from shadergen.util.diagnostics import CompileError


def add_parser(commands: argparse._SubParsersAction) -> None:
    from shadergen.render.registry import RENDERERS

    rendering = commands.add_parser("render", help="render a scene with a reference renderer")
    renderers = rendering.add_subparsers(dest="renderer", metavar="RENDERER",
                                         parser_class=ArgumentParser)
    renderers.required = True
    for info in RENDERERS.all():
        one = renderers.add_parser(info.name, aliases=list(info.aliases), help=info.summary)
        one.add_argument("--scene", required=True, metavar="FILE")
        one.add_argument("-o", "--output", required=True, metavar="FILE",
                         help="out.png: tone-mapped 8-bit; out.exr or out.npy: the AOV's "
                              "linear float32 data (see the README)")
        one.add_argument("--size", default="256x192", metavar="WxH")
        one.add_argument("--aov", default="color", choices=info.aovs)
        for option in info.options:
            one.add_argument(f"--{option.name}", dest=f"option_{option.key}", type=option.type,
                             default=option.default, metavar=option.key.upper(),
                             help=option.help)
        one.add_argument("--check-finite", action="store_true",
                         help="scan every target of the frame for NaN and Inf: on any, name "
                              "the target, its pass and the first pixel, write nothing and "
                              "exit 1")
        one.add_argument("-q", "--quiet", action="store_true", help="no progress display")
        one.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
        one.set_defaults(run=run, renderer_info=info)


def run(args: argparse.Namespace) -> int:
    import re

    import numpy as np

    from shadergen.render.core.image_io import exr_missing, image_format
    from shadergen.render.core.scene_file import load_render_scene

    info = args.renderer_info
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
    show = not args.quiet and sys.stderr.isatty()

    def progress(message: str) -> None:
        if show:
            sys.stderr.write(f"\r\033[K{args.renderer}: {message}")
            sys.stderr.flush()

    try:
        scene = load_render_scene(Path(args.scene))
        options = {o.key: getattr(args, f"option_{o.key}") for o in info.options}
        renderer = info.create(scene, (int(size[1]), int(size[2])), progress, options)
        # with --check-finite the scan below names what overflowed: no numpy warnings
        with np.errstate(all="ignore") if args.check_finite else contextlib.nullcontext():
            frame = renderer.render()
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

        findings = non_finite(frame, info.name)
        if findings:
            report([Diagnostic.error(f"--check-finite: {f.message()}") for f in findings],
                   args.diagnostics_format)
            return EXIT_INPUT
    _write(output, suffix, frame, args.aov, renderer.camera.proj, info.name)
    return EXIT_OK


def _write(path: Path, suffix: str, frame, aov: str, proj, renderer: str) -> None:
    """The AOV as a tone-mapped PNG, or its linear float data as EXR / NPY."""
    from shadergen.render.core.aov_data import aov_data, aov_layout
    from shadergen.render.core.image_io import write_float, write_png

    if suffix == ".png":
        write_png(path, frame.image(aov))
        return
    write_float(path, aov_data(frame, aov, proj), aov_layout(frame, aov).channels,
                {"shadergen:aov": aov, "shadergen:renderer": renderer})
