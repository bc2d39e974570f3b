"""`shadergen bake lightmap`: photon-mapped indirect light baked into L1 SH lightmaps."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from shadergen.cli.common import EXIT_INPUT, EXIT_OK, EXIT_USAGE, missing_file, report
from shadergen.util.diagnostics import CompileError


def add_parser(commands: argparse._SubParsersAction) -> None:
    baking = commands.add_parser("bake", help="bake precomputed lighting")
    what = baking.add_subparsers(dest="what", metavar="WHAT")
    what.required = True
    lightmap = what.add_parser("lightmap", help="photon-mapped indirect light into L1 SH "
                               "lightmaps (3 fp16 textures per object instance + index.json)")
    lightmap.add_argument("--scene", required=True, metavar="FILE")
    lightmap.add_argument("-o", "--output", required=True, metavar="DIR")
    lightmap.add_argument("--resolution", type=int, default=128, metavar="R",
                          help="texels per side of each lightmap (default 128)")
    lightmap.add_argument("--photons", type=int, default=1_000_000, metavar="N",
                          help="photons emitted, all lights together (default 1000000)")
    lightmap.add_argument("--gather", type=int, default=256, metavar="M",
                          help="final gather rays per texel (default 256)")
    lightmap.add_argument("--nearest", type=int, default=64, metavar="K",
                          help="photons per density estimate (default 64)")
    lightmap.add_argument("--sampling", choices=("uniform", "cosine"), default="uniform",
                          help="gather ray directions (default uniform: see README)")
    lightmap.add_argument("--texels", choices=("gpu", "cpu"), default="gpu",
                          help="who rasterizes the texels: gpu (default: the generated "
                          "'lightmap' pass, the surfaces' own sufFunc) or cpu (raster.py)")
    lightmap.add_argument("--seed", type=int, default=1)
    lightmap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                          help="worker processes (default: the CPUs)")
    lightmap.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    lightmap.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
    lightmap.set_defaults(run=run)


def _check(args: argparse.Namespace) -> str | None:
    limits = (("--resolution", args.resolution, 4, 4096), ("--photons", args.photons, 1, 10**9),
              ("--gather", args.gather, 1, 65536), ("--nearest", args.nearest, 2, 4096),
              ("-j", args.jobs, 1, 1024))
    for name, value, low, high in limits:
        if not low <= value <= high:
            return f"{name} {value}: expected {low} to {high}"
    return None


def run(args: argparse.Namespace) -> int:
    problem = _check(args)
    if problem:
        sys.stderr.write(f"shadergen: error: {problem}\n")
        return EXIT_USAGE
    missing = missing_file(args.scene)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lightmap import store
    from shadergen.render.lightmap.bake import BakeSettings, bake, process_executor
    from shadergen.render.lightmap.scene import bake_scene

    try:
        render_scene = load_render_scene(Path(args.scene))
        scene = bake_scene(render_scene)
        texels, texels_s = None, None
        if args.texels == "gpu":
            from shadergen.render.lightmap.gpu import gpu_inputs

            started = time.perf_counter()
            scene, texels = gpu_inputs(render_scene, scene, args.resolution)
            texels_s = time.perf_counter() - started
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except ValueError as error:
        sys.stderr.write(f"{args.scene}: error: {error}\n")
        return EXIT_INPUT
    settings = BakeSettings(resolution=args.resolution, photons=args.photons, gather=args.gather,
                            nearest=args.nearest, sampling=args.sampling, seed=args.seed,
                            texels=args.texels)
    bar = ProgressBar(enabled=not args.quiet and sys.stderr.isatty())
    with process_executor(args.jobs) as executor:
        result = bake(scene, settings, executor, bar.update, texels=texels)
    bar.close()
    if texels_s is not None:  # the `lightmap` pass's draws (GL), before the bake's phases
        result.stats["gpu_texels_s"] = texels_s
    index = store.write(result, Path(args.output), Path(args.scene))
    stats = result.stats
    sys.stderr.write(
        f"shadergen: baked {len(scene.charts)} lightmaps ({stats['texels']} texels, "
        f"{stats['photons_stored']} photon records, {settings.gather} gather rays) in "
        f"{stats['bake_s']:.2f} s; {stats['nonfinite_samples']} non-finite samples, "
        f"{stats['clamped_texels']} clamped texels -> {index}\n")
    return EXIT_OK


class ProgressBar:
    """A one-line bar on stderr: phase, tasks done, a 30-character gauge."""

    PHASES = ("raster", "photons", "density", "gather")

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled

    def update(self, phase: str, done: int, total: int) -> None:
        if not self.enabled:
            return
        step = self.PHASES.index(phase) if phase in self.PHASES else 0
        fraction = (step + done / max(total, 1)) / len(self.PHASES)
        filled = int(round(30 * fraction))
        sys.stderr.write(f"\r\033[Kbake [{'#' * filled}{'.' * (30 - filled)}] "
                         f"{100 * fraction:3.0f}% {phase} {done}/{total}")
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
