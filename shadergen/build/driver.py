"""`shadergen build`: surfaces (or a scene) in, validated shaders, reflection and a manifest out.

Per surface: look the variants up in the content-hash cache (`cache.py`); on a
miss, generate them, validate every shader with glslang in a temporary folder
and store them.  Then, for the whole build: programs that are identical are
written once (the reflection of the other variants names the shared file), a
file is written only when its content changes (temp file + rename), outputs of
earlier builds that no variant produces any more are removed, and
`OUT/shadergen-manifest.json` is written last.  A build that fails or is
interrupted never writes the manifest, so a build system reruns it; cache
entries are complete or absent.  The whole build holds the manifest's lock
(`lock.py`); the state of its last run (`state.py`: a stat index and each
variant's placement) lets an unchanged variant cost a few `stat` calls.

The path that finds everything in the cache imports nothing of the compiler.
"""

from __future__ import annotations

import dataclasses
import gc
import json
import multiprocessing
import os
import shutil
import sys
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.build.cache import Cache
from shadergen.build.lock import exclusive
from shadergen.build.state import BuildState
from shadergen.codegen.targets import TARGETS
from shadergen.semantics.keywords import KeywordError
from shadergen.semantics.keywords import suffix as keyword_suffix
from shadergen.util.atomic import write_atomically
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.hashing import combine, program_hash, text_hash, tree_hash
from shadergen.util.naming import MESH_TYPE_NAMES, surface_name
from shadergen.util.resources import data_dir
from shadergen.util.toml_file import TomlFile
from shadergen.util.version import __version__

# Set on Ctrl-C: the build stops at the next surface, writes no manifest and no cache
# entry it has not finished, and raises KeyboardInterrupt.
CANCELLED = threading.Event()
MANIFEST = "shadergen-manifest.json"
MANIFEST_FORMAT = "shadergen-manifest/1"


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
    cache_dir: Path | None = None     # default: OUT/.shadergen-cache
    use_cache: bool = True
    progress: bool = False
    targets: tuple[str, ...] = ("hlsl",)  # codegen/targets.py names: which shader files to write
    manifest: Path | None = None      # default: OUT/shadergen-manifest.json
    wait: bool = True                 # another build holds OUT: wait (else fail at once)
    keywords: tuple[str, ...] | None = None  # -K: one keyword combination of each surface

    @property
    def manifest_path(self) -> Path:
        return self.manifest if self.manifest is not None else self.out / MANIFEST


@dataclass
class Request:
    """One surface and what to build of it."""

    path: Path
    passes: tuple[str, ...] = ()      # empty: every pass found that applies
    meshes: tuple[str, ...] = ()
    explicit: bool = False            # passes named by the user: warn when one does not apply
    pairs: tuple[tuple[str, str], ...] = ()  # a scene: exactly these (pass, mesh)
    include_dirs: tuple[str, ...] = ()
    defines: tuple[tuple[str, str], ...] = ()
    keywords: tuple[str, ...] | None = None  # the keyword combination (a Keywords block)

    @property
    def name(self) -> str:
        """The surface's output folder: the file's name, `+KEYWORD` for each enabled one."""
        return surface_name(self.path) + keyword_suffix(self.keywords or ())


@dataclass
class BuiltVariant:
    """A variant's identity and files; `files` is None while they rest in the cache
    (`texts` loads them: an up-to-date variant whose placement is unchanged never does)."""

    surface: str
    pass_name: str
    mesh: str
    key: str
    files: dict[str, str] | None
    inputs: dict[str, str]
    source: str
    defines: dict[str, str]
    loader: Callable[[], dict[str, str] | None] | None = None

    def texts(self) -> dict[str, str]:
        if self.files is None:
            loaded = self.loader() if self.loader is not None else None
            if loaded is None:
                raise _Damaged(self)
            self.files = loaded
        return self.files


class _Damaged(Exception):
    """A variant's cache entry went bad after the build decided not to rebuild it."""


@dataclass
class BuildResult:
    diagnostics: list[Diagnostic] = field(default_factory=list)
    internal_errors: list[str] = field(default_factory=list)
    written: list[Path] = field(default_factory=list)
    variants: list[BuiltVariant] = field(default_factory=list)
    built: int = 0
    cached: int = 0
    failed: int = 0
    programs: dict[str, list[str]] = field(default_factory=dict)  # hash -> shader files
    inputs: set[str] = field(default_factory=set)
    seconds: float = 0.0

    @property
    def has_errors(self) -> bool:
        return any(d.severity.value == "error" for d in self.diagnostics)

    @property
    def shared(self) -> int:
        return sum(len(files) - 1 for files in self.programs.values())

    def summary(self) -> str:
        return (f"shadergen: {len(self.variants)} variants: {self.built} built, "
                f"{self.cached} from cache, {self.shared} shaders shared, {self.failed} "
                f"failed in {self.seconds:.2f} s")


def generate(path: str | Path, passes, meshes: Sequence[str],
             include_dirs: Sequence[str | Path] = (), defines: Mapping[str, str] | None = None,
             template_dirs: Sequence[Path] = (), explicit_passes: bool = False,
             prune: bool = True, stable_cbuffers: bool = False,
             targets: Sequence[str] = ("hlsl",), keywords: Sequence[str] | None = None):
    """Every applicable (pass, mesh) variant of one surface, in memory, not validated;
    returns (variants, diagnostics).  `targets`: the languages (HLSL is always made);
    `keywords`: the keyword combination (None: the default one)."""
    variants, diagnostics, _ = generate_with_inputs(
        path, passes, meshes, include_dirs, defines, template_dirs, explicit_passes, prune,
        stable_cbuffers, targets=targets, keywords=keywords)
    return variants, diagnostics


def generate_with_inputs(path: str | Path, passes, meshes: Sequence[str],
                         include_dirs: Sequence[str | Path] = (),
                         defines: Mapping[str, str] | None = None,
                         template_dirs: Sequence[Path] = (), explicit_passes: bool = False,
                         prune: bool = True, stable_cbuffers: bool = False,
                         pairs: Sequence[tuple[str, str]] = (),
                         targets: Sequence[str] = ("hlsl",),
                         keywords: Sequence[str] | None = None):
    """`generate`, plus the files the surface read; with `pairs`, exactly those
    (pass, mesh) variants (skipping passes that do not apply to the surface)."""
    from shadergen.codegen.generator import SurfaceProgram
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.semantics.check import check

    checked = check(Path(path), include_dirs=include_dirs, defines=defines,
                    template_dirs=template_dirs,
                    keywords=tuple(keywords) if keywords is not None else None)
    diagnostics = list(checked.diagnostics)
    if checked.errors:
        return [], diagnostics, checked.files
    if checked.surface is None:
        return [], diagnostics + [Diagnostic.error(
            f"'{path}' is not a surface file (expected *.surf.hlsl with vtxFunc and sufFunc)")
        ], checked.files
    program = SurfaceProgram(checked, str(path), dict(defines or {}), template_dirs)
    by_name = {spec.name: spec for spec in passes}
    wanted = list(pairs) or [(spec.name, mesh) for spec in passes for mesh in meshes]
    variants = []
    warned: set[str] = set()
    for pass_name, mesh in wanted:
        spec = by_name[pass_name]
        if not spec.applies_to(program.render_state.type):
            if explicit_passes and spec.name not in warned:
                warned.add(spec.name)
                diagnostics.append(Diagnostic.warning(
                    f"pass '{spec.name}' does not apply to {program.render_state.type} "
                    f"surfaces; '{path}' is skipped for it"))
            continue
        try:
            variants.append(program.variant(spec, MESH_TYPES[mesh], prune, stable_cbuffers,
                                            targets))
        except CompileError as error:
            return [], diagnostics + error.diagnostics, checked.files
    seen = {(d.message, str(d.location)) for d in diagnostics}
    for variant in variants:  # the analysis runs once per pass: report each finding once
        for warning in variant.warnings:
            key = (warning.message, str(warning.location))
            if key not in seen:
                seen.add(key)
                diagnostics.append(warning)
    return variants, diagnostics, checked.files


def requests_for(paths: Sequence[str | Path], options: BuildOptions) -> list[Request]:
    """One request per surface, or per keyword combination of a surface with Keywords."""
    from shadergen.build.scene import surface_keywords

    out = []
    for p in paths:
        request = Request(Path(p), tuple(options.passes),
                          tuple(options.meshes or MESH_TYPE_NAMES), bool(options.passes), (),
                          tuple(str(d) for d in options.include_dirs),
                          tuple(sorted(options.defines.items())))
        found = surface_keywords(Path(p), options.include_dirs, dict(options.defines))
        if options.keywords is not None:  # the CLI checked them (chosen_keywords)
            out.append(dataclasses.replace(request, keywords=found.resolve(options.keywords)))
        else:
            out += ([dataclasses.replace(request, keywords=c) for c in found.combinations()]
                    if found.sets else [request])
    return out


def requests_for_scene(scene_path: Path, options: BuildOptions, renderers) -> list[Request]:
    """One request per surface of the scene, with exactly the (pass, mesh) pairs it draws.

    `renderers` (build/scene.py `Renderers`) picks the passes: the CLI passes
    `shadergen.render.registry.RENDERERS`, which build/ may not import.
    """
    from shadergen.build.scene import load_scene, surface_keywords
    from shadergen.semantics.check import check
    from shadergen.semantics.material_params import render_state

    scene = load_scene(scene_path, MESH_TYPE_NAMES, renderers)
    include_dirs = tuple(str(d) for d in [*scene.include_dirs, *options.include_dirs])
    defines = tuple(sorted({**scene.defines, **options.defines}.items()))
    by_surface: dict[tuple[Path, tuple[str, ...] | None], list[tuple[str, str]]] = {}
    render_types: dict[tuple[Path, tuple[str, ...] | None], str] = {}
    for obj in scene.objects:
        declared = surface_keywords(obj.surface)
        combination = None
        if declared.sets or obj.keywords:  # only the combinations objects use
            try:
                combination = declared.resolve(obj.keywords)
            except KeywordError as error:
                raise CompileError(Diagnostic.error(
                    str(error), TomlFile(scene_path, "scene file").at(
                        "keywords", obj.keywords_at))) from None
        key = (obj.surface, combination)
        if key not in render_types:
            checked = check(obj.surface, include_dirs=include_dirs, defines=dict(defines),
                            template_dirs=options.template_dirs, keywords=combination or ())
            render_types[key] = render_state(checked.unit)[0].type
        pairs = by_surface.setdefault(key, [])
        for pass_name in scene.passes_for(render_types[key], obj):
            if (pass_name, obj.mesh) not in pairs:
                pairs.append((pass_name, obj.mesh))
    return [Request(surface, (), (), False, tuple(pairs), include_dirs, defines, combination)
            for (surface, combination), pairs in by_surface.items()]


def build(paths: Sequence[str | Path], options: BuildOptions,
          requests: Sequence[Request] | None = None, extra_inputs: Sequence[Path] = ()
          ) -> BuildResult:
    """Build under the output's lock: a second build of the same manifest waits."""
    with exclusive(options.manifest_path, options.wait, sys.stderr.write, CANCELLED.is_set):
        return _build(paths, options, requests, extra_inputs)


def _build(paths: Sequence[str | Path], options: BuildOptions,
           requests: Sequence[Request] | None, extra_inputs: Sequence[Path]) -> BuildResult:
    start = time.perf_counter()
    result = BuildResult()
    requests = list(requests) if requests is not None else requests_for(paths, options)
    cache = Cache(options.cache_dir or options.out / ".shadergen-cache")
    with _without_gc():
        state = BuildState.load(cache.folder if options.use_cache else None,
                                options.manifest_path)
    roots = [*options.template_dirs, data_dir("templates")]
    templates = tree_hash(roots, state.index.file_hash)
    result.inputs |= {str(p) for root in roots if root.is_dir()
                      for p in sorted(root.rglob("*")) if p.is_file()}
    result.inputs |= {str(p) for p in extra_inputs}
    workers = options.jobs or os.cpu_count() or 1
    with _without_gc():
        misses = _from_cache_or_misses(requests, options, cache, templates, result, state)
    _stop_if_cancelled(None)
    generated = _generate_all([request for request, _, _ in misses], options, workers)
    # glslang runs in a thread pool; results are collected in request order, so the
    # output is the same for any -j.  At most `window` surfaces wait for glslang, so a
    # large build holds a few surfaces' texts at a time, not all of them (with -j1, none:
    # generation and validation take turns, as they always did).
    window = workers - 1
    with tempfile.TemporaryDirectory(prefix="shadergen-validate-") as folder, \
            ThreadPoolExecutor(max_workers=workers) as pool:
        pending: deque[_Pending] = deque()
        reported: set[int] = set()
        for number, ((request, name, request_key), outcome) in enumerate(
                zip(misses, generated, strict=True), start=1):
            _stop_if_cancelled(pool)
            if options.progress:
                _progress(number, len(misses), name)
            job = _assemble(request, name, request_key, outcome, options, result, pool,
                            Path(folder), state)
            if job is not None:
                pending.append(job)
            while pending and (len(pending) > window or pending[0].done()):
                _finish(pending.popleft(), options, cache, result, reported)
        while pending:
            _stop_if_cancelled(pool)
            _finish(pending.popleft(), options, cache, result, reported)
    if options.progress:
        sys.stderr.write("\r\033[K")
    _stop_if_cancelled(None)
    failed = result.has_errors or bool(result.internal_errors)
    with _without_gc():
        _place(result, options, state, write_manifest=not failed)
        if not failed:
            state.index.prune()
        state.save()
    result.seconds = time.perf_counter() - start
    return result


@contextmanager
def _without_gc() -> Iterator[None]:
    """No cycle collection while bookkeeping builds many small, acyclic containers (a
    large project's records): the collector would rescan them all, again and again."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _stop_if_cancelled(pool: ThreadPoolExecutor | None) -> None:
    if CANCELLED.is_set():
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
        raise KeyboardInterrupt


def _request_key(request: Request, options: BuildOptions, templates: str) -> str:
    return combine(__version__, str(request.path), request.passes, request.meshes,
                   request.explicit, request.pairs, request.include_dirs, request.defines,
                   *(() if request.keywords is None else (request.keywords,)),
                   [str(d) for d in options.template_dirs], options.prune,
                   options.stable_cbuffers, options.validate, options.targets, templates)


@dataclass
class _Pending:
    """A surface generated but not yet validated: its variants and glslang's futures."""

    request_key: str
    built: list[BuiltVariant]
    inputs: dict[str, str]
    checks: list[tuple[str, Path, Future]]

    def done(self) -> bool:
        """glslang has judged every shader: finishing it now would not wait."""
        return all(future.done() for _, _, future in self.checks)


def _from_cache_or_misses(requests: Sequence[Request], options: BuildOptions, cache: Cache,
                          templates: str, result: BuildResult, state: BuildState
                          ) -> list[tuple[Request, str, str]]:
    """Take what the cache has; return (request, surface name, key) for what it has not."""
    seen: dict[str, Path] = {}
    misses = []
    for request in requests:
        name = request.name
        if name in seen:
            result.diagnostics.append(Diagnostic.error(
                f"'{request.path}' and '{seen[name]}' would both write {options.out / name}/"))
            continue
        seen[name] = request.path
        if not request.path.is_file():
            result.diagnostics.append(Diagnostic.error(f"no such file: '{request.path}'"))
            continue
        request_key = _request_key(request, options, templates)
        cached = _from_cache(cache, request_key, state, options) if options.use_cache \
            else None
        if cached is None:
            misses.append((request, name, request_key))
            continue
        result.variants += cached
        result.cached += len(cached)
        for variant in cached:
            result.inputs |= set(variant.inputs)
    return misses


def _assemble(request: Request, name: str, request_key: str, outcome: _Generated,
              options: BuildOptions, result: BuildResult, pool: ThreadPoolExecutor,
              folder: Path, state: BuildState) -> _Pending | None:
    """Key the generated variants and submit their shaders to glslang."""
    result.diagnostics += outcome.diagnostics
    result.internal_errors += outcome.internal_errors
    if outcome.variants is None:
        result.failed += 1
        return None
    inputs = {f: state.index.file_hash(Path(f)) or "" for f in outcome.files_read}
    result.inputs |= set(inputs)
    inputs_hash = combine(sorted(inputs.items()))
    built = []
    shaders: dict[str, tuple[str, str]] = {}
    for pass_name, mesh, files, programs in outcome.variants:
        key = combine(request_key, inputs_hash, pass_name, mesh)
        built.append(BuiltVariant(name, pass_name, mesh, key, files, inputs,
                                  str(request.path), dict(request.defines)))
        shaders.update(programs)
    checks = (_submit_validation(built, shaders, folder / name, pool) if options.validate
              else [])
    return _Pending(request_key, built, inputs, checks)


def _finish(job: _Pending, options: BuildOptions, cache: Cache, result: BuildResult,
            reported: set[int]) -> None:
    """Collect glslang's verdicts; store the surface in the cache only when all passed.

    A shader shared by several variants was compiled once: its problems are reported once.
    """
    ok = True
    for surface, path, future in job.checks:
        outcome = future.result()
        if outcome.ok:
            continue
        ok = False
        if id(future) in reported:
            continue
        reported.add(id(future))
        if outcome.internal_errors:
            kept = options.out / surface / path.name
            kept.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(path, kept)
            result.internal_errors += [f"{e}\n  generated file kept at {kept}"
                                       for e in outcome.internal_errors]
        result.diagnostics += outcome.user_errors
    if not ok:
        result.failed += 1
        return
    if options.use_cache:
        for variant in job.built:
            cache.store(variant.key, variant.texts())
            variant.files, variant.loader = None, _loader(cache, variant.key)  # reread later
        cache.record(job.request_key, job.inputs,
                     [[v.surface, v.pass_name, v.mesh, v.key, v.source, v.defines]
                      for v in job.built])
    result.variants += job.built
    result.built += len(job.built)


def _from_cache(cache: Cache, request_key: str, state: BuildState, options: BuildOptions
                ) -> list[BuiltVariant] | None:
    """The surface's variants when its inputs are unchanged and every entry is sound.

    A variant placed last time whose outputs are still intact is not even loaded
    (its entry only has to exist): placing it again would write nothing.
    """
    found = cache.fingerprint(request_key, state.index.file_hash)
    if found is None:
        return None
    inputs, produced = found
    out = []
    folder = os.path.abspath(options.out) + os.sep
    try:
        for surface, pass_name, mesh, key, source, defines in produced:
            if not (_intact(state, key, folder) and cache.has(key)) and \
                    cache.load(key) is None:  # checked now, read again when placed
                return None
            out.append(BuiltVariant(surface, pass_name, mesh, key, None, inputs,
                                    source, defines, _loader(cache, key)))
    except (TypeError, ValueError):
        return None
    return out


def _loader(cache: Cache, key: str) -> Callable[[], dict[str, str] | None]:
    def load() -> dict[str, str] | None:
        entry = cache.load(key)
        return entry.files if entry is not None else None
    return load


def _intact(state: BuildState, key: str, folder: str) -> bool:
    """Every file the variant's last placement wrote (under `folder`, absolute, ending in
    a separator) still holds what it wrote."""
    placed = state.placed.get(key)
    if placed is None:
        return False
    try:
        return all(state.index.matches(folder + name, digest) for name, digest in placed["wrote"])
    except (TypeError, ValueError, KeyError):
        return False


@dataclass
class _Generated:
    """One surface's generation, in plain data (it may come back from a worker process)."""

    # (pass, mesh, files, shader file -> (language, stage)); None: failed
    variants: list[tuple[str, str, dict[str, str], dict[str, tuple[str, str]]]] | None
    files_read: list[str] = field(default_factory=list)
    diagnostics: list[Diagnostic] = field(default_factory=list)
    internal_errors: list[str] = field(default_factory=list)


def _generate_all(requests: list[Request], options: BuildOptions,
                  workers: int) -> Iterator[_Generated]:
    """Generate the surfaces the cache lacks, in order: in forked worker processes when
    there are several and -j allows (they inherit the loaded compiler), else here.

    At most a few surfaces per worker are queued ahead of the consumer, so the
    results waiting in memory do not grow with the number of surfaces.
    """
    if workers > 1 and len(requests) > 1 and "fork" in multiprocessing.get_all_start_methods():
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=min(workers, len(requests)), mp_context=context,
                                 initializer=_exit_with, initargs=(os.getpid(),)) as pool:
            queued: deque[Future] = deque()
            upcoming = iter(requests)
            for request in upcoming:
                queued.append(pool.submit(_generate, request, options))
                if len(queued) >= 2 * workers:
                    break
            try:
                while queued:
                    if CANCELLED.is_set():
                        raise KeyboardInterrupt
                    outcome = queued.popleft().result()
                    following = next(upcoming, None)
                    if following is not None:
                        queued.append(pool.submit(_generate, following, options))
                    yield outcome
            except (KeyboardInterrupt, GeneratorExit):  # stopped early: do not wait
                pool.shutdown(wait=False, cancel_futures=True)
                raise
        return
    for request in requests:
        yield _generate(request, options)


def _exit_with(parent: int) -> None:
    """In a worker: exit when the build that forked it is gone (killed builds must not
    leave workers behind, waiting forever on a queue that nobody feeds)."""
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="shadergen-parent-watch", daemon=True).start()


def _generate(request: Request, options: BuildOptions) -> _Generated:
    from shadergen.codegen.emit import TemplateError
    from shadergen.codegen.glsl.printer import GlslError
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import default_passes, discover_passes

    try:
        found = discover_passes(options.template_dirs, on_request=True)
    except CompileError as error:
        return _Generated(None, diagnostics=error.diagnostics)
    names = request.passes or tuple(default_passes(found))
    unknown = [p for p in names if p not in found] + [
        p for p, _ in request.pairs if p not in found]
    if unknown:
        return _Generated(None, diagnostics=[Diagnostic.error(
            f"unknown pass '{unknown[0]}'; known passes: {', '.join(found)}")])
    bad_mesh = [m for m in request.meshes if m not in MESH_TYPES]
    if bad_mesh:
        return _Generated(None, diagnostics=[Diagnostic.error(
            f"unknown mesh type '{bad_mesh[0]}'; known: {', '.join(MESH_TYPES)}")])
    try:
        variants, diagnostics, files_read = generate_with_inputs(
            request.path, [found[n] for n in names] if not request.pairs else
            list(found.values()), request.meshes, request.include_dirs,
            dict(request.defines), options.template_dirs, request.explicit, options.prune,
            options.stable_cbuffers, request.pairs, targets=options.targets,
            keywords=request.keywords)
    except CompileError as error:
        return _Generated(None, diagnostics=error.diagnostics)
    except (TemplateError, GlslError) as error:
        return _Generated(None, internal_errors=[f"{request.path}: {error}"])
    if any(d.severity.value == "error" for d in diagnostics):
        return _Generated(None, list(files_read), diagnostics)
    out = []
    for v in variants:
        shaders = {s.filename: s for s in v.stages if s.language in options.targets}
        files = {n: text for n, text in v.files.items()
                 if n in shaders or not any(n == s.filename for s in v.stages)}
        out.append((v.pass_name, v.mesh, files,
                    {n: (s.language, s.stage) for n, s in shaders.items()}))
    return _Generated(out, list(files_read), diagnostics)


def _submit_validation(built: list[BuiltVariant], shaders: dict[str, tuple[str, str]],
                       folder: Path, pool: ThreadPoolExecutor) -> list[tuple[str, Path, Future]]:
    """Write one surface's shaders to a temporary folder and queue each on its backend's
    compiler (`shaders`: file name -> (language, stage)).

    A failure in the user's code becomes an input error; any other an internal
    error, with the shader kept under OUT/<surface>/ for inspection (`_finish`).
    """
    from shadergen.codegen.stages import BY_NAME
    from shadergen.codegen.targets import TARGETS

    folder.mkdir(parents=True, exist_ok=True)
    checks = []
    compiled: dict[str, tuple[Path, Future]] = {}  # one compiler run per distinct program
    for variant in built:
        for filename, text in variant.files.items():
            if filename not in shaders:
                continue
            language, stage = shaders[filename]
            program = language + program_hash(text)
            if program not in compiled:
                path = folder / filename
                path.write_text(text, encoding="utf-8", newline="\n")
                backend = TARGETS[language].backend()
                compiled[program] = (path, pool.submit(backend.validate, path, BY_NAME[stage]))
            checks.append((variant.surface, *compiled[program]))
    return checks


# ---------------------------------------------------------------- writing the outputs


def variant_order(surface: str, pass_name: str, mesh: str) -> tuple:
    """The manifest's order; the static variant comes first and owns a program it shares."""
    rank = MESH_TYPE_NAMES.index(mesh) if mesh in MESH_TYPE_NAMES else 99
    return (surface, pass_name, rank, mesh)


def _place(result: BuildResult, options: BuildOptions, state: BuildState,
           write_manifest: bool) -> None:
    """Share identical programs, write changed files, drop stale ones, then the manifest.

    A variant placed before with the same owners for its programs keeps its
    recorded reflection hash: nothing is decoded or encoded, and a file whose stat
    data (or else content) shows that hash is not touched.
    """
    out = options.out
    folder = os.path.abspath(out) + os.sep
    owners: dict[str, str] = {}
    outputs: set[str] = set()
    placed: dict[str, dict] = {}
    manifest_variants = []
    for variant in sorted(result.variants,
                          key=lambda v: variant_order(v.surface, v.pass_name, v.mesh)):
        try:
            record, files, stages = _placement(variant, owners, state.placed.get(variant.key),
                                               result)
            # a program's owner is final once met in this order: write as we go, then let
            # the texts go (they are in the cache), so memory does not grow with the build
            for relative, (digest, text_of) in files.items():
                if not state.index.matches(folder + relative, digest):
                    path = out / relative
                    write_atomically(path, text_of())
                    state.index.remember(path, digest)
                    result.written.append(path)
        except _Damaged:
            result.diagnostics.append(Diagnostic.error(
                f"the cache entry of {variant.surface} ({variant.pass_name}, {variant.mesh}) "
                "was damaged during the build; it is discarded: run the build again"))
            write_manifest = False
            continue
        if variant.loader is not None:
            variant.files = None
        placed[variant.key] = record
        outputs.update(files)
        manifest_variants.append({
            "key": variant.key, "surface": variant.surface, "source": variant.source,
            "pass": variant.pass_name, "mesh": variant.mesh, "defines": variant.defines,
            "inputs": dict(sorted(variant.inputs.items())),
            "reflection": f"{variant.surface}/{variant.pass_name}.{variant.mesh}.json",
            **stages,
        })
    state.placed = placed
    result.written.sort()
    if not write_manifest:
        return
    _stop_if_cancelled(None)  # Ctrl-C while placing: no manifest
    manifest = {"format": MANIFEST_FORMAT, "shadergen": __version__,
                "variants": manifest_variants,
                "files": sorted(outputs)}
    fingerprint = text_hash("\n".join(
        [MANIFEST_FORMAT, __version__, *(f"{v['key']} {' '.join(placed[v['key']]['owners'])}"
                                         for v in manifest_variants)]))
    _write_manifest(options.manifest_path, manifest, fingerprint, out, outputs, state, result)


def _write_manifest(path: Path, manifest: dict, data: str, out: Path, outputs: set[str],
                    state: BuildState, result: BuildResult) -> None:
    """Drop outputs of earlier builds that nothing produces now, then write the manifest;
    both only when its data changed.  `data` fingerprints the data without encoding it:
    a variant's key fixes its entry but for the files owning its programs."""
    if len(state.manifest) == 2 and state.manifest[0] == data and \
            state.index.matches(path, state.manifest[1]):
        return
    for relative in sorted(previous_outputs(path) - outputs):
        (out / relative).unlink(missing_ok=True)
    text = json.dumps(manifest, indent=2) + "\n"
    if not same_text(path, text):
        write_atomically(path, text)
        result.written.append(path)
    digest = text_hash(text)
    state.index.remember(path, digest)
    state.manifest = [data, digest]


def _placement(variant: BuiltVariant, owners: dict[str, str], previous: dict | None,
               result: BuildResult
               ) -> tuple[dict, dict[str, tuple[str, Callable[[], str]]], dict[str, str | None]]:
    """One variant's placement record, the files it owns (hash, text) and its stages."""
    reflection_name = f"{variant.pass_name}.{variant.mesh}.json"
    programs = None
    if isinstance(previous, dict) and isinstance(previous.get("programs"), list) and \
            isinstance(previous.get("stages"), list):
        programs = previous["programs"]
        names = previous["stages"]
    if programs is None or not all(isinstance(p, list) and len(p) == 5 for p in programs):
        previous = None
        reflection = json.loads(variant.texts()[reflection_name])
        programs = _programs(reflection, variant.texts())
        names = list(reflection["stages"])
    stages: dict[str, str | None] = dict.fromkeys(names)
    chosen = []
    files: dict[str, tuple[str, Callable[[], str]]] = {}
    for _, stage_name, own, key, digest in programs:
        owner = owners.setdefault(key, own)
        result.programs.setdefault(key, []).append(own)
        chosen.append(owner)
        if owner == own:
            files[own] = (digest, lambda own=own: variant.texts()[own.split("/", 1)[1]])
        stages[stage_name] = stages.get(stage_name) or owner  # the manifest names HLSL first
    if previous is not None and previous.get("owners") == chosen and \
            isinstance(previous.get("reflection"), str):
        digest = previous["reflection"]
        files[f"{variant.surface}/{reflection_name}"] = (
            digest, lambda: _reflection(variant, reflection_name, programs, chosen))
    else:
        text = _reflection(variant, reflection_name, programs, chosen)
        digest = text_hash(text)
        files[f"{variant.surface}/{reflection_name}"] = (digest, lambda: text)
    record = {"programs": [list(p) for p in programs] if previous is None else programs,
              "stages": names, "owners": chosen,
              "reflection": digest, "wrote": [[name, d] for name, (d, _) in files.items()]}
    return record, files, stages


def _stage_entries(reflection: dict) -> list[tuple[str, str, dict | None]]:
    """(language, stage, the reflection's entry for that shader), in TARGETS order."""
    return [(language, stage_name, entry) for language in TARGETS
            for stage_name, entry in TARGETS[language].stage_files(reflection).items()]


def _programs(reflection: dict, files: dict[str, str]) -> list[tuple[str, str, str, str, str]]:
    """(language, stage, own file, program key, file hash) of each shader the variant has."""
    programs = []
    for language, stage_name, entry in _stage_entries(reflection):
        text = files.get(entry["file"].split("/", 1)[1]) if entry else None
        if text is None:  # no such stage, or its language was not asked for
            continue
        programs.append((language, stage_name, entry["file"], language + program_hash(text),
                         text_hash(text)))
    return programs


def _reflection(variant: BuiltVariant, reflection_name: str,
                programs: list[tuple[str, str, str, str, str]], chosen: list[str]) -> str:
    """The reflection as written: each shader named by the file that owns its program."""
    reflection = json.loads(variant.texts()[reflection_name])
    entries = {(language, stage): entry for language, stage, entry in _stage_entries(reflection)}
    for (language, stage_name, *_), owner in zip(programs, chosen, strict=True):
        entries[(language, stage_name)]["file"] = owner
    return json.dumps(reflection, indent=2) + "\n"


def previous_outputs(path: Path) -> set[str]:
    try:
        data = json.loads(path.read_text())
        return {f for f in data.get("files", []) if isinstance(f, str) and ".." not in f}
    except (OSError, ValueError, AttributeError):
        return set()


def same_text(path: Path, text: str) -> bool:
    try:
        return path.read_bytes() == text.encode("utf-8")
    except OSError:
        return False


def write_depfile(path: Path, target: Path, inputs: set[str]) -> None:
    """Make/Ninja depfile: `target: inputs...`, spaces and `$`/`#` escaped."""
    def escape(name: str) -> str:
        return name.replace("\\", "/").replace(" ", "\\ ").replace("#", "\\#").replace(
            "$", "$$")

    lines = [f"{escape(str(target))}:"] + [f" {escape(i)}" for i in sorted(inputs)]
    write_atomically(path, " \\\n".join(lines) + "\n")


def _progress(number: int, total: int, name: str) -> None:
    width = 24
    filled = width * number // max(total, 1)
    sys.stderr.write(f"\r\033[K[{'#' * filled}{'.' * (width - filled)}] {number}/{total} "
                     f"{name}")
    sys.stderr.flush()
