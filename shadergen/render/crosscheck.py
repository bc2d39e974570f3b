"""`shadergen crosscheck`: shadergen's GLSL against glslang + SPIRV-Cross, rendered.

For each variant: the generated HLSL is compiled by glslang to SPIR-V and turned
into GLSL by SPIRV-Cross (`--version 450 --no-es --glsl-emit-ubo-as-plain-uniforms`:
OpenGL has no way to express HLSL cbuffer packing in a block, so SPIRV-Cross's
constants become plain uniforms); both GLSL programs are drawn by the render
harness with the same seeded mesh, constants and textures; the largest absolute
difference per render target is the verdict.  SPIRV-Cross is the independent
oracle: a disagreement is a bug in one of the two translations.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from shadergen.tools.glslang import ToolError, find_tool

SPIRV_CROSS_ARGS = ("--version", "450", "--no-es", "--glsl-emit-ubo-as-plain-uniforms")


@dataclass
class TargetDifference:
    variant: str
    target: str
    max_difference: float
    covered: int  # pixels the variant drew


@dataclass
class CrosscheckResult:
    rows: list[TargetDifference]
    renderer: str
    version: str

    def failures(self, tolerance: float) -> list[TargetDifference]:
        return [r for r in self.rows if not r.max_difference <= tolerance]


def spirv_cross_glsl(hlsl: str, stage: str, name: str) -> str:
    """The oracle's GLSL for one generated HLSL shader."""
    from shadergen.tools.validate import validate_hlsl

    with tempfile.TemporaryDirectory(prefix="shadergen-crosscheck-") as folder:
        path = Path(folder) / name
        path.write_text(hlsl, encoding="utf-8")
        result = validate_hlsl(path, stage)
        if not result.ok or result.spirv is None:
            raise ToolError(f"glslang rejected {name}", "\n".join(result.internal_errors))
        spirv = Path(folder) / "shader.spv"
        spirv.write_bytes(result.spirv)
        run = find_tool("spirv-cross").run([*SPIRV_CROSS_ARGS, str(spirv)])
        if run.returncode != 0:
            raise ToolError(f"spirv-cross failed on {name}",
                            (run.stdout + run.stderr).decode(errors="replace"))
        return run.stdout.decode()  # the harness applies spirv_cross_fixups() when drawing


def crosscheck_variant(variant, seed: int = 1, size: tuple[int, int] = (48, 48)):
    """(rows, renderer, version) comparing one in-memory variant's two GLSL renderings."""
    from shadergen.codegen.stages import stage
    from shadergen.render.core.draw import render
    from shadergen.render.core.program import variant_sources
    from shadergen.render.core.scene_inputs import make_inputs

    reflection = variant.reflection
    inputs = make_inputs(reflection, seed, size)
    ours = render(variant_sources(variant.files, variant.stem, "glsl"), reflection, inputs,
                  interface="ubo")
    oracle = {name: spirv_cross_glsl(hlsl, stage(name).glslang,
                                     f"{variant.stem}.{stage(name).suffix}.hlsl")
              for name, hlsl in variant_sources(variant.files, variant.stem, "hlsl").items()}
    theirs = render(oracle, reflection, inputs, interface="plain")
    rows = []
    key = reflection["variant"]["key"]
    for name, image in sorted(ours.targets.items()):
        other = theirs.targets[name]
        both = np.isfinite(image) & np.isfinite(other)
        finite_mismatch = bool(np.any(np.isfinite(image) != np.isfinite(other)))
        difference = float(np.max(np.abs(image[both] - other[both]))) if both.any() else 0.0
        if finite_mismatch:
            difference = float("inf")
        covered = int(np.count_nonzero(np.any(image != 0, axis=-1) if image.ndim == 3
                                       else image < 1.0))
        rows.append(TargetDifference(key, name, difference, covered))
    return rows, ours.renderer, ours.version


def crosscheck(paths: Sequence[str | Path], passes: Sequence[str], meshes: Sequence[str],
               include_dirs: Sequence[str | Path] = (), defines=None, seed: int = 1,
               size: tuple[int, int] = (48, 48)):
    """Every (pass, mesh) variant of every surface; returns (result, diagnostics)."""
    from shadergen.build.driver import generate
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import discover_passes

    found = discover_passes()
    specs = [found[p] for p in passes] if passes else list(found.values())
    rows: list[TargetDifference] = []
    renderer = version = ""
    diagnostics = []
    for path in paths:
        variants, found_diagnostics = generate(Path(path), specs, list(meshes or MESH_TYPES),
                                               include_dirs, defines, targets=("hlsl", "glsl"))
        diagnostics += found_diagnostics
        for variant in variants:
            variant_rows, renderer, version = crosscheck_variant(variant, seed, size)
            rows += variant_rows
    return CrosscheckResult(rows, renderer, version), diagnostics
