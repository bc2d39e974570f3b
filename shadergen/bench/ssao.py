"""`shadergen bench ssao`: each AO method's GPU time against its error to ray-traced AO.

One scene drawn once (the light pre-pass's G-buffer); every method's chain runs on
it, timed with GL timer queries (median of `--frames` warm frames, the methods
interleaved frame by frame so drift on a shared machine hits all alike) and
compared with the embree truth at the same pixels (cached; see render/truth/ao.py).
`rmse_vs_exact` is the distance to the article's exact recipe -- its own judgement
("quadratic looks like exact, linear darker") in numbers.
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import sys
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot

COLUMNS = ["variant", "ms", "ms_min", "wall_ms", "wall_min", "cpu_ms", "rmse", "bias",
           "rmse_power_fit", "exponent", "nonfinite", "rmse_vs_exact", "samples", "resolution",
           "blur"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, default=Path("samples/scenes/contact.toml"))
    parser.add_argument("--size", default="320x180", metavar="WxH")
    parser.add_argument("--methods", default="", metavar="A,B",
                        help="comma-separated method names (default: all)")
    parser.add_argument("--rays", type=int, default=256, help="truth rays per pixel")
    parser.add_argument("--frames", type=int, default=9, help="timed frames per method")
    parser.add_argument("--radius", type=float, default=None,
                        help="AO radius (default: the scene's [ao] radius)")
    parser.add_argument("--cache-dir", type=Path, default=None,
                        help="truth cache (default ~/.cache/shadergen/truth/ao)")
    parser.add_argument("--translator", choices=("shadergen", "spirv-cross"),
                        default="shadergen",
                        help="HLSL -> GLSL: shadergen translate, or glslang + SPIRV-Cross")


def _usage(message: str) -> SystemExit:
    """Bad options: the message on stderr and exit code 2, as argparse does."""
    sys.stderr.write(f"shadergen: error: {message}\n")
    return SystemExit(2)


def _size(text: str) -> tuple[int, int]:
    found = re.fullmatch(r"(\d+)x(\d+)", text)
    if found is None or not all(8 <= int(v) <= 4096 for v in found.groups()):
        raise _usage(f"--size {text!r}: expected WxH, 8 to 4096")
    return int(found[1]), int(found[2])


def _scene(path: Path):
    """The scene and its [ao] settings; a bad file is its diagnostics and exit code 1."""
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.ssao.settings import load_ao_settings
    from shadergen.util.diagnostics import CompileError, Diagnostic, render_text

    try:
        if not path.is_file():
            raise CompileError(Diagnostic.error(f"no such file: '{path}'"))
        return load_render_scene(path), load_ao_settings(path)
    except CompileError as error:
        sys.stderr.write(render_text(error.diagnostics))
        raise SystemExit(1) from None


def run(args: argparse.Namespace) -> BenchResult:
    from dataclasses import replace

    import numpy as np  # here, not at the top: listing the benchmarks must not need numpy

    from shadergen.bench.device import gl, host
    from shadergen.render.ssao.chain import AoChain
    from shadergen.render.ssao.measure import errors, scene_buffers, truth
    from shadergen.render.ssao.methods import METHODS
    from shadergen.render.ssao.programs import SHADERGEN, SPIRV_CROSS

    size = _size(args.size)
    translator = SHADERGEN if args.translator == "shadergen" else SPIRV_CROSS
    names = [n for n in args.methods.split(",") if n] or list(METHODS)
    unknown = [n for n in names if n not in METHODS]
    if unknown:
        raise _usage(f"unknown AO method '{unknown[0]}'; known: {', '.join(METHODS)}")
    if args.rays < 1 or args.frames < 1:
        raise _usage("--rays and --frames must be at least 1")
    if "exact" not in names:
        names.insert(0, "exact")
    scene, settings = _scene(args.scene)
    parameters = settings.parameters
    if args.radius is not None:
        parameters = replace(parameters, radius=args.radius)
    buffers = scene_buffers(scene, size)
    reference, cache_file, traced = truth(buffers, parameters, args.rays,
                                          cache_dir=args.cache_dir)
    chains = {n: AoChain(METHODS[n], parameters, buffers.chain, translator) for n in names}
    try:
        times: dict[str, list[float]] = {n: [] for n in names}
        walls: dict[str, list[tuple[float, float]]] = {n: [] for n in names}
        for chain in chains.values():
            chain.timed(frames=1, warmup=2)
        for _ in range(args.frames):
            for name, chain in chains.items():
                times[name] += chain.timed(frames=1, warmup=0)
                walls[name] += chain.wall(frames=1)
        outputs, passes = {}, {}
        for name, chain in chains.items():
            passes[name] = chain.profile(frames=5)
            chain.run()
            outputs[name] = chain.result()
    finally:
        for chain in chains.values():
            chain.release()
    rows = []
    for name in names:
        method = METHODS[name]
        found = errors(outputs[name], reference, buffers.covered)
        versus = errors(outputs[name], outputs["exact"], buffers.covered)["rmse"]
        rows.append({"variant": name, "ms": statistics.median(times[name]),
                     "ms_min": min(times[name]),
                     "wall_ms": statistics.median(w for w, _ in walls[name]),
                     "wall_min": min(w for w, _ in walls[name]),
                     "cpu_ms": statistics.median(c for _, c in walls[name]),
                     **found,
                     "rmse_vs_exact": versus, "samples": method.samples(),
                     "resolution": f"1/{method.scale}" if method.scale > 1 else "full",
                     "blur": method.blur, "passes": passes[name]})
    notes = [f"scene {args.scene} at {size[0]}x{size[1]}, AO radius {parameters.radius}; "
             f"{int(buffers.covered.sum())} covered pixels",
             f"truth: embree, {args.rays} cosine-weighted rays per pixel "
             f"({'traced now' if traced else 'cached'}: {cache_file})",
             f"HLSL -> GLSL: {translator}",
             f"ms: GPU time of the whole chain (GL timer queries), median of {args.frames} "
             "(ms_min: the fastest, what contention least disturbs); wall_ms / wall_min: "
             "median / fastest wall time of the chain drawn and finished (llvmpipe stamps a "
             "timer query's end before its last draws are shaded, so ms undercounts there); "
             "cpu_ms: median CPU time of this process over the same frames (llvmpipe's "
             "threads run in it: the chain's work, which a shared machine's other load does "
             "not stretch; on free cores the wall time is about cpu_ms / threads); "
             f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores, "
             f"LP_NUM_THREADS {os.environ.get('LP_NUM_THREADS', 'unset (one per core)')}",
             "per pass, each drawn alone and finished (median of 5; JSON rows' `passes`), "
             "CPU ms / wall ms:",
             *(f"  {name}: " + ", ".join(f"{p['pass']} {p['cpu_ms']:.1f} / {p['wall_ms']:.1f}"
                                         for p in passes[name]) for name in names)]
    return BenchResult("ssao", COLUMNS, rows, {**host(), **gl()}, notes,
                       {"size": list(size), "scene": str(args.scene),
                        "radius": parameters.radius, "rays": args.rays,
                        "translator": translator,
                        "mean_truth": float(np.nanmean(reference))})


def plot(result: BenchResult, path: Path) -> None:
    """Time against RMSE, one point per variant, the Pareto front drawn through.

    Time is the chain's CPU time (`cpu_ms`, what the shared machine's load disturbs
    least; the wall time on free cores is about it over the rasteriser's threads),
    falling back to the timer-query `ms` for results written before it existed.
    """
    import matplotlib
    import matplotlib.ticker

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    key = "cpu_ms" if all(r.get("cpu_ms") is not None for r in result.rows) else "ms"
    rows = sorted(result.rows, key=lambda r: (r[key], r["rmse"]))
    front, best = [], float("inf")
    for row in rows:
        if row["rmse"] < best:
            front.append(row)
            best = row["rmse"]
    figure, axes = plt.subplots(figsize=(8, 5))
    for row in rows:
        article = row["variant"] in ("exact", "linear", "quadratic")
        color = "tab:red" if article else "tab:blue"
        axes.scatter(row[key], row["rmse"], color=color, zorder=3)
        axes.annotate(row["variant"], (row[key], row["rmse"]), fontsize=7,
                      xytext=(4, 3), textcoords="offset points")
    axes.plot([r[key] for r in front], [r["rmse"] for r in front], "--", color="grey",
              label="Pareto front", zorder=2)
    size = "x".join(str(v) for v in result.extra.get("size", []))
    axes.set_xscale("log")
    axes.xaxis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    axes.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    axes.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    what = "CPU ms of the chain, median" if key == "cpu_ms" else "GPU ms, median"
    axes.set_xlabel(f"{what} at {size} "
                    f"({result.device.get('gl_renderer', '').split(' (')[0]})")
    axes.set_ylabel("RMSE against ray-traced AO")
    axes.set_title("SSAO: time against error (red: the article's recipe)")
    axes.grid(alpha=0.3)
    axes.legend()
    save_plot(figure, path, dpi=120)


BENCHMARK = Benchmark("ssao", "SSAO methods: GPU time against error to ray-traced AO",
                      add_arguments, run, plot)
