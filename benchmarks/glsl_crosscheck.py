"""GLSL translation: time and error against glslang + SPIRV-Cross, on every sample variant.

Side by side in one run, per surface: shadergen's time to generate the GLSL of all
its variants on top of the HLSL (the translation alone: `variant(targets=("hlsl", "glsl"))` minus
`variant()`), the oracle's time for the same stages (glslang HLSL -> SPIR-V, then
SPIRV-Cross -> GLSL), and the largest absolute difference between the two GLSL
renderings over all render targets (the render harness, seeded inputs).

    python benchmarks/glsl_crosscheck.py [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shadergen.build.driver import generate  # noqa: E402
from shadergen.codegen.mesh_types import MESH_TYPES  # noqa: E402
from shadergen.codegen.passes import discover_passes  # noqa: E402
from shadergen.codegen.stages import BY_NAME  # noqa: E402
from shadergen.render.crosscheck import crosscheck_variant, spirv_cross_glsl  # noqa: E402


def _best(function, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    os.chdir(ROOT)
    passes = list(discover_passes().values())
    meshes = list(MESH_TYPES)
    surfaces = sorted([*(ROOT / "samples").glob("*.surf.hlsl"),
                       *(ROOT / "tests" / "surfaces").glob("*.surf.hlsl")])
    print(f"{'surface':<28}{'variants':>9}{'ours ms':>10}{'oracle ms':>11}{'ratio':>8}"
          f"{'max |diff|':>12}")
    totals = [0.0, 0.0, 0.0]
    renderer = ""
    for surface in surfaces:
        relative = surface.relative_to(ROOT)
        hlsl = _best(lambda r=relative: generate(r, passes, meshes, ["samples"]), args.repeat)
        both = _best(lambda r=relative: generate(r, passes, meshes, ["samples"],
                                                  targets=("hlsl", "glsl")), args.repeat)
        variants, _ = generate(relative, passes, meshes, ["samples"], targets=("hlsl", "glsl"))

        def oracle(variants=variants) -> None:
            for variant in variants:
                for stage in variant.stages:
                    if stage.filename.endswith(".hlsl"):
                        spirv_cross_glsl(stage.text, BY_NAME[stage.stage].glslang,
                                         stage.filename)

        theirs = _best(oracle, args.repeat)
        worst = 0.0
        for variant in variants:
            rows, renderer, _ = crosscheck_variant(variant)
            worst = max([worst, *(r.max_difference for r in rows)])
        ours = max(both - hlsl, 1e-9)
        totals = [totals[0] + ours, totals[1] + theirs, max(totals[2], worst)]
        print(f"{surface.name:<28}{len(variants):>9}{ours * 1e3:>10.1f}{theirs * 1e3:>11.1f}"
              f"{ours / theirs:>8.3f}{worst:>12.3g}")
    print(f"{'all':<28}{'':>9}{totals[0] * 1e3:>10.1f}{totals[1] * 1e3:>11.1f}"
          f"{totals[0] / totals[1]:>8.3f}{totals[2]:>12.3g}")
    print(f"# {renderer}; best of {args.repeat}")


if __name__ == "__main__":
    main()
