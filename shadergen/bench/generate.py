"""`shadergen bench generate`: shadergen's generation time beside glslang's, per variant.

For every (pass, mesh type) variant of every sample surface (and the kitchen-sink test
surfaces), side by side in one run:

  shadergen   the variant made from its file alone: preprocess, parse, check, selection,
              liveness and pruning, struct synthesis, lowering, printing and Jinja, in
              memory (`generate` with that one pass and mesh: nothing shared)
  glslang     glslangValidator's HLSL front end and SPIR-V back end on the variant's
              stages, one process per shader (what `shadergen build` runs to validate)
  spirv-val   the SPIR-V validator on glslang's output

and per surface, all its variants generated together (the check and each pass's
analysis shared by the mesh types, as a build does) against glslang on all of them.
Times are CPU seconds (this process, or the tool's child processes), best of
`--repeat`; `x glslang` is shadergen over glslang for the same shaders, so it does not
depend on the machine's speed.
"""

from __future__ import annotations

import argparse
import resource
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import host, tool_version
from shadergen.util.resources import data_dir

COLUMNS = ["surface", "variant", "shaders", "shadergen ms", "glslang ms", "spirv-val ms",
           "x glslang"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--repeat", type=int, default=3, help="runs of each (best is kept)")
    parser.add_argument("--surfaces", nargs="+", type=Path, metavar="FILE",
                        help="surfaces to measure (default: the samples and "
                             "tests/surfaces/*.surf.hlsl of the checkout)")


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def best_of(function: Callable[[], Any], repeat: int) -> tuple[float]:
    """(CPU seconds,) of the fastest of `repeat` runs: this process's and its children's,
    since on a shared machine wall time mostly measures the neighbours."""
    runs = []
    for _ in range(repeat):
        start = _cpu()
        function()
        runs.append(_cpu() - start)
    return (min(runs),)


def default_surfaces() -> list[Path]:
    tests = data_dir("samples").parent / "tests" / "surfaces"
    return sorted([*data_dir("samples").glob("*.surf.hlsl"), *tests.glob("*.surf.hlsl")])


def _glslang_all(files: list[tuple[Path, str]]) -> None:
    from shadergen.tools.glslang import find_tool

    glslang = find_tool("glslangValidator")
    for path, stage in files:
        run = glslang.run(["-D", "-V", "-S", stage, "-e", "main", "-o", f"{path}.spv",
                           str(path)])
        if run.returncode != 0:
            raise RuntimeError(f"glslang rejected {path}:\n{run.stdout.decode()}")


def _validate_all(files: list[tuple[Path, str]]) -> None:
    from shadergen.tools.glslang import find_tool

    spirv_val = find_tool("spirv-val")
    for path, _ in files:
        if spirv_val.run([f"{path}.spv"]).returncode != 0:
            raise RuntimeError(f"spirv-val rejected {path}.spv")


def _write_stages(folder: Path, variant) -> list[tuple[Path, str]]:
    """The variant's HLSL stages as files, with glslang's stage names."""
    from shadergen.codegen.stages import stage

    files = []
    for program in variant.stages:
        if program.language != "hlsl":
            continue
        path = folder / f"{variant.surface}.{program.filename}"
        path.write_text(program.text, encoding="utf-8")
        files.append((path, stage(program.stage).glslang))
    return files


def _surface_rows(surface: Path, include: Path, folder: Path, repeat: int) -> list[dict]:
    from shadergen.build.driver import generate, generate_with_inputs
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import discover_passes

    passes = list(discover_passes().values())
    meshes = list(MESH_TYPES)
    variants, _ = generate(surface, passes, meshes, [include])
    rows = []
    every: list[tuple[Path, str]] = []
    for variant in variants:
        files = _write_stages(folder, variant)
        every += files
        pair = [(variant.pass_name, variant.mesh)]
        own = best_of(lambda p=pair: generate_with_inputs(surface, passes, meshes, [include],
                                                          pairs=p), repeat)[0]
        rows.append(_row(surface, f"{variant.pass_name}.{variant.mesh}", len(files), own,
                         best_of(lambda f=files: _glslang_all(f), repeat)[0],
                         best_of(lambda f=files: _validate_all(f), repeat)[0]))
    shared = best_of(lambda: generate(surface, passes, meshes, [include]), repeat)[0]
    rows.append(_row(surface, f"all {len(variants)} (shared)", len(every), shared,
                     best_of(lambda: _glslang_all(every), repeat)[0],
                     best_of(lambda: _validate_all(every), repeat)[0]))
    return rows


def _row(surface: Path, variant: str, shaders: int, own: float, glslang: float,
         validate: float) -> dict:
    return {"surface": surface.name.removesuffix(".surf.hlsl"), "variant": variant,
            "shaders": shaders, "shadergen ms": own * 1e3, "glslang ms": glslang * 1e3,
            "spirv-val ms": validate * 1e3, "x glslang": own / glslang if glslang else None}


def run(args: argparse.Namespace) -> BenchResult:
    surfaces = args.surfaces or default_surfaces()
    include = data_dir("samples")
    rows: list[dict] = []
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-generate-") as folder:
        for surface in surfaces:
            rows += _surface_rows(surface, include, Path(folder), args.repeat)
    shared = [r for r in rows if r["variant"].startswith("all ")]
    total = {key: sum(r[key] for r in shared) for key in
             ("shaders", "shadergen ms", "glslang ms", "spirv-val ms")}
    rows.append({"surface": "all", "variant": f"{sum(1 for r in rows) - len(shared)} variants",
                 **total, "x glslang": total["shadergen ms"] / total["glslang ms"]})
    version = tool_version("glslangValidator")
    per_variant = [r["x glslang"] for r in rows if r["surface"] != "all"
                   and not r["variant"].startswith("all ")]
    notes = [f"CPU seconds, best of {args.repeat}; glslang one process per shader",
             f"per variant, made alone: x glslang {min(per_variant):.3f} to "
             f"{max(per_variant):.3f}" if per_variant else "no variants"]
    return BenchResult("generate", COLUMNS, rows,
                       {**host(), "glslang": version}, notes)


def plot(result: BenchResult, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    alone = [r for r in result.rows if r["surface"] != "all" and
             not r["variant"].startswith("all ")]
    shared = [r for r in result.rows if r["variant"].startswith("all ")]
    figure, axes = plt.subplots(figsize=(7, 5))
    axes.scatter([r["glslang ms"] for r in alone], [r["shadergen ms"] for r in alone], s=14,
                 label="one variant, made alone")
    axes.scatter([r["glslang ms"] for r in shared], [r["shadergen ms"] for r in shared],
                 marker="s", label="all variants of a surface (shared analysis)")
    low = min(r["glslang ms"] for r in alone + shared) / 2
    high = max(r["glslang ms"] for r in alone + shared) * 2
    for ratio, style in ((1.0, "-"), (0.1, "--")):
        axes.plot([low, high], [low * ratio, high * ratio], "k" + style, linewidth=0.8,
                  label=f"shadergen = {ratio:g}× glslang")
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("glslang CPU ms (compile the variant's shaders)")
    axes.set_ylabel("shadergen CPU ms (generate them)")
    axes.set_title("shadergen generation against glslang, per variant")
    axes.legend(fontsize=8)
    axes.grid(True, which="both", alpha=0.3)
    save_plot(figure, path, dpi=110)


BENCHMARK = Benchmark("generate", "generation time against glslang's compile, per variant",
                      add_arguments, run, plot)
