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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.frontend import ast
from shadergen.tools.glslang import ToolError, find_tool
from shadergen.util.diagnostics import CompileError

SPIRV_CROSS_ARGS = ("--version", "450", "--no-es", "--glsl-emit-ubo-as-plain-uniforms")


class NotCrossCheckable(Exception):
    """An entry point this cross-check cannot run, with the reason: a stage or domain it
    does not draw, a missing partner shader, an extension the GL context lacks."""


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
    from shadergen.render.core.spirv_cross import tessellation_spacing
    from shadergen.semantics.tessellation import TessSettings

    reflection = variant.reflection
    inputs = make_inputs(reflection, seed, size)
    ours = render(variant_sources(variant.files, variant.stem, "glsl"), reflection, inputs,
                  interface="ubo")
    oracle = {name: spirv_cross_glsl(hlsl, stage(name).glslang,
                                     f"{variant.stem}.{stage(name).suffix}.hlsl")
              for name, hlsl in variant_sources(variant.files, variant.stem, "hlsl").items()}
    hull = reflection["stages"].get("hull")
    if hull is not None and "domain" in oracle:  # a tessellated surface's variant
        spacing = TessSettings(partitioning=hull["partitioning"]).glsl_spacing
        oracle["domain"] = tessellation_spacing(oracle["domain"], spacing)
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
               size: tuple[int, int] = (48, 48), template_dirs: Sequence[Path] = ()):
    """Every (pass, mesh) variant of every surface, in every keyword combination its
    Keywords block makes; returns (result, diagnostics).  `template_dirs`: user passes,
    as for build."""
    from shadergen.build.driver import generate
    from shadergen.build.scene import surface_keywords
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import default_passes, discover_passes

    found = discover_passes(template_dirs, on_request=True)
    specs = [found[p] for p in passes] if passes else list(default_passes(found).values())
    rows: list[TargetDifference] = []
    renderer = version = ""
    diagnostics = []
    for path in paths:
        combinations = surface_keywords(Path(path), include_dirs, defines).combinations()
        variants = []
        for combination in combinations or [None]:
            found_variants, found_diagnostics = generate(
                Path(path), specs, list(meshes or MESH_TYPES), include_dirs, defines,
                targets=("hlsl", "glsl"), keywords=combination, template_dirs=template_dirs)
            diagnostics += found_diagnostics
            variants += found_variants
        for variant in variants:
            variant_rows, renderer, version = crosscheck_variant(variant, seed, size)
            rows += variant_rows
    return CrosscheckResult(rows, renderer, version), diagnostics


@dataclass
class ResourceDifference:
    """One written resource of a plain-HLSL dispatch: ours against the oracle's."""

    resource: str
    kind: str  # "float" (compared within the tolerance) or "integer" (exactly)
    max_difference: float
    values: int


def oracle_glsl_from_spirv(spirv: bytes) -> str:
    """SPIRV-Cross's GLSL 450 of a SPIR-V module."""
    with tempfile.TemporaryDirectory(prefix="shadergen-crosscheck-") as folder:
        path = Path(folder) / "shader.spv"
        path.write_bytes(spirv)
        run = find_tool("spirv-cross").run([*SPIRV_CROSS_ARGS, str(path)])
    if run.returncode != 0:
        raise ToolError("spirv-cross failed", (run.stdout + run.stderr).decode(errors="replace"))
    return run.stdout.decode()


def _is_float(element: str) -> bool:
    return element in ("float", "double") or element.startswith(("vec", "mat", "dvec"))


def compare_written(ours: dict[str, np.ndarray], theirs: dict[str, np.ndarray],
                    float_resources: set[str]) -> list[ResourceDifference]:
    """Per resource: the largest difference of floats, relative to the oracle's value
    where its magnitude is above 1 (`|a - b| / max(1, |b|)`; inf where finiteness differs),
    or the number of differing integer words."""
    rows = []
    for name in sorted(ours):
        a, b = ours[name], theirs.get(name)
        if b is None or a.shape != b.shape:
            rows.append(ResourceDifference(name, "missing", float("inf"), a.size))
            continue
        if name in float_resources:
            a32, b32 = a.view(np.float32) if a.dtype == np.uint32 else a, \
                b.view(np.float32) if b.dtype == np.uint32 else b
            both = np.isfinite(a32) & np.isfinite(b32)
            scale = np.maximum(1.0, np.abs(b32[both]))
            difference = float(np.max(np.abs(a32[both] - b32[both]) / scale)) if both.any() \
                else 0.0
            if np.any(np.isfinite(a32) != np.isfinite(b32)):
                difference = float("inf")
            rows.append(ResourceDifference(name, "float", difference, a.size))
        else:
            rows.append(ResourceDifference(name, "integer", float(np.count_nonzero(a != b)),
                                           a.size))
    return rows


def crosscheck_compute(path: str | Path, entry: str, include_dirs: Sequence[str | Path] = (),
                       defines=None, seed: int = 1, size: int = 16):
    """Dispatch shadergen's GLSL and SPIRV-Cross's GLSL of one compute entry point on the
    same seeded resources; (rows, renderer string)."""
    from shadergen.build.translate import compile_pruned, translate
    from shadergen.render.core.compute import dispatch, image_kind, seeded_resources

    translation = translate(path, "cs", entry, include_dirs, defines)
    _runnable(path, translation.bindings)
    bindings = translation.bindings
    if not bindings["images"] and all(b["readonly"] for b in bindings["storage_buffers"]):
        raise NotCrossCheckable(f"{path}: the compute shader writes no image or buffer")
    oracle = oracle_glsl_from_spirv(compile_pruned(translation.hlsl, "comp", entry))
    threads = bindings["numthreads"]
    depth = 4 if any(image_kind(i["type"]) == "image3D" for i in bindings["images"]) else 1
    groups = (-(-size // threads[0]), -(-size // threads[1]), -(-depth // threads[2]))
    resources = seeded_resources(bindings, seed, size)
    ours = dispatch(translation.text, bindings, resources, groups)
    theirs = dispatch(oracle, bindings, resources, groups, oracle=True)
    floats = {i["name"] for i in bindings["images"] if i["format"].endswith("f")}
    floats |= {b["name"] for b in bindings["storage_buffers"] if _is_float(b["element"])}
    return compare_written(ours, theirs, floats), _renderer()


def _translated(path, stage: str, entry: str, include_dirs, defines):
    from shadergen.build.translate import compile_pruned, translate
    from shadergen.codegen.stages import stage as stage_row

    translation = translate(path, stage, entry, include_dirs, defines)
    _runnable(path, translation.bindings)
    glslang = stage_row(stage).glslang
    return translation, oracle_glsl_from_spirv(compile_pruned(translation.hlsl, glslang, entry))


def _runnable(path: str | Path, bindings: Mapping[str, Any]) -> None:
    """Refuse a translation whose GLSL needs an extension the GL context lacks (the debug
    printf's: SPIRV-Cross writes it for Vulkan GLSL only, and no OpenGL driver has it), or
    whose repacked buffer the oracle's side cannot be given in glslang's layout."""
    from shadergen.render.core.context import gl_context

    available = gl_context().extensions
    missing = [e for e in bindings.get("extensions", ()) if e not in available]
    if missing:
        raise NotCrossCheckable(f"{path}: its GLSL needs {', '.join(missing)}, which this "
                                f"OpenGL context ({_renderer()}) does not have")
    for buffer in bindings.get("storage_buffers", ()):
        if "packed" in buffer and "std430" not in buffer:
            raise NotCrossCheckable(
                f"{path}: the elements of '{buffer['name']}' ({buffer['hlsl_type']}) are "
                "repacked as words in D3D's layout, and the oracle reads glslang's std430 "
                "layout of them, which the harness does not work out for matrices")


def _renderer() -> str:
    from shadergen.render.core.context import gl_context

    ctx = gl_context()
    return f"{ctx.info['GL_RENDERER']} · {ctx.info['GL_VERSION']}"


def _driver_vertex(bindings: Mapping[str, Any]) -> str:
    """shadergen's GLSL of the HLSL vertex shader that feeds a pixel or geometry entry."""
    from shadergen.build.translate import translate
    from shadergen.render.core.plain_draw import driver_hlsl

    with tempfile.TemporaryDirectory(prefix="shadergen-crosscheck-") as folder:
        driver = Path(folder) / "driver.vs.hlsl"
        driver.write_text(driver_hlsl(bindings), encoding="utf-8")
        return translate(driver, "vs", "main").text


def _float_outputs(bindings: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    """The entry's outputs compared with the float tolerance (integers compare exactly)."""
    return [o for o in bindings["outputs"]
            if not o["type"].startswith(("int", "uint", "ivec", "uvec"))]


def crosscheck_pixel(path: str | Path, entry: str, include_dirs: Sequence[str | Path] = (),
                     defines=None, seed: int = 1, size: int = 32):
    """Draw shadergen's and SPIRV-Cross's GLSL of one pixel entry point over a full-screen
    triangle (driven by a translated HLSL vertex shader) with the same resources."""
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import draw_pixel

    translation, oracle = _translated(path, "ps", entry, include_dirs, defines)
    bindings = translation.bindings
    vertex = _driver_vertex(bindings)
    resources = seeded_resources(bindings, seed, 16)
    ours = draw_pixel(translation.text, vertex, bindings, resources, size)
    theirs = draw_pixel(oracle, vertex, bindings, resources, size, oracle=True)
    floats = {o["semantic"] for o in _float_outputs(bindings)} | {"depth"}
    return compare_written(ours, theirs, floats), _renderer()


def crosscheck_vertex(path: str | Path, entry: str, include_dirs: Sequence[str | Path] = (),
                      defines=None, seed: int = 1, count: int = 64):
    """Run shadergen's and SPIRV-Cross's GLSL of one vertex entry point on the same seeded
    attributes and resources; outputs captured by transform feedback."""
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import run_vertex, seeded_attributes

    translation, oracle = _translated(path, "vs", entry, include_dirs, defines)
    bindings = translation.bindings
    resources = seeded_resources(bindings, seed, 16)
    attributes = seeded_attributes(bindings, count, seed)
    ours = run_vertex(translation.text, bindings, resources, attributes, count)
    if not ours:
        raise NotCrossCheckable(f"{path}: the vertex shader writes no output to compare")
    theirs = run_vertex(oracle, bindings, resources, attributes, count, oracle=True)
    floats = {"SV_Position"} | {f"location{o['location']}" for o in _float_outputs(bindings)}
    return compare_written(ours, theirs, floats), _renderer()


def crosscheck_geometry(path: str | Path, entry: str,
                        include_dirs: Sequence[str | Path] = (), defines=None, seed: int = 1):
    """Run shadergen's and SPIRV-Cross's GLSL of one geometry entry point behind the same
    translated HLSL vertex shader; every emitted vertex captured by transform feedback."""
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import run_geometry

    translation, oracle = _translated(path, "gs", entry, include_dirs, defines)
    bindings = translation.bindings
    vertex = _driver_vertex(bindings)
    resources = seeded_resources(bindings, seed, 16)
    ours = run_geometry(translation.text, vertex, bindings, resources)
    if not ours:
        raise NotCrossCheckable(f"{path}: the geometry shader emits nothing transform "
                                "feedback captures")
    theirs = run_geometry(oracle, vertex, bindings, resources, oracle=True)
    floats = {"SV_Position"} | {f"location{o['location']}" for o in _float_outputs(bindings)}
    return compare_written(ours, theirs, floats), _renderer()


def _tessellation_pair(path: str | Path, stage: str, entry: str, include_dirs,
                       defines) -> tuple[str, Path, str, Path]:
    """(hull entry, its file, domain entry, its file): `entry` and its partner."""
    from shadergen.semantics.check import check

    def has(decl: ast.FunctionDecl, name: str) -> bool:
        return any(a.name.lower() == name for a in decl.attributes)

    def partner_in(candidate: Path) -> str | None:
        try:
            unit = check(candidate, include_dirs=include_dirs, defines=defines).unit
        except CompileError:
            return None
        for decl in unit.decls:
            if isinstance(decl, ast.FunctionDecl) and decl.body is not None and (
                    has(decl, "patchconstantfunc") if stage == "domain" else
                    has(decl, "domain") and not has(decl, "patchconstantfunc")):
                return decl.name
        return None

    path = Path(path)
    # the same file, else a sibling with the same stem (scene.tesc beside scene.tese)
    siblings = sorted(p for p in path.parent.glob(path.stem + ".*") if p != path)
    for candidate in [path, *siblings]:
        partner = partner_in(candidate)
        if partner is not None:
            return (entry, path, partner, candidate) if stage == "hull" else \
                (partner, candidate, entry, path)
    other = "domain" if stage == "hull" else "hull"
    raise NotCrossCheckable(f"{path}: a {stage} shader is cross-checked with a {other} shader "
                            "of the same file or of a file with the same stem, and there is none")


def crosscheck_tessellation(path: str | Path, stage: str, entry: str,
                            include_dirs: Sequence[str | Path] = (), defines=None,
                            seed: int = 1):
    """Draw shadergen's hull + domain GLSL and SPIRV-Cross's between the same translated
    HLSL driver vertex shader and capture pixel shader; every output's image compared.  The
    oracle's domain shader has GL's default spacing and winding (SPIR-V puts them on the
    hull shader, and SPIRV-Cross's GLSL drops them there), so equality holds for
    `integer` partitioning and `triangle_ccw`."""
    from shadergen.build.translate import translate
    from shadergen.codegen.stages import stage as stage_row
    from shadergen.render.core.compute import seeded_resources
    from shadergen.render.core.plain_draw import capture_ps_hlsl, driver_hlsl, run_tessellation

    hull, hull_path, domain, domain_path = _tessellation_pair(
        path, stage_row(stage).name, entry, include_dirs, defines)
    hs, hs_oracle = _translated(hull_path, "hs", hull, include_dirs, defines)
    ds, ds_oracle = _translated(domain_path, "ds", domain, include_dirs, defines)
    if not (ds.bindings["tessellation"] or "").startswith(("triangles", "quads")):
        raise NotCrossCheckable(f"{path}: only triangle and quad domains are cross-checked")
    with tempfile.TemporaryDirectory(prefix="shadergen-crosscheck-") as folder:
        driver = Path(folder) / "driver.vs.hlsl"
        driver.write_text(driver_hlsl(hs.bindings), encoding="utf-8")
        vertex = translate(driver, "vs", "main").text
        capture = Path(folder) / "capture.ps.hlsl"
        capture.write_text(capture_ps_hlsl(ds.bindings), encoding="utf-8")
        pixel = translate(capture, "ps", "main").text
    resources = seeded_resources(hs.bindings, seed, 16)
    ds_resources = seeded_resources(ds.bindings, seed, 16)
    resources.constants.update(ds_resources.constants)
    resources.textures.update(ds_resources.textures)
    points = hs.bindings["control_points"]
    ours = run_tessellation(vertex, hs.text, ds.text, pixel, hs.bindings, ds.bindings,
                            resources, points)
    theirs = run_tessellation(vertex, hs_oracle, ds_oracle, pixel, hs.bindings,
                              ds.bindings, resources, points, oracle=True)
    return compare_written(ours, theirs, set(ours)), _renderer()


def crosscheck_plain(path: str | Path, stage: str, entry: str,
                     include_dirs: Sequence[str | Path] = (), defines=None, seed: int = 1):
    """The cross-check of one plain-HLSL entry point of a stage that can be run."""
    from shadergen.codegen.stages import stage as stage_row

    name = stage_row(stage).name
    runs = {"compute": crosscheck_compute, "pixel": crosscheck_pixel,
            "vertex": crosscheck_vertex, "geometry": crosscheck_geometry}
    if name in ("hull", "domain"):
        return crosscheck_tessellation(path, name, entry, include_dirs, defines, seed)
    if name not in runs:
        raise NotCrossCheckable(f"{name} shaders are not cross-checked yet")
    return runs[name](path, entry, include_dirs, defines, seed)
