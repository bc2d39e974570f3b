"""Generator cost against the compiler's: shadergen's time per variant beside glslang's.

For every sample surface (and the kitchen-sink test surface), side by side in one run:

  check      preprocess + parse + semantic analysis of the surface (once per surface)
  generate   selection, struct synthesis, lowering, printing and Jinja rendering of every
             (pass, mesh type) variant, in memory
  glslang    glslangValidator's HLSL front end + SPIR-V back end on the generated shaders
             (what `shadergen build` runs to validate them), one process per shader,
             serially, as the binary from the cmeel wheel
  spirv-val  the SPIR-V validator on glslang's output

Each figure is the best of --repeat runs; the ratio column is shadergen (check +
generate) over glslang for the same variants, so it is independent of machine speed.

    python benchmarks/generate_speed.py [--repeat R] [--plot FILE.png]
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shadergen.build.driver import generate  # noqa: E402
from shadergen.codegen.mesh_types import MESH_TYPES  # noqa: E402
from shadergen.codegen.passes import discover_passes  # noqa: E402
from shadergen.codegen.stages import stage_of_file  # noqa: E402
from shadergen.semantics.check import check  # noqa: E402
from shadergen.tools.glslang import find_tool  # noqa: E402

SURFACES = sorted([*(ROOT / "samples").glob("*.surf.hlsl"),
                   *(ROOT / "tests" / "surfaces").glob("*.surf.hlsl")])


def _best(function, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def _compile_all(files: list[Path]) -> None:
    glslang = find_tool("glslangValidator")
    for path in files:
        stage = stage_of_file(path.name).glslang
        run = glslang.run(["-D", "-V", "-S", stage, "-e", "main", "-o", f"{path}.spv",
                           str(path)])
        if run.returncode != 0:
            raise SystemExit(f"glslang rejected {path}:\n{run.stdout.decode()}")


def _validate_all(files: list[Path]) -> None:
    spirv_val = find_tool("spirv-val")
    for path in files:
        if spirv_val.run([f"{path}.spv"]).returncode != 0:
            raise SystemExit(f"spirv-val rejected {path}.spv")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--plot", type=Path, default=ROOT / "benchmarks" / "results" /
                        "generate_speed.png")
    args = parser.parse_args()
    os.chdir(ROOT)
    passes = list(discover_passes().values())
    meshes = list(MESH_TYPES)
    rows = []
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-") as folder:
        for surface in SURFACES:
            relative = surface.relative_to(ROOT)
            variants, _ = generate(relative, passes, meshes, ["samples"])
            files = []
            for variant in variants:
                for name, text in variant.files.items():
                    if name.endswith(".hlsl"):
                        path = Path(folder) / f"{variant.surface}.{name}"
                        path.write_text(text)
                        files.append(path)
            t_check = _best(lambda r=relative: check(r, include_dirs=["samples"]), args.repeat)
            t_all = _best(lambda r=relative: generate(r, passes, meshes, ["samples"]), args.repeat)
            t_glslang = _best(lambda f=files: _compile_all(f), args.repeat)
            t_val = _best(lambda f=files: _validate_all(f), args.repeat)
            rows.append((surface.name, len(variants), len(files), t_check, t_all - t_check,
                         t_glslang, t_val))

    print(f"# {platform.node()} · {platform.processor() or platform.machine()} · "
          f"Python {platform.python_version()} · best of {args.repeat}")
    header = (f"{'surface':<28}{'variants':>9}{'shaders':>8}{'check ms':>10}{'gen ms':>9}"
              f"{'gen/var':>9}{'glslang ms':>11}{'val ms':>8}{'sg/glslang':>11}")
    print(header)
    print("-" * len(header))
    totals = [0.0] * 4
    for name, n_var, n_files, t_check, t_gen, t_glslang, t_val in rows:
        totals = [a + b for a, b in zip(totals, (t_check, t_gen, t_glslang, t_val), strict=True)]
        print(f"{name:<28}{n_var:>9}{n_files:>8}{t_check * 1e3:>10.1f}{t_gen * 1e3:>9.1f}"
              f"{t_gen / n_var * 1e3:>9.2f}{t_glslang * 1e3:>11.1f}{t_val * 1e3:>8.1f}"
              f"{(t_check + t_gen) / t_glslang:>11.3f}")
    n_var = sum(r[1] for r in rows)
    n_files = sum(r[2] for r in rows)
    print(f"{'all':<28}{n_var:>9}{n_files:>8}{totals[0] * 1e3:>10.1f}{totals[1] * 1e3:>9.1f}"
          f"{totals[1] / n_var * 1e3:>9.2f}{totals[2] * 1e3:>11.1f}{totals[3] * 1e3:>8.1f}"
          f"{(totals[0] + totals[1]) / totals[2]:>11.3f}")
    _plot(rows, args.plot)


def _plot(rows, path: Path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib not installed: no plot)")
        return
    names = [r[0].removesuffix(".surf.hlsl") for r in rows]
    fig, ax = plt.subplots(figsize=(9, 4))
    x = range(len(rows))
    width = 0.2
    for offset, (label, column) in enumerate([("check", 3), ("generate", 4), ("glslang", 5),
                                               ("spirv-val", 6)]):
        ax.bar([i + (offset - 1.5) * width for i in x], [r[column] * 1e3 for r in rows],
               width, label=label)
    ax.set_xticks(list(x), names, rotation=30, ha="right")
    ax.set_ylabel("ms (all variants of the surface)")
    ax.set_title("shadergen generation vs glslang compile, per surface")
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"plot: {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")


if __name__ == "__main__":
    main()
