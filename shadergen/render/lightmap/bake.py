"""A whole bake: photons, the texels' density estimates, the final gather, the fp16 maps.

Each of the three phases is split into independent tasks (photon chunks, texel
tiles) submitted to a `concurrent.futures.Executor`: `InlineExecutor` for one
job, a `ProcessPoolExecutor` locally, or a cluster's executor (Dask's
`Client.get_executor()`).  Tasks read their inputs from files in a work folder
(the scene, the texels, the photons, the irradiance cache) that each worker
loads once, so a task message is a few numbers and the work folder must be
visible to every worker (a shared filesystem on a cluster).  Random numbers are
seeded per chunk and tile, so the result does not depend on the executor or the
number of jobs.
"""

from __future__ import annotations

import os
import pickle
import shutil
import tempfile
import time
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, Future, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from shadergen.render.lightmap import sh
from shadergen.render.lightmap.gather import IrradianceCache, density, gather
from shadergen.render.lightmap.photons import Emitter, PhotonMap, Photons, plan, trace
from shadergen.render.lightmap.raster import dilate, rasterize
from shadergen.render.lightmap.scene import BakeScene
from shadergen.render.lightmap.texels import Texels, chart_uvs, place
from shadergen.render.truth.raytrace import RayScene

Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class BakeSettings:
    resolution: int = 128        # texels per side of every chart's lightmap
    photons: int = 1_000_000     # photons emitted (all lights together)
    gather: int = 256            # final gather rays per texel
    nearest: int = 64            # photons per density estimate
    sampling: str = "uniform"    # gather directions: uniform | cosine (README)
    seed: int = 1
    tile: int = 2048             # texels per task
    chunks: int = 8              # photon-tracing tasks
    dilation: int = 2            # texels grown around every chart
    texels: str = "cpu"          # who rasterized the texels: cpu (raster.py) | gpu (gpu.py)


@dataclass
class BakeResult:
    scene: BakeScene
    texels: Texels
    settings: BakeSettings
    coefficients: np.ndarray     # (X, 3, 4) float64: the covered texels, as gathered
    maps: np.ndarray             # (C, R, R, 3, 4) float16: dilated, clamped, finite
    stats: dict[str, Any] = field(default_factory=dict)


class InlineExecutor(Executor):
    """Runs each task at submit, in this process: one job, no pickling."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as error:
            future.set_exception(error)
        return future


def process_executor(jobs: int) -> Executor:
    if jobs <= 1:
        return InlineExecutor()
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=jobs)


def bake(scene: BakeScene, settings: BakeSettings, executor: Executor | None = None,
         progress: Progress | None = None, work_dir: Path | None = None,
         texels: Texels | None = None) -> BakeResult:
    """Bake the scene's indirect light into L1 SH per texel through `executor`; `texels`
    rasterized beforehand (the GPU `lightmap` pass, gpu.py) or, without, by raster.py."""
    own_work = work_dir is None
    work = Path(tempfile.mkdtemp(prefix="shadergen-bake-")) if own_work else work_dir
    work.mkdir(parents=True, exist_ok=True)
    phases = _Phases(scene, settings, executor or InlineExecutor(),
                     progress or (lambda phase, done, total: None), work, texels)
    try:
        result = phases.run()
    finally:
        _forget(str(work))
        if own_work:
            shutil.rmtree(work, ignore_errors=True)
        else:
            for name in ("scene.pkl", "photons.npz", "cache.npz"):
                (work / name).unlink(missing_ok=True)
    return result


@dataclass
class _Phases:
    """The bake's phases, each a batch of tasks on the executor; times and CPU recorded."""

    scene: BakeScene
    settings: BakeSettings
    executor: Executor
    report: Progress
    work: Path
    given: Texels | None = None
    timings: dict[str, float] = field(default_factory=dict)
    task_cpu: list[float] = field(default_factory=list)

    def run(self) -> BakeResult:
        own_cpu = time.process_time()
        start = time.perf_counter()
        cover = self._timed("raster_s", self._texels)
        photons, emitters = self._timed("photons_s", self._photons)
        tiles = list(tiles_of(len(cover), self.settings.tile))
        self._timed("density_s", lambda: self._density(cover, tiles))
        coefficients, rejected_samples = self._timed("gather_s", lambda: self._gather(tiles))
        maps, rejected, clamped = _maps(cover, len(self.scene.charts), coefficients,
                                        self.settings.dilation)
        self.timings["bake_s"] = time.perf_counter() - start
        inline = isinstance(self.executor, InlineExecutor)  # its tasks ran in this process
        own = time.process_time() - own_cpu
        self.timings["cpu_s"] = own + (0.0 if inline else sum(self.task_cpu))
        self.timings["serial_cpu_s"] = own - (sum(self.task_cpu) if inline else 0.0)
        stats = {"texels": len(cover), "photons_emitted": sum(e.photons for e in emitters),
                 "photons_stored": len(photons.position), "nonfinite_samples": rejected_samples,
                 "nonfinite_texels": rejected, "clamped_texels": clamped, **self.timings,
                 "settings": asdict(self.settings)}
        return BakeResult(self.scene, cover, self.settings, coefficients, maps, stats)

    def _timed(self, name: str, phase: Callable[[], Any]) -> Any:
        mark = time.perf_counter()
        result = phase()
        self.timings[name] = time.perf_counter() - mark
        return result

    def _tasks(self, phase: str, tasks: list[tuple]) -> list:
        return _run(self.executor, self.report, phase, tasks, self.task_cpu)

    def _texels(self) -> Texels:
        size = self.settings.resolution
        if self.given is not None:
            cover = self.given
        else:
            coverages = self._tasks("raster", [(rasterize, uv, size)
                                               for uv in chart_uvs(self.scene)])
            cover = place(self.scene, size, coverages)
        _save(self.work / "scene.pkl", (self.scene, cover))
        return cover

    def _photons(self) -> tuple[Photons, list[Emitter]]:
        s = self.settings
        emitters = plan(self.scene, s.photons)
        parts = self._tasks("photons", [(_trace_task, str(self.work), emitters, k, s.chunks,
                                         s.seed) for k in range(s.chunks)])
        photons = Photons.join(parts)
        np.savez(self.work / "photons.npz", position=photons.position,
                 direction=photons.direction, power=photons.power)
        return photons, emitters

    def _density(self, cover: Texels, tiles: list[tuple[int, int]]) -> None:
        estimates = self._tasks("density", [(_density_task, str(self.work), a, b,
                                             self.settings.nearest) for a, b in tiles])
        front = np.concatenate([e[0] for e in estimates]) if estimates else np.zeros((0, 3))
        back = np.concatenate([e[1] for e in estimates]) if estimates else np.zeros((0, 3))
        cache = IrradianceCache.build(cover, len(self.scene.charts), front, back,
                                      self.settings.dilation)
        np.savez(self.work / "cache.npz", front=cache.front, back=cache.back,
                 filled=cache.filled)

    def _gather(self, tiles: list[tuple[int, int]]) -> tuple[np.ndarray, int]:
        s = self.settings
        gathered = self._tasks("gather", [(_gather_task, str(self.work), a, b, s.gather, s.seed,
                                           s.sampling) for a, b in tiles])
        if not gathered:
            return np.zeros((0, 3, 4)), 0
        return np.concatenate([g[0] for g in gathered]), sum(g[1] for g in gathered)


def _maps(cover: Texels, charts: int, coefficients: np.ndarray,
          passes: int) -> tuple[np.ndarray, int, int]:
    size = cover.resolution
    full = np.zeros((charts, size, size, 3, 4))
    filled = np.zeros((charts, size, size), bool)
    full[cover.chart, cover.row, cover.col] = coefficients
    filled[cover.chart, cover.row, cover.col] = True
    for c in range(charts):
        full[c], _ = dilate(full[c], filled[c], passes)
    return sh.to_fp16(full)


def _run(executor: Executor, report: Progress, phase: str, tasks: list[tuple],
         cpu: list[float]) -> list:
    """Submit every task, report progress as they finish, return results in task order;
    the CPU seconds the tasks took (in whichever process) are added to `cpu`."""
    futures = {executor.submit(_timed, *task): n for n, task in enumerate(tasks)}
    results: list[Any] = [None] * len(tasks)
    report(phase, 0, len(tasks))
    for done, future in enumerate(as_completed(futures), 1):
        results[futures[future]], seconds = future.result()
        cpu.append(seconds)
        report(phase, done, len(tasks))
    return results


def _timed(function: Callable, *args: Any) -> tuple[Any, float]:
    start = time.process_time()
    result = function(*args)
    return result, time.process_time() - start


# ------------------------------------------------------------------ worker side

_STATE: dict[tuple[str, str], Any] = {}


def _save(path: Path, value: object) -> None:
    with open(path, "wb") as stream:
        pickle.dump(value, stream, protocol=pickle.HIGHEST_PROTOCOL)


def _load(work: str, name: str) -> Any:
    """A work-folder input, loaded once per process and file version."""
    path = Path(work) / name
    stat = os.stat(path)
    key = (work, f"{name}:{stat.st_mtime_ns}:{stat.st_size}")
    if key not in _STATE:
        for old in [k for k in _STATE if k[0] == work and k[1].startswith(name + ":")]:
            del _STATE[old]
        if name == "scene.pkl":
            with open(path, "rb") as stream:
                scene, cover = pickle.load(stream)
            _STATE[key] = (scene, cover, RayScene(scene.triangles))
        elif name == "photons.npz":
            with np.load(path) as data:
                _STATE[key] = Photons(data["position"], data["direction"], data["power"])
        else:
            with np.load(path) as data:
                _STATE[key] = IrradianceCache(data["front"], data["back"], data["filled"])
    return _STATE[key]


def _forget(work: str) -> None:
    for key in [k for k in _STATE if k[0] == work]:
        del _STATE[key]


def _trace_task(work: str, emitters: list[Emitter], chunk: int, chunks: int,
                seed: int) -> Photons:
    scene, _, tracer = _load(work, "scene.pkl")
    return trace(scene, tracer, emitters, chunk, chunks, seed)


def _density_task(work: str, start: int, stop: int, nearest: int) -> tuple[np.ndarray, ...]:
    _, cover, _ = _load(work, "scene.pkl")
    photons = _load(work, "photons.npz")
    key = (work, f"map:{id(photons)}:{nearest}")
    if key not in _STATE:
        _STATE[key] = PhotonMap(photons, nearest)
    return density(_STATE[key], cover.take(slice(start, stop)))


def _gather_task(work: str, start: int, stop: int, rays: int, seed: int,
                 sampling: str) -> tuple[np.ndarray, int]:
    scene, cover, tracer = _load(work, "scene.pkl")
    cache = _load(work, "cache.npz")
    return gather(scene, tracer, cache, cover.take(slice(start, stop)), rays, seed, sampling)


def tiles_of(count: int, tile: int) -> Iterable[tuple[int, int]]:
    """Texel ranges [start, stop) of at most `tile` texels."""
    return ((s, min(s + tile, count)) for s in range(0, count, tile))
