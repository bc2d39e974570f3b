"""`shadergen bench vct`: voxel cone tracing's frame time, stage by stage, against its error.

One scene drawn once by the light pre-pass (G-buffer, depth, shadow map); for each voxel
resolution, cone count and mip mode a `VctPipeline` runs the whole GI frame (voxelize ->
inject -> mips -> trace + upsample) `--frames` times after a warm-up, the settings
interleaved frame by frame so drift on a shared machine hits all alike; each stage is
timed by wall clock with glFinish after it (llvmpipe's timer queries undercount), and by
the process's CPU time (`cpu_ms`, `trace_cpu_ms`: llvmpipe's threads run in it).  Each
anisotropic row also times the straightforward anisotropic kernel's mips side by side
after each frame (`mip_simple_ms`, against the frame's own `mip_ms`: `aniso_speedup`),
by wall clock and by the process's CPU time (`mip_cpu_ms`, `mip_simple_cpu_ms`,
`aniso_speedup_cpu`, and `inject_cpu_ms`: llvmpipe's threads are the process's, and CPU
time suffers less from a shared machine's other load).  Errors against the ray-traced
one-bounce truth (render/truth/indirect.py, cached) over covered pixels: `rel_rmse` =
RMSE / mean of the indirect light; `ao_rmse` against ray-traced AO within the VCT AO
distance; `bleed`: (red / blue) of the floor's indirect light beside the left wall over
the same beside the right wall (the colour bleeding of samples/scenes/bleed.toml; 1 =
none), the truth's in the notes.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.ssao import _size, _usage

COLUMNS = ["voxels", "cones", "mips", "resolution", "ms", "voxelize_ms", "inject_ms", "mip_ms",
           "trace_ms", "cpu_ms", "trace_cpu_ms", "mip_simple_ms", "aniso_speedup",
           "inject_cpu_ms", "mip_cpu_ms", "mip_simple_cpu_ms", "aniso_speedup_cpu",
           "rel_rmse", "bias", "ao_rmse", "bleed", "nonfinite"]
STAGE_KEYS = ("ms", "voxelize_ms", "inject_ms", "mip_ms", "trace_ms", "cpu_ms", "trace_cpu_ms",
              "inject_cpu_ms", "mip_cpu_ms")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from shadergen.render.vct.settings import VctSettings

    defaults = VctSettings()
    parser.add_argument("--scene", type=Path, default=Path("samples/scenes/bleed.toml"))
    parser.add_argument("--size", default="320x180", metavar="WxH")
    parser.add_argument("--voxels", default="32,64,128", metavar="N,N",
                        help="voxel resolutions (of 16, 32, 64, 128, 256)")
    parser.add_argument("--cones", default=str(defaults.cones), metavar="N,N",
                        help=f"cone counts (1..32; default {defaults.cones})")
    parser.add_argument("--mips", default="aniso,iso", metavar="M,M", help="aniso and/or iso")
    parser.add_argument("--resolution", default=str(defaults.resolution), metavar="R,R",
                        help=f"trace at 1/R of the frame (of 1..4; default {defaults.resolution})")
    parser.add_argument("--frames", type=int, default=3, help="timed frames per setting")
    parser.add_argument("--rays", type=int, default=256, help="truth rays per pixel")
    parser.add_argument("--cache-dir", type=Path, default=None,
                        help="truth cache (default ~/.cache/shadergen/truth/indirect)")
    parser.add_argument("--translator", choices=("shadergen", "spirv-cross"),
                        default="shadergen",
                        help="HLSL -> GLSL: shadergen translate, or glslang + SPIRV-Cross")


def _list(text: str, kind, what: str) -> list:
    try:
        return [kind(v) for v in text.split(",") if v]
    except ValueError:
        raise _usage(f"--{what} {text!r}: expected a comma-separated list") from None


def _settings(args: argparse.Namespace) -> list:
    from shadergen.render.vct.settings import VctSettings

    out = []
    for voxels in _list(args.voxels, int, "voxels"):
        for cones in _list(args.cones, int, "cones"):
            for mips in _list(args.mips, str, "mips"):
                for resolution in _list(args.resolution, int, "resolution"):
                    try:
                        out.append(VctSettings(voxels=voxels, cones=cones, mips=mips,
                                               resolution=resolution))
                    except ValueError as error:
                        raise _usage(str(error)) from None
    if not out or args.frames < 1 or args.rays < 1:
        raise _usage("nothing to measure (--voxels, --cones, --mips, --frames, --rays)")
    return out


def _scene(path: Path):
    import sys

    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.util.diagnostics import CompileError, Diagnostic, render_text

    try:
        if not path.is_file():
            raise CompileError(Diagnostic.error(f"no such file: '{path}'"))
        return load_render_scene(path)
    except CompileError as error:
        sys.stderr.write(render_text(error.diagnostics))
        raise SystemExit(1) from None


def bleed_ratio(image, frame) -> float | None:
    """(r / b beside the left wall) / (r / b beside the right wall) on the floor."""
    import numpy as np

    floor = frame.covered & (frame.normals[..., 1] > 0.9)
    if floor.sum() < 30:
        return None
    x = frame.positions[..., 0]
    low, high = np.percentile(x[floor], [15, 85])
    left, right = floor & (x <= low), floor & (x >= high)

    def ratio(mask):
        values = image[mask]
        return float(values[:, 0].mean() / max(values[:, 2].mean(), 1e-9))

    return ratio(left) / max(ratio(right), 1e-9)


def _mip_time(pipeline, kernel: str) -> tuple[float, float]:
    """(wall ms, process CPU ms) of the anisotropic mips alone with `kernel` (the base
    volume as injected)."""
    from dataclasses import replace

    saved = pipeline.settings
    pipeline.settings = replace(saved, aniso_kernel=kernel)
    keep: list = []
    try:
        pipeline.ctx.finish()
        start, cpu = time.perf_counter(), time.process_time()
        pipeline.aniso_mips(keep)
        pipeline.ctx.finish()
        return (time.perf_counter() - start) * 1e3, (time.process_time() - cpu) * 1e3
    finally:
        pipeline.settings = saved
        for made in reversed(keep):
            made.release()


def run(args: argparse.Namespace) -> BenchResult:
    import numpy as np

    from shadergen.bench.device import gl, host
    from shadergen.render.vct.measure import ao_truth, errors, indirect_truth, measured_frame
    from shadergen.render.vct.pipeline import VctPipeline
    from shadergen.render.vct.programs import SHADERGEN, SPIRV_CROSS

    size = _size(args.size)
    settings = _settings(args)
    translator = SHADERGEN if args.translator == "shadergen" else SPIRV_CROSS
    scene = _scene(args.scene)
    frame = measured_frame(scene, size)
    truth, cache_file, traced = indirect_truth(frame, scene, args.rays, args.cache_dir)
    pipelines = []
    variants = None
    for each in settings:
        pipelines.append(VctPipeline(scene, each, translator, variants))
        pipelines[-1].link_later_passes()
        variants = pipelines[-1].variants
    try:
        times = {id(p): {k: [] for k in STAGE_KEYS} for p in pipelines}
        simple = {id(p): [] for p in pipelines}
        results = {}
        for pipeline in pipelines:  # warm-up: translation, compilation, first upload
            pipeline.run(frame.buffers)
            if pipeline.settings.mips == "aniso":
                _mip_time(pipeline, "simple")
        for _ in range(args.frames):
            for pipeline in pipelines:
                result = pipeline.run(frame.buffers)
                results[id(pipeline)] = result
                for key in STAGE_KEYS:
                    times[id(pipeline)][key].append(result.times[key])
                if pipeline.settings.mips == "aniso":
                    simple[id(pipeline)].append(_mip_time(pipeline, "simple"))
        rows = []
        for pipeline in pipelines:
            s = pipeline.settings
            result = results[id(pipeline)]
            reference = ao_truth(frame, s.ao_distance, min(args.rays, 64), args.cache_dir)
            found = errors(result.indirect, result.ao, truth, reference, frame.covered)
            row = {"voxels": s.voxels, "cones": s.cones, "mips": s.mips,
                   "resolution": f"1/{s.resolution}",
                   **{k: statistics.median(v) for k, v in times[id(pipeline)].items()},
                   "rel_rmse": found["rel_rmse"], "bias": found["bias"],
                   "ao_rmse": found["ao_rmse"], "nonfinite": found["nonfinite"],
                   "bleed": bleed_ratio(result.indirect, frame)}
            if simple[id(pipeline)]:
                walls, cpus = zip(*simple[id(pipeline)], strict=True)
                row["mip_simple_ms"] = statistics.median(walls)
                row["aniso_speedup"] = row["mip_simple_ms"] / row["mip_ms"]
                row["mip_simple_cpu_ms"] = statistics.median(cpus)
                row["aniso_speedup_cpu"] = row["mip_simple_cpu_ms"] / row["mip_cpu_ms"]
            rows.append(row)
    finally:
        for pipeline in pipelines:
            pipeline.release()
    truth_bleed = bleed_ratio(np.nan_to_num(truth), frame)
    notes = [f"scene {args.scene} at {size[0]}x{size[1]} (trace at `resolution` of it); "
             f"{int(frame.covered.sum())} covered pixels; mean truth "
             f"{float(np.nanmean(truth)):.4f}; truth bleed "
             f"{'-' if truth_bleed is None else f'{truth_bleed:.3g}'}",
             f"truth: embree one-bounce indirect light, {args.rays} cosine-weighted rays per "
             f"pixel ({'traced now' if traced else 'cached'}: {cache_file})",
             f"HLSL -> GLSL: {translator}",
             f"ms: the whole GI frame = voxelize + inject + mip + trace (trace includes the "
             f"upsampling and read-back), wall clock with glFinish after each stage, median "
             f"of {args.frames}; cpu_ms, trace_cpu_ms: the process's CPU time (llvmpipe's "
             f"threads included) of the frame and of the trace; mip_simple_ms: the "
             "straightforward anisotropic kernel's mips timed after each frame, aniso_speedup "
             "its ratio to the frame's mip_ms (_cpu: by process CPU time); "
             f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"]
    return BenchResult("vct", COLUMNS, rows, {**host(), **gl()}, notes,
                       {"size": list(size), "scene": str(args.scene), "rays": args.rays,
                        "translator": translator, "truth_bleed": truth_bleed})


def plot(result: BenchResult, path: Path) -> None:
    """Left: the stage breakdown of each setting (stacked bars); right: time against error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    labels = [f"{r['voxels']}³ {r['mips']} {r['cones']}c {r['resolution']}" for r in rows]
    figure, (bars, scatter) = plt.subplots(1, 2, figsize=(12, 5))
    bottom = [0.0] * len(rows)
    for key, color in (("voxelize_ms", "tab:blue"), ("inject_ms", "tab:orange"),
                       ("mip_ms", "tab:green"), ("trace_ms", "tab:red")):
        values = [r[key] for r in rows]
        bars.bar(labels, values, bottom=bottom, color=color, label=key[:-3])
        bottom = [b + v for b, v in zip(bottom, values, strict=True)]
    bars.set_ylabel("wall ms per GI frame")
    bars.set_title("where the time goes")
    bars.tick_params(axis="x", rotation=45)
    bars.legend()
    for row, label in zip(rows, labels, strict=True):
        color = "tab:purple" if row["mips"] == "aniso" else "tab:gray"
        scatter.scatter(row["ms"], row["rel_rmse"], color=color, zorder=3)
        scatter.annotate(label, (row["ms"], row["rel_rmse"]), fontsize=7, xytext=(4, 3),
                         textcoords="offset points")
    scatter.set_xscale("log")
    scatter.set_xlabel(f"GI frame ms ({result.device.get('gl_renderer', '').split(' (')[0]})")
    scatter.set_ylabel("relative RMSE of indirect light against the one-bounce truth")
    scatter.set_title("time against error (purple: anisotropic mips)")
    scatter.grid(alpha=0.3)
    save_plot(figure, path, dpi=120)


BENCHMARK = Benchmark("vct", "voxel cone tracing: GI frame time by stage against error to "
                      "the one-bounce truth", add_arguments, run, plot)
