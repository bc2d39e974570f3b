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
(`lock.py`); the state of its last run (`state.py`: per surface, a stat index and
each variant's placement) lets an unchanged variant cost a few `stat` calls.
Placing the outputs and the manifest is `place.py`'s job.

The path that finds everything in the cache imports nothing of the compiler.
"""

from __future__ import annotations

import dataclasses
import gc
import itertools
import os
import shutil
import sys
import tempfile
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import suppress
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from shadergen.build.cache import Cache
from shadergen.build.lock import exclusive
from shadergen.build.manifest import MANIFEST, MANIFEST_FORMAT  # noqa: F401 (the build's names)
from shadergen.build.place import Placing, place
from shadergen.build.state import BuildState, SurfaceState
from shadergen.build.variant import BuiltVariant
from shadergen.semantics.keywords import suffix as keyword_suffix
from shadergen.util.atomic import write_atomically
from shadergen.util.cancel import CANCELLED
from shadergen.util.collector import collector_paused
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.hashing import StatIndex, combine, program_hash, tree_hash
from shadergen.util.naming import MESH_TYPE_NAMES, surface_name
from shadergen.util.resources import data_dir
from shadergen.util.version import __version__

if TYPE_CHECKING:  # loaded where surfaces are generated: a no-op build starts no pool
    from concurrent.futures import Future, ThreadPoolExecutor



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
class BuildResult:
    diagnostics: list[Diagnostic] = field(default_factory=list)
    internal_errors: list[str] = field(default_factory=list)
    written: int = 0                  # files written (the manifest included)
    variants: int = 0
    built: int = 0
    cached: int = 0
    failed: int = 0
    programs: dict[str, list[str]] = field(default_factory=dict)  # shared: hash -> files
    inputs: set[str] = field(default_factory=set)
    seconds: float = 0.0

    @property
    def has_errors(self) -> bool:
        return any(d.severity.value == "error" for d in self.diagnostics)

    @property
    def shared(self) -> int:
        return sum(len(files) - 1 for files in self.programs.values())

    def summary(self) -> str:
        return (f"shadergen: {self.variants} variants: {self.built} built, "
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


def requests_for(paths: Sequence[str | Path], options: BuildOptions,
                 state: BuildState | None = None) -> list[Request]:
    """One request per surface, or per keyword combination of a surface with Keywords
    (`state`: the build's, which recalls the Keywords blocks of files unchanged)."""
    from shadergen.build.scene import surface_keywords

    out = []
    for p in paths:
        request = Request(Path(p), tuple(options.passes),
                          tuple(options.meshes or MESH_TYPE_NAMES), bool(options.passes), (),
                          tuple(str(d) for d in options.include_dirs),
                          tuple(sorted(options.defines.items())))
        found = surface_keywords(Path(p)) if state is None else \
            state.declared_keywords(Path(p), surface_keywords)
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
    from shadergen.semantics.keywords import KeywordError
    from shadergen.semantics.material_params import render_state
    from shadergen.util.toml_file import TomlFile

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
    cache = Cache(options.cache_dir or options.out / ".shadergen-cache")
    with collector_paused():
        state = BuildState.load(cache.folder if options.use_cache else None,
                                options.manifest_path)
    requests = list(requests) if requests is not None else requests_for(paths, options, state)
    roots = [*options.template_dirs, data_dir("templates")]
    templates = tree_hash(roots, state.index.file_hash)
    result.inputs |= {str(p) for root in roots if root.is_dir()
                      for p in sorted(root.rglob("*")) if p.is_file()}
    result.inputs |= {str(p) for p in extra_inputs}
    workers = options.jobs or os.cpu_count() or 1
    with collector_paused():
        to_place: dict[str, Placing] = {}
        misses = _from_cache_or_misses(requests, options, cache, templates, result, state,
                                       to_place)
    _stop_if_cancelled(None)
    if misses:
        _build_misses(misses, options, cache, result, state, to_place, workers)
    if options.progress:
        sys.stderr.write("\r\033[K")
    _stop_if_cancelled(None)
    failed = result.has_errors or bool(result.internal_errors)
    with collector_paused():
        place(list(to_place.values()), options.out, options.manifest_path, state, result,
              not failed, lambda: _stop_if_cancelled(None))
        if not failed:
            state.index.prune()
        state.save()
    result.seconds = time.perf_counter() - start
    return result


def _build_misses(misses: list[tuple[Request, str, str]], options: BuildOptions, cache: Cache,
                  result: BuildResult, state: BuildState, to_place: dict[str, Placing],
                  workers: int) -> None:
    """Generate and validate the surfaces the cache lacks, into `to_place`."""
    from concurrent.futures import ThreadPoolExecutor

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
                _finish(pending.popleft(), options, cache, result, reported, to_place)
        while pending:
            _stop_if_cancelled(pool)
            _finish(pending.popleft(), options, cache, result, reported, to_place)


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

    name: str
    request_key: str
    built: list[BuiltVariant]
    inputs: dict[str, str]
    checks: list[tuple[str, Path, Future]]

    def done(self) -> bool:
        """glslang has judged every shader: finishing it now would not wait."""
        return all(future.done() for _, _, future in self.checks)


# Parts the lookup loaded that wait for their placement, at most (a build that finds
# many surfaces touched but unchanged loads the others again, so memory stays flat)
HELD_PARTS = 64


def _from_cache_or_misses(requests: Sequence[Request], options: BuildOptions, cache: Cache,
                          templates: str, result: BuildResult, state: BuildState,
                          to_place: dict[str, Placing]) -> list[tuple[Request, str, str]]:
    """Take what the cache has (into `to_place`: its variants read again from its record
    when placed); return (request, surface name, key) for what it has not.

    A surface whose stamp still holds (state.py) is decided by one stat loop; the
    others are looked up through their part, which is then kept for placing them.
    """
    seen: dict[str, Path] = {}
    misses = []
    folder = os.path.abspath(options.out) + os.sep
    held = 0
    for request in requests:
        name = request.name
        if name in seen:
            result.diagnostics.append(Diagnostic.error(
                f"'{request.path}' and '{seen[name]}' would both write {options.out / name}/"))
            continue
        seen[name] = request.path
        request_key = _request_key(request, options, templates)
        stamp = state.unchanged(name, request_key, folder) if options.use_cache else None
        if stamp is not None:
            to_place[name] = Placing(name, _variants_of(cache, request_key, False), stamp=stamp)
            result.variants += stamp.variants
            result.cached += stamp.variants
            result.inputs.update(stamp.inputs)
            continue
        if not request.path.is_file():
            result.diagnostics.append(Diagnostic.error(f"no such file: '{request.path}'"))
            continue
        part = state.part(name) if options.use_cache else None
        cached = _from_cache(cache, request_key, part, options) if part is not None else None
        if cached is None:
            misses.append((request, name, request_key))
            continue
        held += 1
        to_place[name] = Placing(name, _variants_of(cache, request_key, False),
                                 part if held <= HELD_PARTS else None)
        result.variants += len(cached)
        result.cached += len(cached)
        if cached:
            result.inputs |= set(cached[0].inputs)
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
    hasher = StatIndex(memo=state.index.memo).file_hash  # what the cache lookup hashed, kept
    inputs = {f: hasher(Path(f)) or "" for f in outcome.files_read}
    result.inputs |= set(inputs)
    inputs_hash = combine(sorted(inputs.items()))
    built = []
    shaders: dict[str, tuple[str, str]] = {}
    for pass_name, mesh, files, programs in outcome.variants:
        key = combine(request_key, inputs_hash, pass_name, mesh)
        built.append(BuiltVariant(name, pass_name, mesh, key, files, inputs,
                                  str(request.path), dict(request.defines),
                                  request_key=request_key))
        shaders.update(programs)
    checks = (_submit_validation(built, shaders, folder / name, pool) if options.validate
              else [])
    return _Pending(name, request_key, built, inputs, checks)


def _finish(job: _Pending, options: BuildOptions, cache: Cache, result: BuildResult,
            reported: set[int], to_place: dict[str, Placing]) -> None:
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
            variant.files, variant.cache = None, cache  # reread later
        cache.record(job.request_key, job.inputs, [v.produced() for v in job.built])
    to_place[job.name] = Placing(job.name, _variants_of(
        cache, job.request_key, True if options.use_cache else job.built))
    result.variants += len(job.built)
    result.built += len(job.built)


def _variants_of(cache: Cache, request_key: str, held: list[BuiltVariant] | bool
                 ) -> Callable[[SurfaceState], list[BuiltVariant] | None]:
    """How `place` gets a surface's variants: those `held` (a build without a cache), or
    from the surface's record — the cache's when `held` is True (just built: the part's
    copy is the last build's), else the part's copy if it has one; None: it is gone."""
    def variants(part: SurfaceState) -> list[BuiltVariant] | None:
        if not isinstance(held, bool):
            return held
        found = (None if held else part.known(request_key)) or cache.recorded(request_key)
        if found is None:
            return None
        inputs, produced = found
        return [BuiltVariant(surface, pass_name, mesh, key, None, inputs, source, defines,
                             cache, request_key)
                for surface, pass_name, mesh, key, source, defines in produced]
    return variants


def _from_cache(cache: Cache, request_key: str, part: SurfaceState, options: BuildOptions
                ) -> list[BuiltVariant] | None:
    """The surface's variants when its inputs are unchanged and every entry is sound.

    A variant placed last time whose outputs are still intact is not even loaded
    (its entry only has to exist): placing it again would write nothing.
    """
    found = cache.fingerprint(request_key, part.index.file_hash, part.known(request_key))
    if found is None:
        return None
    inputs, produced = found
    out = []
    folder = os.path.abspath(options.out) + os.sep
    try:
        for surface, pass_name, mesh, key, source, defines in produced:
            if not (_intact(part, key, folder) and cache.has(key)) and \
                    cache.load(key) is None:  # checked now, read again when placed
                return None
            out.append(BuiltVariant(surface, pass_name, mesh, key, None, inputs,
                                    source, defines, cache, request_key))
    except (TypeError, ValueError):
        return None
    return out


def _intact(part: SurfaceState, key: str, folder: str) -> bool:
    """Every file the variant's last placement wrote (under `folder`, absolute, ending in
    a separator) still holds what it wrote."""
    placed = part.placed.get(key)
    if placed is None:
        return False
    try:
        return all(part.index.matches(folder + name, digest) for name, digest in placed["wrote"])
    except (TypeError, ValueError, KeyError):
        return False


@dataclass
class _Generated:
    """One surface's generation, in plain data (it may come back from a worker process)."""

    # (pass, mesh, files (SPIR-V ones as bytes), shader file -> (language, stage)); None: failed
    variants: list[tuple[str, str, dict[str, str | bytes], dict[str, tuple[str, str]]]] | None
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
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    if workers > 1 and len(requests) > 1 and "fork" in multiprocessing.get_all_start_methods():
        _warm_up(options)
        context = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=min(workers, len(requests)), mp_context=context,
                                 initializer=_exit_with, initargs=(os.getpid(),)) as pool:
            queued: deque[Future] = deque()
            upcoming = iter(requests)
            for request in upcoming:
                queued.append(pool.submit(_generate_in_worker, request, options))
                if len(queued) >= 2 * workers:
                    break
            try:
                while queued:
                    if CANCELLED.is_set():
                        raise KeyboardInterrupt
                    outcome = queued.popleft().result()
                    following = next(upcoming, None)
                    if following is not None:
                        queued.append(pool.submit(_generate_in_worker, following, options))
                    yield outcome
            except (KeyboardInterrupt, GeneratorExit):  # stopped early: do not wait
                pool.shutdown(wait=False, cancel_futures=True)
                raise
        return
    for request in requests:
        yield _generate(request, options)


def _warm_up(options: BuildOptions) -> None:
    """Before forking: load the parser's tables and parse the engine include (and the
    passes' resources) here, once, so that every worker inherits them parsed instead of
    parsing them again (each is per process: lru caches)."""
    from shadergen.frontend.parser import parse_text
    from shadergen.semantics.surface import engine_include

    parse_text("float warm_up;", None)
    with suppress(CompileError):  # a bad pass resource file: each worker reports it
        engine_include(tuple(options.template_dirs))


def _exit_with(parent: int) -> None:
    """In a worker: exit when the build that forked it is gone (killed builds must not
    leave workers behind, waiting forever on a queue that nobody feeds)."""
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="shadergen-parent-watch", daemon=True).start()


_GENERATED_IN_WORKER = itertools.count(1)  # this worker process's surfaces
COLLECT_EVERY = 8  # surfaces a worker generates between full collections


def _generate_in_worker(request: Request, options: BuildOptions) -> _Generated:
    """`_generate` in a worker process, with a full cycle collection every few surfaces:
    the parser moves every object into the oldest generation (frontend/parser.py), where
    an analysis's garbage cycles wait for full collections that the collector's own
    heuristics then rarely start — a worker's memory grew with every surface (95 MiB
    after 100 surfaces) without this; one collection costs ~15-20 ms."""
    outcome = _generate(request, options)
    if next(_GENERATED_IN_WORKER) % COLLECT_EVERY == 0:
        gc.collect()
    return outcome


def _generate(request: Request, options: BuildOptions) -> _Generated:
    from shadergen.codegen.emit import TemplateError
    from shadergen.codegen.glsl.printer import GlslError
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import default_passes, discover_passes
    from shadergen.codegen.spirv.backend import SpirvError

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
    except (TemplateError, GlslError, SpirvError) as error:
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
                if isinstance(text, bytes):  # a binary target's module (SPIR-V)
                    path.write_bytes(text)
                else:
                    path.write_text(text, encoding="utf-8", newline="\n")
                backend = TARGETS[language].backend()
                compiled[program] = (path, pool.submit(backend.validate, path, BY_NAME[stage]))
            checks.append((variant.surface, *compiled[program]))
    return checks


# ---------------------------------------------------------------- build-system files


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
