"""`shadergen bench vct-mips`: VCT injection and anisotropic mip-maps, the optimised
(sparse) kernels against the straightforward mip kernel, on the scene's volume and on a
fully occupied one.

The optimised injection and mips work on lists of non-empty blocks (render/vct/
blocks.py), so their speed depends on how much of the volume is occupied: the `scene`
rows are the scene voxelized (its walls: a few per cent of the voxels), the `full` rows
the worst case, every voxel occupied (random albedo, normal and emission).  For each
voxel resolution and volume, `--frames` frames after a warm-up, interleaved: inject,
the optimised mips (as a frame runs them: the previous generation's lists checked, the
levels' lists made), the straightforward mips; medians of wall ms (glFinish after each)
and of the process's CPU ms (llvmpipe's threads are the process's: less disturbed by a
shared machine's other load).  `speedup`: straightforward / optimised mips.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.vct import _list, _scene

COLUMNS = ["voxels", "volume", "occupied", "blocks", "inject_ms", "inject_cpu_ms", "mip_ms",
           "mip_cpu_ms", "mip_simple_ms", "mip_simple_cpu_ms", "speedup", "speedup_cpu"]
VOLUMES = ("scene", "full")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, default=Path("samples/scenes/bleed.toml"))
    parser.add_argument("--voxels", default="64,128", metavar="N,N",
                        help="voxel resolutions (of 16, 32, 64, 128, 256)")
    parser.add_argument("--volumes", default="scene,full", metavar="V,V",
                        help="scene (the scene voxelized) and/or full (every voxel occupied)")
    parser.add_argument("--frames", type=int, default=3, help="timed frames per setting")


def _timed(ctx, work) -> tuple[float, float]:
    """(wall ms, process CPU ms) of `work()`, finished."""
    ctx.finish()
    wall, cpu = time.perf_counter(), time.process_time()
    work()
    ctx.finish()
    return (time.perf_counter() - wall) * 1e3, (time.process_time() - cpu) * 1e3


def _fill(pipeline, volume: str, frame) -> None:
    """The voxelize output of this frame: the scene's, or every voxel occupied."""
    import numpy as np

    from shadergen.render.vct.voxelize import voxelize

    if volume == "scene":
        voxelize(pipeline.scene, pipeline.variants, pipeline.grid,
                 pipeline.settings.emission_scale, pipeline.voxels)
        return
    n = pipeline.settings.voxels
    words = np.random.default_rng(n).integers(0, 1 << 24, (3 * n, n, n), dtype=np.uint32)
    pipeline.voxels.write((words | np.uint32(1 << 24)).tobytes())  # one fragment each


def _measure(pipeline, volume: str, frame, frames: int) -> dict:
    from dataclasses import replace

    ctx, keep = pipeline.ctx, []
    optimised = pipeline.settings
    simple = replace(optimised, aniso_kernel="simple")
    samples: dict[str, list[tuple[float, float]]] = {"inject": [], "mip": [], "mip_simple": []}

    def mips(settings) -> None:
        pipeline.settings = settings
        try:
            pipeline.aniso_mips(keep)
        finally:
            pipeline.settings = optimised

    try:
        for index in range(frames + 1):  # the first: warm-up (translation, compilation)
            _fill(pipeline, volume, frame)
            timed = {"inject": _timed(ctx, lambda: pipeline.inject(frame.buffers.shadow, keep)),
                     "mip": _timed(ctx, lambda: mips(optimised)),
                     "mip_simple": _timed(ctx, lambda: mips(simple))}
            if index:
                for key, value in timed.items():
                    samples[key].append(value)
    finally:
        for made in reversed(keep):
            made.release()
    row = {}
    for key, values in samples.items():
        row[f"{key}_ms"] = statistics.median(v[0] for v in values)
        row[f"{key}_cpu_ms"] = statistics.median(v[1] for v in values)
    row["speedup"] = row["mip_simple_ms"] / row["mip_ms"]
    row["speedup_cpu"] = row["mip_simple_cpu_ms"] / row["mip_cpu_ms"]
    return row


def _occupancy(pipeline) -> tuple[float, float]:
    """(fraction of voxels occupied, fraction of 2x2x2 blocks listed) of the last frame."""
    import numpy as np

    from shadergen.render.vct.voxelize import read_voxels

    n = pipeline.settings.voxels
    occupied = float(np.mean(read_voxels(pipeline.voxels, n)["count"] > 0))
    blocks = pipeline.blocks
    return occupied, blocks.count(0, blocks.generation) / (n // 2) ** 3


def run(args: argparse.Namespace) -> BenchResult:
    from shadergen.bench.device import gl, host
    from shadergen.bench.ssao import _usage
    from shadergen.render.vct.measure import measured_frame
    from shadergen.render.vct.pipeline import VctPipeline
    from shadergen.render.vct.settings import VctSettings

    voxel_list = _list(args.voxels, int, "voxels")
    volumes = _list(args.volumes, str, "volumes")
    if not voxel_list or not volumes or args.frames < 1 or set(volumes) - set(VOLUMES):
        raise _usage("nothing to measure (--voxels, --volumes scene|full, --frames)")
    scene = _scene(args.scene)
    frame = measured_frame(scene, (64, 36))  # the shadow map the injection reads
    rows, variants = [], None
    for voxels in voxel_list:
        try:
            settings = VctSettings(voxels=voxels, mips="aniso")
        except ValueError as error:
            raise _usage(str(error)) from None
        pipeline = VctPipeline(scene, settings, variants=variants)
        pipeline.link_later_passes()
        variants = pipeline.variants
        try:
            for volume in volumes:
                row = {"voxels": voxels, "volume": volume,
                       **_measure(pipeline, volume, frame, args.frames)}
                row["occupied"], row["blocks"] = _occupancy(pipeline)
                rows.append(row)
        finally:
            pipeline.release()
    notes = [f"scene {args.scene}; the straightforward kernel: a thread per output voxel, "
             "one dispatch per direction and level, eight loads from the level below",
             f"medians of {args.frames} frames; occupied: voxels, blocks: 2x2x2 blocks "
             f"listed; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores"]
    return BenchResult("vct-mips", COLUMNS, rows, {**host(), **gl()}, notes,
                       {"scene": str(args.scene)})


def plot(result: BenchResult, path: Path) -> None:
    """CPU ms of the optimised and straightforward mips per setting, speed-ups on top."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    labels = [f"{r['voxels']}³ {r['volume']}" for r in rows]
    figure, axes = plt.subplots(figsize=(8, 4.5))
    positions = range(len(rows))
    axes.bar([p - 0.2 for p in positions], [r["mip_simple_cpu_ms"] for r in rows], 0.4,
             label="straightforward", color="tab:gray")
    axes.bar([p + 0.2 for p in positions], [r["mip_cpu_ms"] for r in rows], 0.4,
             label="optimised (sparse)", color="tab:purple")
    for p, row in zip(positions, rows, strict=True):
        axes.annotate(f"{row['speedup_cpu']:.1f}×", (p, row["mip_simple_cpu_ms"]),
                      ha="center", xytext=(0, 3), textcoords="offset points")
    axes.set_xticks(list(positions), labels)
    axes.set_yscale("log")
    axes.set_ylabel("anisotropic mips, process CPU ms")
    axes.set_title("anisotropic mip-maps: optimised against straightforward")
    axes.legend()
    save_plot(figure, path, dpi=120)


BENCHMARK = Benchmark("vct-mips", "VCT injection and anisotropic mips: the sparse kernels "
                      "against the straightforward one, scene and fully occupied volumes",
                      add_arguments, run, plot)
