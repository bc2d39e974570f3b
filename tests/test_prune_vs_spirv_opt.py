"""Pruning is never worse than spirv-opt alone, on any count, for any sample variant.

Both programs of every stage (unpruned and pruned) are compiled by glslang and
optimized with `spirv-opt -O`; the pruned one must have no more vertex inputs,
stage outputs, bound resources or instructions (benchmarks/prune_vs_spirv_opt.py
prints the numbers).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

from conftest import ROOT

from shadergen.build.driver import generate
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.codegen.stages import BY_NAME
from shadergen.report.spirv_stats import compiled_stats


def _stage_pairs(monkeypatch):
    monkeypatch.chdir(ROOT)
    passes = list(discover_passes().values())
    for surface in sorted((ROOT / "samples").glob("*.surf.hlsl")):
        relative = surface.relative_to(ROOT)
        pruned, _ = generate(relative, passes, list(MESH_TYPES), ["samples"])
        whole, _ = generate(relative, passes, list(MESH_TYPES), ["samples"], prune=False)
        for small, big in zip(pruned, whole, strict=True):
            assert [s.filename for s in small.stages] == [s.filename for s in big.stages]
            for a, b in zip(small.stages, big.stages, strict=True):
                yield f"{small.surface}/{a.filename}", a, b


def test_pruned_never_larger_than_spirv_opt_alone(monkeypatch):
    pairs = list(_stage_pairs(monkeypatch))

    def measure(pair):
        key, pruned, whole = pair
        stage = BY_NAME[pruned.stage].glslang
        return key, compiled_stats(whole.text, stage, pruned.filename), \
            compiled_stats(pruned.text, stage, pruned.filename)

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        rows = list(pool.map(measure, pairs))
    larger = [(key, whole, pruned) for key, whole, pruned in rows
              if any(p > w for w, p in zip(whole.as_tuple(), pruned.as_tuple(), strict=True))]
    assert not larger
    # and pruning does what spirv-opt cannot: vertex outputs nobody reads, across stages
    assert sum(w.outputs - p.outputs for _, w, p in rows) > 50
    assert sum(w.inputs - p.inputs for _, w, p in rows) > 30
    assert len(rows) > 150
