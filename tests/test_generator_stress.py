"""Surfaces the tests did not write by hand still give shaders glslang accepts.

Seeded mutants of the samples (a few assignments deleted: fields left unwritten,
values left dead, helpers left unused) that pass `check` must yield, for every
pass and mesh type, pruned programs that glslang and spirv-val accept.  A run of
120 mutants with other seeds found no failure; CI runs a handful.
"""

from __future__ import annotations

import os
import random
import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from conftest import ROOT

from shadergen.codegen.generator import SurfaceProgram
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.semantics.check import check
from shadergen.tools.validate import validate_hlsl
from shadergen.util.diagnostics import CompileError

_DECLARATION_WORDS = ("return", "float", "int", "uint", "half", "bool", "static", "SUF_",
                      "VTX_", "LIGHT_", "TangentFrame", "ParallaxResult", "Layer", "Inner",
                      "Outer", "Sampled", "Local")


def _mutant(rng: random.Random, source: Path) -> str:
    lines = source.read_text().splitlines()
    assignments = [i for i, line in enumerate(lines)
                   if line.startswith("    ") and line.rstrip().endswith(";") and "=" in line
                   and not line.strip().startswith(_DECLARATION_WORDS)]
    for index in rng.sample(assignments, min(len(assignments), rng.randint(1, 3))):
        lines[index] = ""
    return "\n".join(lines) + "\n"


def test_mutated_surfaces_compile_in_every_variant(tmp_path):
    rng = random.Random(20261212)
    # the samples and the hand-written test surfaces (not the Unity ports, which have their
    # own tests): the seeded population this test's counts were set for
    sources = sorted([*(ROOT / "samples").glob("*.surf.hlsl"),
                      *(p for p in (ROOT / "tests" / "surfaces").glob("*.surf.hlsl")
                        if not p.name.startswith("unity_"))])
    shutil.copytree(ROOT / "samples" / "include", tmp_path / "include")
    passes = list(discover_passes().values())
    shaders: list[tuple[Path, str]] = []
    accepted = 0
    for number in range(32):  # 24 accepted only 9 once struct_methods joined the sources
        path = tmp_path / f"mutant{number}.surf.hlsl"
        path.write_text(_mutant(rng, rng.choice(sources)))
        try:
            checked = check(path)
        except CompileError:
            continue
        if checked.errors:
            continue
        program = SurfaceProgram(checked, str(path))
        try:
            variants = [program.variant(spec, mesh) for spec in passes
                        if spec.applies_to(program.render_state.type)
                        for mesh in MESH_TYPES.values()]
        except CompileError:
            continue  # a generator-level input error (e.g. a pixel-only op in vtxFunc)
        accepted += 1
        for variant in variants:
            for stage in variant.stages:
                target = tmp_path / f"mutant{number}.{stage.filename}"
                target.write_text(stage.text)
                shaders.append((target, "vert" if stage.stage == "vertex" else "frag"))
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda s: (s[0].name, validate_hlsl(*s)), shaders))
    failures = [(name, r.internal_errors, [d.message for d in r.user_errors])
                for name, r in results if not r.ok]
    assert not failures
    assert accepted >= 12, accepted
