"""`shadergen bench prune`: cross-stage pruning against a whole-module optimizer.

For every (pass, mesh type) variant of every sample surface, side by side in one run:
the unpruned program (whole functions, as `--no-prune` writes it) and shadergen's
pruned one, each compiled by glslang, then each optimized by `spirv-opt -O`.  Per
variant (its stages summed) the SPIR-V instructions inside functions of

  unpruned        glslang's SPIR-V of the unpruned program
  pruned          glslang's SPIR-V of shadergen's program
  opt unpruned    spirv-opt -O of the unpruned one: what an optimizer alone reaches
  opt pruned      spirv-opt -O of the pruned one

and, after spirv-opt, the stage outputs (interpolants, render targets), stage inputs
(vertex attributes, interpolants) and bound resources of both.
spirv-opt sees one stage at a time, so it cannot drop a vertex output the pixel shader
never reads, nor the attributes and work that fed it; shadergen can.  The pruned
program is never larger on any count (tests/test_prune_vs_spirv_opt.py asserts it).
"""

from __future__ import annotations

import argparse
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import host, tool_version
from shadergen.util.resources import data_dir

COLUMNS = ["variant", "unpruned", "pruned", "opt unpruned", "opt pruned", "outputs opt unpruned",
           "outputs opt pruned", "inputs opt unpruned", "inputs opt pruned",
           "resources opt unpruned", "resources opt pruned"]
_COUNTS = COLUMNS[1:]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--surfaces", nargs="+", type=Path, metavar="FILE",
                        help="surfaces to measure (default: every sample)")
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 2,
                        help="glslang / spirv-opt processes at once")


def _stage_pairs(surface: Path, include: Path):
    """(variant key, glslang stage, pruned text, unpruned text) of every stage."""
    from shadergen.build.driver import generate
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import discover_passes
    from shadergen.codegen.stages import stage

    passes = list(discover_passes().values())
    pruned, _ = generate(surface, passes, list(MESH_TYPES), [include])
    whole, _ = generate(surface, passes, list(MESH_TYPES), [include], prune=False)
    for small, big in zip(pruned, whole, strict=True):
        for a, b in zip(small.stages, big.stages, strict=True):
            yield (f"{small.surface}/{small.pass_name}.{small.mesh}", stage(a.stage).glslang,
                   a.filename, a.text, b.text)


def _measure(pair) -> tuple[str, dict[str, int]]:
    from shadergen.report.spirv_stats import compiled_spirv, optimize, stats

    key, stage, filename, pruned_text, whole_text = pair
    whole = compiled_spirv(whole_text, stage, filename)
    pruned = compiled_spirv(pruned_text, stage, filename)
    opt_whole, opt_pruned = stats(optimize(whole)), stats(optimize(pruned))
    return key, {"unpruned": stats(whole).instructions, "pruned": stats(pruned).instructions,
                 "opt unpruned": opt_whole.instructions, "opt pruned": opt_pruned.instructions,
                 "outputs opt unpruned": opt_whole.outputs,
                 "outputs opt pruned": opt_pruned.outputs,
                 "inputs opt unpruned": opt_whole.inputs, "inputs opt pruned": opt_pruned.inputs,
                 "resources opt unpruned": opt_whole.resources,
                 "resources opt pruned": opt_pruned.resources}


def run(args: argparse.Namespace) -> BenchResult:
    surfaces = args.surfaces or sorted(data_dir("samples").glob("*.surf.hlsl"))
    pairs = [p for s in surfaces for p in _stage_pairs(s, data_dir("samples"))]
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        measured = list(pool.map(_measure, pairs))
    rows: dict[str, dict] = {}
    for key, counts in measured:
        row = rows.setdefault(key, {"variant": key, **{c: 0 for c in _COUNTS}})
        for name, value in counts.items():
            row[name] += value
    table = list(rows.values())
    total = {"variant": f"all {len(table)} variants ({len(measured)} stages)",
             **{c: sum(r[c] for r in table) for c in _COUNTS}}
    larger = [r["variant"] for r in table if any(
        r[f"{count} pruned"] > r[f"{count} unpruned"]
        for count in ("opt", "outputs opt", "inputs opt", "resources opt"))]
    same = sum(1 for r in table if r["opt pruned"] == r["opt unpruned"])
    version = tool_version("spirv-opt")
    notes = [f"instructions inside functions, stages summed; opt = spirv-opt -O ({version})",
             f"after spirv-opt: {_fewer(total, 'opt')} fewer instructions, "
             f"{_fewer(total, 'outputs opt')} fewer stage outputs, "
             f"{_fewer(total, 'inputs opt')} fewer stage inputs, "
             f"{_fewer(total, 'resources opt')} fewer bound resources",
             f"before spirv-opt: {_fewer(total, '')} fewer instructions",
             f"variants where spirv-opt alone reaches the same instruction count: {same} of "
             f"{len(table)}",
             "pruned larger after spirv-opt: " + (", ".join(larger) or "never")]
    return BenchResult("prune", COLUMNS, [*table, total],
                       {**host(), "glslang": tool_version("glslangValidator"),
                        "spirv-opt": version}, notes)


def _fewer(total: dict, prefix: str) -> str:
    head = f"{prefix} " if prefix else ""
    whole, pruned = total[f"{head}unpruned"], total[f"{head}pruned"]
    return f"{(1 - pruned / whole) * 100:.1f}% ({whole:,} -> {pruned:,})" if whole else "0%"


def plot(result: BenchResult, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, total = result.rows[:-1], result.rows[-1]
    figure, (bars, scatter) = plt.subplots(1, 2, figsize=(12, 4.5))
    names = ["unpruned", "pruned", "opt unpruned", "opt pruned"]
    bars.bar(["unpruned", "pruned", "spirv-opt -O\nof unpruned", "spirv-opt -O\nof pruned"],
             [total[n] for n in names], color=["#999999", "#3a7dc9", "#666666", "#1f4e8c"])
    bars.set_ylabel("SPIR-V instructions, all sample variants")
    bars.set_title(total["variant"])
    for marker, (x, y, label) in zip("o^", (("opt unpruned", "opt pruned", "instructions"),
                                            ("outputs opt unpruned", "outputs opt pruned",
                                             "stage outputs (x10)")), strict=True):
        scale = 10 if "outputs" in x else 1
        scatter.scatter([r[x] * scale for r in rows], [r[y] * scale for r in rows], s=12,
                        marker=marker, label=label)
    top = max(r["opt unpruned"] for r in rows) * 1.1
    scatter.plot([0, top], [0, top], "k-", linewidth=0.8, label="equal")
    scatter.set_xlabel("spirv-opt -O of the unpruned variant")
    scatter.set_ylabel("spirv-opt -O of shadergen's pruned variant")
    scatter.set_title("per variant: below the line, pruning beat spirv-opt")
    scatter.legend(fontsize=8)
    save_plot(figure, path, dpi=110)


BENCHMARK = Benchmark("prune", "pruned SPIR-V against spirv-opt -O of the unpruned, per variant",
                      add_arguments, run, plot)
