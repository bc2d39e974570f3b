"""`shadergen bench lightmap`: baked indirect irradiance against a brute-force reference.

For every photon count and gather ray count the scene is baked (the whole bake,
timed) and the stored fp16 coefficients are reconstructed with each
reconstruction at a fixed random sample of covered texels, where the path-traced
reference (reference.py, cached) gives the indirect irradiance.  `bake_s` is wall
time, `cpu_s` the CPU seconds of the bake's own process and all its tasks (on a
shared machine the wall time of -j2 says little; the CPU time says what it cost).  `rel_rmse` is
RMSE / mean over those texels and the three channels; `l1_floor` is the same for
the reference's own L1 projection, so estimator and basis errors are told
apart.  Each is measured for the texel's own normal and for a normal tilted by
30 degrees in a random direction (what a normal map does; its reference is
traced about the tilted normal, the surface blocking what lies below it).  The
largest configuration is also baked with each `--jobs` count, side by side, for
the parallel speed-up.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import TYPE_CHECKING

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import host

if TYPE_CHECKING:  # imported where used: listing the benchmarks must not need numpy
    import numpy as np

COLUMNS = ["photons", "gather_rays", "sampling", "jobs", "normal", "reconstruction", "bake_s",
           "cpu_s", "rel_rmse", "l1_floor", "nonfinite"]
TILT_DEGREES = 30.0
DEFAULT_SCENE = Path(__file__).resolve().parents[2] / "samples" / "scenes" / "room.toml"


def _numbers(text: str) -> list[int]:
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers: {text!r}") from None
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"expected positive integers: {text!r}")
    return values


def _samplings(text: str) -> list[str]:
    values = [v.strip() for v in text.split(",") if v.strip()]
    if not values or any(v not in ("uniform", "cosine") for v in values):
        raise argparse.ArgumentTypeError(f"expected uniform and/or cosine: {text!r}")
    return values


def _default_cache() -> Path:
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return base / "shadergen" / "lightmap-reference"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE, metavar="FILE")
    parser.add_argument("--resolution", type=int, default=128, metavar="R")
    parser.add_argument("--photons", type=_numbers, default=[100_000, 300_000, 1_000_000],
                        metavar="N,N,...")
    parser.add_argument("--gather", type=_numbers, default=[16, 64, 256], metavar="M,M,...")
    parser.add_argument("--jobs", type=_numbers, nargs="+", default=[[1, 2]],
                        metavar="J", help="job counts for the speed-up of the largest "
                        "configuration, side by side in one run: `--jobs 1 2` or `--jobs 1,2` "
                        "(default)")
    parser.add_argument("--texels", choices=("cpu", "gpu"), default="cpu",
                        help="texels from the CPU rasterizer (default: the measurements "
                             "below) or the GPU `lightmap` pass")
    parser.add_argument("--nearest", type=int, default=64, metavar="K")
    parser.add_argument("--sampling", type=_samplings, default=["uniform", "cosine"],
                        metavar="S,S", help="gather sampling(s): uniform, cosine")
    parser.add_argument("--paths", type=int, default=4096,
                        help="reference paths per texel (default 4096)")
    parser.add_argument("--reference-texels", type=int, default=1024, metavar="X",
                        help="covered texels sampled for the error (default 1024)")
    parser.add_argument("--reference-cache", type=Path, default=None, metavar="DIR",
                        help="where references are cached (default ~/.cache/shadergen/"
                             "lightmap-reference)")
    parser.add_argument("--refresh-reference", action="store_true",
                        help="recompute the reference even when cached")


def run(args: argparse.Namespace) -> BenchResult:
    import numpy as np

    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lightmap import sh
    from shadergen.render.lightmap.bake import BakeSettings, bake, process_executor
    from shadergen.render.lightmap.reference import reference
    from shadergen.render.lightmap.scene import bake_scene
    from shadergen.render.lightmap.texels import texels

    args.jobs = sorted({j for group in args.jobs for j in group})
    render_scene = load_render_scene(args.scene)
    scene = bake_scene(render_scene)
    if args.texels == "gpu":
        from shadergen.render.lightmap.gpu import gpu_inputs

        scene, cover = gpu_inputs(render_scene, scene, args.resolution)
    else:
        cover = texels(scene, args.resolution)
    rng = np.random.default_rng(7)
    pick = np.sort(rng.choice(len(cover), size=min(args.reference_texels, len(cover)),
                              replace=False))
    probes = cover.take(pick)
    jobs_max = max(args.jobs)
    started = time.perf_counter()
    with process_executor(jobs_max) as executor:
        truth, cached = reference(scene, probes, args.paths, 11, executor,
                                  args.reference_cache or _default_cache(),
                                  args.refresh_reference)
        tilted = _tilted(probes.normal, probes.face_normal, np.random.default_rng(8))
        truth_tilted, cached_tilted = reference(
            scene, probes, args.paths, 12, executor, args.reference_cache or _default_cache(),
            args.refresh_reference, normals=tilted)
    reference_s = time.perf_counter() - started
    cached = cached and cached_tilted
    normals = {"texel": (probes.normal, truth), "tilted": (tilted, truth_tilted)}
    means = {k: float(t.irradiance.mean()) for k, (_, t) in normals.items()}
    floors = {(k, m): _rel_rmse(sh.irradiance(truth.coefficients, n, m), t.irradiance, means[k])
              for k, (n, t) in normals.items() for m in sh.RECONSTRUCTIONS}
    first = args.sampling[0]
    configs = [(p, g, first, jobs_max) for p in args.photons for g in args.gather]
    largest = (max(args.photons), max(args.gather))
    configs += [(*largest, s, jobs_max) for s in args.sampling[1:]]
    configs += [(*largest, first, j) for j in sorted(set(args.jobs)) if j != jobs_max]
    rows: list[dict] = []
    times: dict[tuple, float] = {}
    cpus: dict[tuple, float] = {}
    serials: dict[tuple, float] = {}
    for photons, rays, sampling, jobs in configs:
        settings = BakeSettings(resolution=args.resolution, photons=photons, gather=rays,
                                nearest=args.nearest, sampling=sampling, texels=args.texels)
        with process_executor(jobs) as executor:
            result = bake(scene, settings, executor, texels=cover)
        stored = result.maps[probes.chart, probes.row, probes.col].astype(np.float64)
        nonfinite = (result.stats["nonfinite_samples"] + result.stats["nonfinite_texels"] +
                     int((~np.isfinite(result.maps.astype(np.float64))).sum()))
        times[(photons, rays, sampling, jobs)] = result.stats["bake_s"]
        cpus[(photons, rays, sampling, jobs)] = result.stats["cpu_s"]
        serials[(photons, rays, sampling, jobs)] = result.stats["serial_cpu_s"]
        for kind, (normal, target) in normals.items():
            for method in sh.RECONSTRUCTIONS:
                estimate = sh.irradiance(stored, normal, method)
                rows.append({"photons": photons, "gather_rays": rays, "sampling": sampling,
                             "jobs": jobs,
                             "normal": kind, "reconstruction": method,
                             "bake_s": result.stats["bake_s"],
                             "cpu_s": result.stats["cpu_s"],
                             "rel_rmse": _rel_rmse(estimate, target.irradiance, means[kind]),
                             "l1_floor": floors[(kind, method)], "nonfinite": nonfinite})
    noise = float(np.sqrt(np.mean(truth.error ** 2)) / means["texel"])
    notes = [f"scene {args.scene.name}: {len(scene.charts)} lightmaps of {args.resolution}^2, "
             f"{len(cover)} covered texels; error at {len(probes)} random covered texels",
             f"reference: {args.paths} cosine-weighted paths per texel "
             f"({'cached' if cached else f'computed in {reference_s:.1f} s'}), "
             f"its own noise (RMS standard error / mean) {noise:.4f}",
             f"{args.nearest} photons per estimate; the other samplings at the largest "
             f"configuration only; texels from the {args.texels.upper()} rasterizer"]
    singles = {j: t for (p, g, s, j), t in times.items() if (p, g, s) == (*largest, first)}
    serial = serials.get((*largest, first, jobs_max))
    one = cpus.get((*largest, first, 1))
    if serial is not None and one is not None and jobs_max > 1:
        total = cpus[(*largest, first, jobs_max)]
        wall = serial + (total - serial) / jobs_max
        notes.append(f"CPU accounting at {largest[0]} photons, {largest[1]} rays: -j1 "
                     f"{one:.1f} CPU s; -j{jobs_max} {total:.1f} CPU s, {serial:.2f} of them "
                     f"serial in the parent; on {jobs_max} free cores -j{jobs_max} would take "
                     f"about {wall:.1f} s against {one:.1f} s, {one / wall:.2f}x (an estimate "
                     f"from CPU time, not a measurement)")
    if 1 in singles:
        for jobs, seconds in sorted(singles.items()):
            if jobs != 1:
                notes.append(f"speed-up -j{jobs} vs -j1 at {largest[0]} photons, {largest[1]} "
                             f"rays: {singles[1] / seconds:.2f}x ({singles[1]:.1f} s vs "
                             f"{seconds:.1f} s, side by side in this run)")
    device = host()
    return BenchResult("lightmap", COLUMNS, rows, device, notes,
                       {"resolution": args.resolution, "reference_texels": len(probes),
                        "paths": args.paths, "reference_noise": noise})


def _tilted(normals: np.ndarray, faces: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Normals turned by TILT_DEGREES towards random tangents, kept above the surface."""
    import numpy as np

    from shadergen.render.lightmap.sampling import frames

    tangent, bitangent = frames(normals)
    angle = rng.random(len(normals)) * 2 * np.pi
    side = tangent * np.cos(angle)[:, None] + bitangent * np.sin(angle)[:, None]
    tilt = np.radians(TILT_DEGREES)
    turned = normals * np.cos(tilt) + side * np.sin(tilt)
    below = np.sum(turned * faces, axis=1) < 0.2
    turned[below] = normals[below]
    return turned / np.linalg.norm(turned, axis=1, keepdims=True)


def _rel_rmse(estimate: np.ndarray, truth: np.ndarray, mean: float) -> float:
    import numpy as np

    return float(np.sqrt(np.mean((estimate - truth) ** 2)) / max(mean, 1e-30))


def plot(result: BenchResult, path: Path) -> None:
    """Error against CPU seconds (wall time is noisy on a shared machine): one panel per
    normal, a colour per reconstruction, a line per photon count through the gather counts,
    the L1 floors dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    jobs = max(r["jobs"] for r in result.rows)
    sampling = result.rows[0]["sampling"]
    rows = [r for r in result.rows if r["jobs"] == jobs and r["sampling"] == sampling]
    methods = sorted({r["reconstruction"] for r in rows})
    counts = sorted({r["photons"] for r in rows})
    markers = "os^Dv"
    figure, panels = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for axes, kind in zip(panels, ("texel", "tilted"), strict=True):
        for number, method in enumerate(methods):
            colour = f"C{number}"
            mine = [r for r in rows if r["reconstruction"] == method and r["normal"] == kind]
            for index, photons in enumerate(counts):
                line = sorted((r for r in mine if r["photons"] == photons),
                              key=lambda r: r["gather_rays"])
                axes.plot([r["cpu_s"] for r in line], [r["rel_rmse"] for r in line],
                          marker=markers[index % len(markers)], color=colour,
                          alpha=0.4 + 0.6 * (index + 1) / len(counts),
                          label=f"{method}, {photons // 1000}k photons")
                for r in line:
                    axes.annotate(str(r["gather_rays"]), (r["cpu_s"], r["rel_rmse"]),
                                  fontsize=6, color=colour)
            if mine:
                axes.axhline(mine[0]["l1_floor"], color=colour, linestyle="--", linewidth=0.8)
        axes.set_title(f"{kind} normal (numbers: gather rays; dashed: L1 floor)", fontsize=9)
        axes.set_xlabel(f"bake CPU seconds (-j{jobs}, {sampling} gather)")
    panels[0].set_ylabel("relative RMSE of indirect irradiance")
    panels[1].legend(fontsize=6, ncol=2)
    figure.suptitle("Photon-mapped L1 SH lightmaps: error against bake cost")
    save_plot(figure, path, dpi=110)


BENCHMARK = Benchmark("lightmap", "photon-mapped L1 SH lightmaps: error vs bake time",
                      add_arguments, run, plot)
