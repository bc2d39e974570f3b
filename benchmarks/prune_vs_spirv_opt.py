"""Cross-stage pruning against a whole-module optimizer, on every sample variant.

For each (surface, pass, mesh type) variant, side by side in one run: the
unpruned program (whole functions, as `--no-prune` writes it) and shadergen's
pruned one, each compiled by glslang and optimized with `spirv-opt -O`; then
per stage the vertex inputs, stage outputs (interpolants, render targets),
bound resources and instructions.  spirv-opt works on one stage at a time, so it
cannot drop a vertex output the pixel shader never reads, nor the attributes and
work that fed it; shadergen can.  The pruned program must never be larger on
any count (tests/test_prune_vs_spirv_opt.py asserts it); this lists where it is
smaller, and totals.

    python benchmarks/prune_vs_spirv_opt.py [--plot FILE.png]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shadergen.build.driver import generate  # noqa: E402
from shadergen.codegen.mesh_types import MESH_TYPES  # noqa: E402
from shadergen.codegen.passes import discover_passes  # noqa: E402
from shadergen.codegen.stages import BY_NAME  # noqa: E402
from shadergen.report.spirv_stats import compiled_stats  # noqa: E402

COUNTS = ("inputs", "outputs", "resources", "instructions")


def pairs():
    """(key, stage, pruned text, unpruned text) for every sample variant's stages."""
    passes = list(discover_passes().values())
    for surface in sorted((ROOT / "samples").glob("*.surf.hlsl")):
        relative = surface.relative_to(ROOT)
        pruned, _ = generate(relative, passes, list(MESH_TYPES), ["samples"])
        whole, _ = generate(relative, passes, list(MESH_TYPES), ["samples"], prune=False)
        for small, big in zip(pruned, whole, strict=True):
            for a, b in zip(small.stages, big.stages, strict=True):
                yield (f"{small.surface}/{a.filename}", BY_NAME[a.stage].glslang, a.text, b.text)


def measure(pair):
    key, stage, pruned, whole = pair
    name = key.split("/")[-1]
    return key, compiled_stats(whole, stage, name), compiled_stats(pruned, stage, name)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path,
                        default=ROOT / "benchmarks" / "results" / "prune_vs_spirv_opt.png")
    args = parser.parse_args()
    os.chdir(ROOT)
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        rows = list(pool.map(measure, list(pairs())))
    elapsed = time.perf_counter() - start
    print(f"# {len(rows)} shaders (unpruned and pruned, each glslang + spirv-opt -O), "
          f"{elapsed:.1f} s")
    header = f"{'shader':<46}" + "".join(f"{c:>18}" for c in COUNTS)
    print(header)
    print("-" * len(header))
    totals = [[0, 0] for _ in COUNTS]
    larger = []
    for key, whole, pruned in rows:
        cells = []
        for i, (w, p) in enumerate(zip(whole.as_tuple(), pruned.as_tuple(), strict=True)):
            totals[i][0] += w
            totals[i][1] += p
            cells.append(f"{w:>8} -> {p:<6}" if p != w else f"{w:>8}         ")
            if p > w:
                larger.append((key, COUNTS[i], w, p))
        if pruned.as_tuple() != whole.as_tuple():
            print(f"{key:<46}" + "".join(f"{c:>18}" for c in cells))
    print("-" * len(header))
    print(f"{'total (all shaders)':<46}" + "".join(
        f"{w:>8} -> {p:<6}  ".rjust(18) for w, p in totals))
    for i, name in enumerate(COUNTS):
        w, p = totals[i]
        print(f"  {name:<13} {w:>7} -> {p:<7} ({(1 - p / w) * 100 if w else 0:5.1f}% fewer)")
    same = sum(1 for _, w, p in rows if w == p)
    print(f"unchanged by pruning (spirv-opt alone reaches the same): {same} of {len(rows)}")
    print("pruned larger on any count: " + (", ".join(f"{k} {c} {w}->{p}"
                                                     for k, c, w, p in larger) or "never"))
    _plot(totals, args.plot)


def _plot(totals, path: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib not installed: no plot)")
        return
    fig, axes = plt.subplots(1, len(COUNTS), figsize=(11, 3.2))
    for ax, name, (whole, pruned) in zip(axes, COUNTS, totals, strict=True):
        ax.bar(["spirv-opt -O", "shadergen + spirv-opt -O"], [whole, pruned],
               color=["#999999", "#3a7dc9"])
        ax.set_title(name)
        ax.tick_params(axis="x", labelrotation=20, labelsize=7)
    fig.suptitle("all sample variants: totals per stage count, after spirv-opt -O")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"plot: {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")


if __name__ == "__main__":
    main()
