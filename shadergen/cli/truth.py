"""`shadergen truth ao`: (re)generate the ray-traced AO ground truth of a scene.

The truth the SSAO benchmark compares against, at the G-buffer pixels of the scene
drawn at `--size`; cached by content hash (render/truth/ao.py), so this one command
regenerates it (`--force`) or just reports where the cached copy is.
"""

from __future__ import annotations

import argparse
import re
import sys
from dataclasses import replace
from pathlib import Path

from shadergen.cli.common import EXIT_INPUT, EXIT_OK, EXIT_USAGE, missing_file, report
from shadergen.util.diagnostics import CompileError


def add_parser(commands: argparse._SubParsersAction) -> None:
    truth = commands.add_parser("truth", help="ground truths traced with embree")
    kinds = truth.add_subparsers(dest="kind", metavar="KIND", required=True)
    ao = kinds.add_parser("ao", help="ray-traced ambient occlusion at a scene's G-buffer")
    ao.add_argument("--scene", required=True, metavar="FILE")
    ao.add_argument("--size", default="320x180", metavar="WxH")
    ao.add_argument("--rays", type=int, default=256, help="cosine-weighted rays per pixel")
    ao.add_argument("--radius", type=float, default=None,
                    help="AO radius (default: the scene's [ao] radius)")
    ao.add_argument("--cache-dir", type=Path, default=None, metavar="DIR")
    ao.add_argument("--force", action="store_true", help="trace again even if cached")
    ao.add_argument("-o", "--output", type=Path, default=None, metavar="PNG",
                    help="also write the truth as a grey image")
    ao.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
    ao.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    size = re.fullmatch(r"(\d+)x(\d+)", args.size)
    if size is None or args.rays < 1:
        sys.stderr.write("shadergen: error: expected --size WxH and --rays >= 1\n")
        return EXIT_USAGE
    missing = missing_file(args.scene)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.ssao.measure import scene_buffers, truth
    from shadergen.render.ssao.settings import load_ao_settings

    try:
        parameters = load_ao_settings(Path(args.scene)).parameters
        scene = load_render_scene(Path(args.scene))
        buffers = scene_buffers(scene, (int(size[1]), int(size[2])))
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if args.radius is not None:
        parameters = replace(parameters, radius=args.radius)
    image, path, traced = truth(buffers, parameters, args.rays, cache_dir=args.cache_dir,
                                force=args.force)
    if args.output is not None:
        _write_png(args.output, image)
    covered = buffers.covered
    sys.stdout.write(f"{'traced' if traced else 'cached'}: {path}\n"
                     f"{int(covered.sum())} pixels, {args.rays} rays each, radius "
                     f"{parameters.radius}: mean visibility {image[covered].mean():.4f}\n")
    return EXIT_OK


def _write_png(path: Path, image) -> None:
    import os

    import numpy as np
    from PIL import Image

    grey = (np.clip(np.nan_to_num(image, nan=1.0), 0, 1) * 255 + 0.5).astype(np.uint8)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp.png")
    Image.fromarray(grey).save(temporary)
    os.replace(temporary, path)
