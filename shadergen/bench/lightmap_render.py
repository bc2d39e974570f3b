"""`shadergen bench lightmap-render`: the run-time cost of each SH reconstruction.

The scene is baked once (`--bake DIR` reuses a bake), then the light pre-pass's
material pass is drawn over the scene's opaque objects with each reconstruction
(`material-lightmap`) and without lightmaps (`material`), in interleaved rounds so
every variant sees the same machine load: the times are side by side in one run.
Each draw is finished (glFinish) before the clock stops (llvmpipe stamps a timer
query's end before the last draws are shaded).  Beside the cost, how far apart the
reconstructions are in the picture: the mean indirect irradiance they add and the
relative RMS difference of their frames from the linear one.  Their error against the
path-traced reference is `shadergen bench lightmap`'s (the passes evaluate exactly what
sh.py does: tests/test_lightmap_runtime.py).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import gl, host

COLUMNS = ["pass", "reconstruction", "material_ms", "ratio_vs_material", "ratio_vs_linear",
           "mean_indirect", "rel_diff_vs_linear"]
DEFAULT_SCENE = Path(__file__).resolve().parents[2] / "samples" / "scenes" / "room.toml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scene", type=Path, default=DEFAULT_SCENE, metavar="FILE")
    parser.add_argument("--size", default="512x384", metavar="WxH")
    parser.add_argument("--bake", type=Path, default=None, metavar="DIR",
                        help="a bake of the scene to use (default: bake one, --resolution, "
                             "--photons, --gather)")
    parser.add_argument("--resolution", type=int, default=64, metavar="R")
    parser.add_argument("--photons", type=int, default=200_000, metavar="N")
    parser.add_argument("--gather", type=int, default=64, metavar="M")
    parser.add_argument("--rounds", type=int, default=7,
                        help="interleaved timing rounds (default 7; the median is reported)")


def run(args: argparse.Namespace) -> BenchResult:
    import numpy as np

    from shadergen.render.core.context import gl_context
    from shadergen.render.core.renderer import release
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.core.scene_inputs import TextureData
    from shadergen.render.lightmap.sh import RECONSTRUCTIONS
    from shadergen.render.registry import RENDERERS

    width, height = (int(v) for v in args.size.lower().split("x"))
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-lightmap-") as work:
        folder = args.bake or _bake(args, Path(work) / "maps")
        info = RENDERERS.get("lpp")
        variants = {"none": info.create(load_render_scene(args.scene), (width, height),
                                        options={"gi": "none"})}
        for method in RECONSTRUCTIONS:
            variants[method] = info.create(
                load_render_scene(args.scene), (width, height),
                options={"gi": "lightmap", "lightmaps": str(folder),
                         "sh_reconstruction": method})
        light = np.zeros((height, width, 4), np.float32)  # no direct light: indirect alone
        extra = {"lightBuffer": TextureData("Texture2D", light)}
        ctx = gl_context()
        images: dict[str, np.ndarray] = {}
        times: dict[str, list[float]] = {name: [] for name in variants}
        keep: list = []
        try:
            for round_ in range(args.rounds + 1):    # round 0 warms every program up
                for name, renderer in variants.items():
                    opaque = renderer.split_transparent()[0]
                    target = renderer.targets([4], keep)
                    ctx.finish()
                    start = time.perf_counter()
                    renderer.draw_pass("material", renderer.camera, opaque, target.framebuffer,
                                       extra)
                    ctx.finish()
                    if round_:
                        times[name].append(1e3 * (time.perf_counter() - start))
                    else:
                        images[name] = target.color(0)[..., :3].astype(np.float64)
                    release(keep)
                    keep.clear()
        finally:
            release(keep)
    made = str(args.bake) if args.bake else (f"{args.resolution}^2, {args.photons} photons, "
                                             f"{args.gather} gather rays, made for this run")
    median = {name: float(np.median(t)) for name, t in times.items()}
    linear = images["linear"]
    rms_linear = float(np.sqrt(np.mean(linear ** 2)))
    rows = []
    for name in variants:
        row = {"pass": "material" if name == "none" else "material-lightmap",
               "reconstruction": None if name == "none" else name,
               "material_ms": median[name], "ratio_vs_material": median[name] / median["none"],
               "ratio_vs_linear": median[name] / median["linear"],
               "mean_indirect": None, "rel_diff_vs_linear": None}
        if name != "none":
            row["mean_indirect"] = float(images[name].mean())
            row["rel_diff_vs_linear"] = float(np.sqrt(np.mean((images[name] - linear) ** 2))
                                              / max(rms_linear, 1e-30))
        rows.append(row)
    notes = [f"scene {args.scene.name} at {width}x{height}, opaque objects' material pass, "
             f"median of {args.rounds} interleaved rounds (wall ms, glFinish), black light "
             f"buffer: the frame is the baked indirect light alone",
             f"bake: {made}"]
    return BenchResult("lightmap-render", COLUMNS, rows, {**host(), **gl()}, notes,
                       {"size": [width, height]})


def _bake(args: argparse.Namespace, folder: Path) -> Path:
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lightmap import store
    from shadergen.render.lightmap.bake import BakeSettings, bake
    from shadergen.render.lightmap.gpu import gpu_inputs
    from shadergen.render.lightmap.scene import bake_scene

    render_scene = load_render_scene(args.scene)
    scene = bake_scene(render_scene)
    settings = BakeSettings(resolution=args.resolution, photons=args.photons,
                            gather=args.gather, texels="gpu")
    scene, texels = gpu_inputs(render_scene, scene, args.resolution)
    result = bake(scene, settings, texels=texels)
    store.write(result, folder, args.scene)
    return folder


def plot(result: BenchResult, path: Path) -> None:
    """Each variant's material-pass time beside how far its frame is from the linear one's:
    the cost of a reconstruction against what it changes in the picture."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    names = [r["reconstruction"] or "no lightmap" for r in rows]
    figure, (times, apart) = plt.subplots(1, 2, figsize=(10, 0.45 * len(rows) + 1.8))
    bars = times.barh(names, [r["material_ms"] for r in rows], color="C0")
    times.bar_label(bars, [f"{r['ratio_vs_material']:.2f}x" for r in rows], fontsize=8,
                    padding=3)
    times.invert_yaxis()
    times.set_xlabel("material pass, median wall ms (label: x the pass without lightmaps)")
    lit = [r for r in rows if r["rel_diff_vs_linear"] is not None]
    apart.barh([r["reconstruction"] for r in lit], [r["rel_diff_vs_linear"] for r in lit],
               color="C1")
    apart.invert_yaxis()
    apart.set_xlabel("relative RMS difference of the frame from linear's")
    width, height = result.extra.get("size", ("?", "?"))
    figure.suptitle(f"Lightmaps at run time: cost of each SH reconstruction ({width}x{height})")
    save_plot(figure, path, dpi=110)


BENCHMARK = Benchmark("lightmap-render", "baked L1 SH lightmaps at run time: the cost of each "
                      "reconstruction in the material pass", add_arguments, run, plot)
