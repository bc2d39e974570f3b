"""`shadergen bench lightmap-image`: a lightmapped frame against Mitsuba 3, image space.

The scene (default samples/scenes/cornell.toml: Lambertian walls, a box, one shadowing
sun) is baked, drawn by the light pre-pass without indirect light (`--gi none`, its
ambient term zero) and with the lightmap for each SH reconstruction, and compared with
Mitsuba's all-bounce path tracing of the same triangles, materials, light and camera
(render/lightmap/image_check.py).  The reference is the mean of two renders with
different seeds (each half the samples), so its own noise is measured beside the
errors: half the RMS difference of the two, over the mean.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import gl, host

COLUMNS = ["gi", "reconstruction", "rel_rmse", "rel_bias", "pixels", "bake_s"]
DEFAULT_SCENE = Path(__file__).resolve().parents[2] / "samples" / "scenes" / "cornell.toml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE, metavar="FILE")
    parser.add_argument("--size", default="192x144", metavar="WxH")
    parser.add_argument("--resolution", type=int, default=64, metavar="R")
    parser.add_argument("--photons", type=int, default=1_000_000, metavar="N")
    parser.add_argument("--gather", type=int, default=256, metavar="M")
    parser.add_argument("--spp", type=int, default=1024,
                        help="Mitsuba samples per pixel, both seeds together (default 1024)")
    parser.add_argument("--max-depth", type=int, default=16)
    parser.add_argument("--cache-dir", type=Path, default=None, metavar="DIR",
                        help="Mitsuba image cache (default ~/.cache/shadergen/truth/"
                             "mitsuba-lightmap)")
    parser.add_argument("--refresh-reference", action="store_true")


def run(args: argparse.Namespace) -> BenchResult:
    import numpy as np

    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lightmap import store
    from shadergen.render.lightmap.bake import BakeSettings, bake
    from shadergen.render.lightmap.gpu import gpu_inputs
    from shadergen.render.lightmap.image_check import image_error, mitsuba_image
    from shadergen.render.lightmap.scene import bake_scene
    from shadergen.render.lightmap.sh import RECONSTRUCTIONS
    from shadergen.render.registry import RENDERERS

    width, height = (int(v) for v in args.size.lower().split("x"))
    scene = load_render_scene(args.scene)
    halves = [mitsuba_image(scene, (width, height), max(args.spp // 2, 1), args.max_depth, seed,
                            args.cache_dir, args.refresh_reference) for seed in (0, 1)]
    reference = (halves[0][0] + halves[1][0]) / 2
    rows = []
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-lightmap-image-") as work:
        started = time.perf_counter()
        bake_input, cover = gpu_inputs(scene, bake_scene(scene), args.resolution)
        settings = BakeSettings(resolution=args.resolution, photons=args.photons,
                                gather=args.gather, texels="gpu")
        result = bake(bake_input, settings, texels=cover)
        bake_s = time.perf_counter() - started
        store.write(result, Path(work), args.scene)
        lpp = RENDERERS.get("lpp")
        runs = [("none", None)] + [("lightmap", m) for m in RECONSTRUCTIONS]
        for gi, method in runs:
            options = {"gi": gi}
            if method is not None:
                options |= {"lightmaps": work, "sh_reconstruction": method}
            drawn = load_render_scene(args.scene)
            drawn.ambient = np.zeros(3)  # direct light alone: the ambient term is no light
            frame = lpp.create(drawn, (width, height), options=options).render()
            error = image_error(frame.color, reference, frame.targets["depth"] < 1.0)
            rows.append({"gi": gi, "reconstruction": method, **error,
                         "bake_s": bake_s if method else None})
        covered = frame.targets["depth"] < 1.0
    noise = float(np.sqrt(np.mean((halves[0][0] - halves[1][0])[covered] ** 2)) / 2
                  / reference[covered].mean())
    notes = [f"scene {args.scene.name} at {width}x{height}; bake {args.resolution}^2 per chart, "
             f"{args.photons} photons, {args.gather} gather rays (GPU texels), "
             f"{result.stats['texels']} texels",
             f"Mitsuba 3 path tracer, max_depth {args.max_depth}, {args.spp} spp over two "
             f"seeds ({'cached' if halves[0][1] and halves[1][1] else 'rendered'}); "
             f"its own noise (RMS standard error / mean) {noise:.4f}"]
    return BenchResult("lightmap-image", COLUMNS, rows, {**host(), **gl()}, notes,
                       {"size": [width, height], "reference_noise": noise})


def plot(result: BenchResult, path: Path) -> None:
    """Each frame's relative RMSE and bias against Mitsuba, the reference's own noise as a
    line: how much of the missing light each reconstruction brings back."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    names = ["direct light only" if r["gi"] == "none" else f"lightmap, {r['reconstruction']}"
             for r in rows]
    figure, (error, bias) = plt.subplots(1, 2, figsize=(10, 0.45 * len(rows) + 1.8),
                                         sharey=True)
    bars = error.barh(names, [r["rel_rmse"] for r in rows], color="C0")
    error.bar_label(bars, [f"{r['rel_rmse']:.3f}" for r in rows], fontsize=8, padding=3)
    noise = result.extra.get("reference_noise")
    if noise is not None:
        error.axvline(noise, color="grey", linestyle="--", linewidth=0.8,
                      label=f"Mitsuba's own noise {noise:.4f}")
        error.legend(fontsize=7, loc="lower right")
    error.invert_yaxis()
    error.set_xlabel("relative RMSE against Mitsuba 3 (covered pixels)")
    bias.barh(names, [r["rel_bias"] for r in rows], color="C1")
    bias.axvline(0.0, color="k", linewidth=0.8)
    bias.set_xlabel("relative bias (mean error / mean)")
    width, height = result.extra.get("size", ("?", "?"))
    figure.suptitle(f"Lightmapped frame against path tracing ({width}x{height})")
    save_plot(figure, path, dpi=110)


BENCHMARK = Benchmark("lightmap-image", "a lightmapped light pre-pass frame against Mitsuba 3 "
                      "path tracing (image space)", add_arguments, run, plot)
