"""`shadergen build`: surfaces in, validated shaders and reflection out (DESIGN §4).

Each surface's variants are rendered in memory, written to a staging folder
inside OUT, validated there with glslang, and only then renamed into
`OUT/<surface>/`, so no reader ever sees a half-written or unvalidated file.  A
user error (in the surface, or found by glslang in the user's code) leaves that
surface's previous outputs untouched; a shadergen bug keeps the offending file
for inspection and says where it is.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from .diagnostics import CompileError, Diagnostic
from .emit import TemplateError
from .frontend import check
from .generator import SurfaceProgram, Variant, surface_name
from .mesh_types import MESH_TYPES
from .passes import PassSpec, discover_passes


@dataclass
class BuildOptions:
    out: Path
    passes: Sequence[str] = ()        # empty: every pass found
    meshes: Sequence[str] = ()        # empty: every mesh type
    include_dirs: Sequence[str | Path] = ()
    defines: Mapping[str, str] = field(default_factory=dict)
    template_dirs: Sequence[Path] = ()
    validate: bool = True
    jobs: int = 0                     # 0: one per CPU
    prune: bool = True
    stable_cbuffers: bool = False


@dataclass
class BuildResult:
    diagnostics: list[Diagnostic] = field(default_factory=list)
    internal_errors: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    programs: dict[str, list[str]] = field(default_factory=dict)  # hash -> shader files

    def summary(self) -> str:
        shaders = sum(len(files) for files in self.programs.values())
        shared = sum(1 for files in self.programs.values() if len(files) > 1)
        return (f"shadergen: {shaders} shaders, {len(self.programs)} distinct programs "
                f"({shared} shared by several variants)")

    @property
    def has_errors(self) -> bool:
        return any(d.severity.value == "error" for d in self.diagnostics)


def generate(path: str | Path, passes: Sequence[PassSpec], meshes: Sequence[str],
             include_dirs: Sequence[str | Path] = (), defines: Mapping[str, str] | None = None,
             template_dirs: Sequence[Path] = (), explicit_passes: bool = False,
             prune: bool = True, stable_cbuffers: bool = False,
             ) -> tuple[list[Variant], list[Diagnostic]]:
    """Every applicable (pass, mesh) variant of one surface, in memory, not validated."""
    checked = check(Path(path), include_dirs=include_dirs, defines=defines)
    diagnostics = list(checked.diagnostics)
    if checked.errors:
        return [], diagnostics
    if checked.surface is None:
        return [], diagnostics + [Diagnostic.error(
            f"'{path}' is not a surface file (expected *.surf.hlsl with vtxFunc and sufFunc)")]
    program = SurfaceProgram(checked, str(path), dict(defines or {}), template_dirs)
    variants: list[Variant] = []
    for spec in passes:
        if not spec.applies_to(program.render_state.type):
            if explicit_passes:
                diagnostics.append(Diagnostic.warning(
                    f"pass '{spec.name}' does not apply to {program.render_state.type} "
                    f"surfaces; '{path}' is skipped for it"))
            continue
        for mesh in meshes:
            try:
                variants.append(program.variant(spec, MESH_TYPES[mesh], prune, stable_cbuffers))
            except CompileError as error:
                return [], diagnostics + error.diagnostics
    return variants, diagnostics


def build(paths: Sequence[str | Path], options: BuildOptions) -> BuildResult:
    result = BuildResult()
    found = discover_passes(options.template_dirs)
    passes = [found[n] for n in options.passes] if options.passes else list(found.values())
    meshes = list(options.meshes) or list(MESH_TYPES)
    seen: dict[str, str] = {}
    for path in paths:
        name = surface_name(str(path))
        if name in seen:
            result.diagnostics.append(Diagnostic.error(
                f"'{path}' and '{seen[name]}' would both write {options.out / name}/"))
            continue
        seen[name] = str(path)
        try:
            variants, diagnostics = generate(path, passes, meshes, options.include_dirs,
                                             options.defines, options.template_dirs,
                                             explicit_passes=bool(options.passes),
                                             prune=options.prune,
                                             stable_cbuffers=options.stable_cbuffers)
        except CompileError as error:
            result.diagnostics += error.diagnostics
            continue
        except TemplateError as error:
            result.internal_errors.append(f"{path}: {error}")
            continue
        result.diagnostics += diagnostics
        if any(d.severity.value == "error" for d in diagnostics):
            continue
        if _write_surface(name, variants, options, result):
            for variant in variants:
                for stage in variant.stages:
                    result.programs.setdefault(stage.program_hash, []).append(
                        f"{name}/{stage.filename}")
    return result


def _write_surface(name: str, variants: list[Variant], options: BuildOptions,
                   result: BuildResult) -> bool:
    """Stage, validate and place one surface's files; whether they were written."""
    target = options.out / name
    options.out.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{name}.", suffix=".staging", dir=options.out))
    try:
        files: list[tuple[Path, str | None]] = []
        for variant in variants:
            for filename, text in variant.files.items():
                staged = staging / filename
                staged.write_text(text, encoding="utf-8", newline="\n")
                stage = {"vs": "vert", "ps": "frag"}.get(filename.split(".")[-2])
                files.append((staged, stage))
        if options.validate:
            failures = _validate([f for f in files if f[1] is not None], options.jobs)
            user = [d for _, r in failures for d in r.user_errors]
            internal = [(p, r) for p, r in failures if r.internal_errors]
            if internal:
                target.mkdir(parents=True, exist_ok=True)
                for staged, found in internal:
                    kept = target / staged.name
                    os.replace(staged, kept)
                    result.internal_errors += [f"{e}\n  generated file kept at {kept}"
                                               for e in found.internal_errors]
                return False
            if user:
                result.diagnostics += user
                return False
        target.mkdir(parents=True, exist_ok=True)
        for staged, _ in files:
            os.replace(staged, target / staged.name)
            result.written.append(target / staged.name)
        return True
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _validate(files: list[tuple[Path, str]], jobs: int):
    from .validate import validate_hlsl

    workers = jobs or os.cpu_count() or 1
    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(lambda f: (f[0], validate_hlsl(f[0], f[1])), files))
    return [(path, r) for path, r in results if not r.ok]
