"""`shadergen bench translate`: plain HLSL → GLSL, shadergen against glslang + SPIRV-Cross
and crosstl, per stage, on the same shaders in one run.

Shaders come from a corpus manifest (`--corpus`, JSON with `root` and `entries`:
path, stage, entry, include_dirs, defines, glslang_accepts; default
/work/corpus/manifest.json), only those glslang accepts, at most `--limit` per stage,
in a seeded order.  Per shader and tool: whether it produced GLSL that glslang's GLSL
front end compiles, the translation time, the GLSL's non-blank line count.  For the
first `--runs` shadergen translations per stage (hull and domain shaders with their
partner in the same file), the cross-check runs both GLSL programs on the same inputs
and reports the largest |difference| against SPIRV-Cross's (integers: the number of
differing words).

Times, each as CPU time (user + system, of this process and of the child processes
it waited for: the measure the machine's load changes least) and as wall time:

- ours: `build.translate.translate` in this process, from the file (preprocess,
  parse, check, translate; the GLSL's validation not counted), warm: the grammar
  and templates are loaded by a translation of each stage's first shader before the
  first one timed; each shader
  translated once (its first translation), all of them in one pass before the
  oracle's pass, as a batch or resident translator runs them (timed between child
  processes, a translation would pay for the CPU caches they evicted);
- ours cold: the same, in a second pass with every per-text cache emptied before each
  shader (`util.text_cache.clear_all`): what a translation costs that shares nothing
  with an earlier one (another entry point of its file, an include read before); the
  process's caches of pure functions (intrinsic overloads, type names, compiled
  patterns, each stage's template) are warm by then, as in a long-running translator;
- the oracle: `glslangValidator -D -V` and `spirv-cross` as the two processes a
  user runs (the binaries themselves from the cmeel wheels' `cmeel.prefix/bin` and
  Debian, not the wheels' Python wrappers), temporary files included;
- ours as a command line: per stage (and once for every shader), one
  `python -m shadergen translate --batch JOBS.json --no-validate` process over the
  shaders both sides translated, from interpreter start to exit (imports and grammar
  load included; shadergen's modules compiled to bytecode first, as `pip install`
  leaves them), divided by the number of shaders; against the oracle's total over
  the same shaders;
- crosstl in-process in a worker (so a hang is cut off after 30 s), wall time.

crosstl's output is not run: its bindings and cbuffer layout (std140 members, not
HLSL packing) would need a binder of their own.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import multiprocessing
import random
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from shadergen.bench.base import Benchmark, BenchResult, missing_file, save_plot
from shadergen.bench.device import host, tool_version

DEFAULT_CORPUS = Path("/work/corpus/manifest.json")
STAGES = {"vert": "vs", "frag": "ps", "comp": "cs", "geom": "gs", "tesc": "hs", "tese": "ds"}
_RUNNABLE = ("vs", "hs", "ds", "gs", "ps", "cs")
COLUMNS = ["stage", "shaders", "ours compiles", "crosstl compiles", "oracle compiles",
           "ours runs equal", "ours cpu ms", "oracle cpu ms", "oracle/ours cpu",
           "ours cold cpu ms", "oracle/cold cpu", "ours wall ms", "oracle wall ms",
           "oracle/ours wall", "batch cpu ms", "oracle/batch cpu", "oracle/batch wall",
           "crosstl ms", "ours lines", "oracle lines", "crosstl lines", "max diff"]


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS,
                        help="corpus manifest JSON (default /work/corpus/manifest.json)")
    parser.add_argument("--limit", type=int, default=40, help="shaders per stage (default 40)")
    parser.add_argument("--runs", type=int, default=10,
                        help="translations per runnable stage to cross-check (default 10)")
    parser.add_argument("--seed", type=int, default=1, help="order in which shaders are taken")
    parser.add_argument("--tolerance", type=float, default=1e-5)


def _lines(text: str) -> int:
    return sum(1 for line in text.splitlines() if line.strip())


def _crosstl(path: str, entry: str, include_dirs: list[str],
             defines: dict[str, str]) -> tuple[str | None, float, str]:
    """crosstl's GLSL (or None), its time, and its error (in a worker process)."""
    import crosstl

    start = time.perf_counter()
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            text = crosstl.translate(path, backend="opengl", source_backend="hlsl",
                                     entry_point=entry, include_paths=include_dirs,
                                     defines=defines, format_output=False)
        return text, time.perf_counter() - start, ""
    except Exception as error:  # crosstl's failures are data here
        return None, time.perf_counter() - start, f"{type(error).__name__}: {error}"[:200]


def _compiles(glsl: str, glslang_stage: str) -> bool:
    from shadergen.tools.validate import validate_glsl

    with tempfile.TemporaryDirectory(prefix="shadergen-bench-") as folder:
        path = Path(folder) / f"shader.{glslang_stage}"
        path.write_text(glsl, encoding="utf-8")
        return validate_glsl(path, glslang_stage).ok


def _cpu() -> float:
    """CPU seconds of this process and of the children it has waited for."""
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + children.ru_utime + children.ru_stime


class _Clock:
    """CPU and wall time from its creation to `stop`."""

    def __init__(self) -> None:
        self.cpu, self.wall = _cpu(), time.perf_counter()

    def stop(self) -> dict[str, float]:
        return {"cpu": _cpu() - self.cpu, "seconds": time.perf_counter() - self.wall}


def _ours(entry: dict[str, Any], root: Path, cold: bool = False
          ) -> tuple[dict[str, Any], str | None]:
    """shadergen's translation of `entry`, timed: (the row, the GLSL or None); `cold`
    empties the per-text caches first (not timed)."""
    from shadergen.build.translate import translate
    from shadergen.util.text_cache import clear_all

    path = root / entry["path"]
    if cold:
        clear_all()
    clock = _Clock()
    try:
        result = translate(path, STAGES[entry["stage"]], entry["entry"],
                           [root / d for d in entry["include_dirs"]], entry["defines"],
                           validate=False)
    except Exception as error:
        message = getattr(error, "diagnostics", None)
        text = message[0].message if message else f"{type(error).__name__}: {error}"
        return {"ok": False, "translated": False, **clock.stop(), "error": text[:200]}, None
    return {"ok": False, "translated": True, **clock.stop(), "lines": _lines(result.text),
            "error": ""}, result.text


def _warm_up(chosen: list[dict[str, Any]], root: Path) -> None:
    """The grammar and every stage's template loaded, as in a warm translator, by
    translating each stage's first shader; nothing they read is kept for the timed
    translations."""
    from shadergen.util.text_cache import clear_all

    for first in {entry["stage"]: entry for entry in reversed(chosen)}.values():
        _ours(first, root)
    clear_all()


def _compiled(row: dict[str, Any], glsl: str | None, stage: str) -> dict[str, Any]:
    """`row` with whether glslang's GLSL front end compiles the translation (not timed)."""
    if glsl is None:
        return row
    ok = _compiles(glsl, stage)
    return {**row, "ok": ok, "error": "" if ok else "glslang rejected the GLSL"}


def _oracle(entry: dict[str, Any], root: Path) -> dict[str, Any]:
    from shadergen.render.crosscheck import oracle_glsl_from_spirv
    from shadergen.tools.glslang import compile_hlsl

    clock = _Clock()
    try:
        spirv = compile_hlsl(root / entry["path"], entry["stage"], entry["entry"],
                             [root / d for d in entry["include_dirs"]], entry["defines"])
        text = oracle_glsl_from_spirv(spirv)
    except Exception as error:
        return {"ok": False, **clock.stop(), "error": str(error)[:200]}
    return {"ok": True, **clock.stop(), "lines": _lines(text)}


def _batch(entries: list[dict[str, Any]], root: Path) -> dict[str, Any] | None:
    """One `shadergen translate --batch` process over `entries`: its CPU and wall time."""
    if not entries:
        return None
    _compile_bytecode()
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-") as folder:
        jobs = [{"path": str(root / e["path"]), "stage": STAGES[e["stage"]],
                 "entry": e["entry"], "output": str(Path(folder) / f"{number}.glsl"),
                 "include_dirs": [str(root / d) for d in e["include_dirs"]],
                 "defines": e["defines"]} for number, e in enumerate(entries)]
        listed = Path(folder) / "jobs.json"
        listed.write_text(json.dumps(jobs), encoding="utf-8")
        clock = _Clock()
        run = subprocess.run([sys.executable, "-m", "shadergen", "translate", "--batch",
                              str(listed), "--no-validate"], capture_output=True, check=False)
        times = clock.stop()
        written = sum(1 for number in range(len(jobs))
                      if (Path(folder) / f"{number}.glsl").is_file())
    return {**times, "shaders": len(jobs), "written": written, "exit": run.returncode}


def _compile_bytecode() -> None:
    """shadergen's modules compiled to bytecode, as `pip install` leaves them: where the
    environment sets PYTHONDONTWRITEBYTECODE (this machine's does), every process would
    compile them again (~0.13 s CPU of a process's start)."""
    import compileall

    import shadergen

    compileall.compile_dir(Path(shadergen.__file__).parent, quiet=1)


def _paired(shaders: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The shaders both shadergen and the oracle translated (the batch's and the
    oracle total's shaders)."""
    return [s for s in shaders if s["ours"]["translated"] and s["oracle"]["ok"]]


def _run_equal(entry: dict[str, Any], root: Path, tolerance: float) -> dict[str, Any]:
    from shadergen.render.crosscheck import crosscheck_plain

    try:
        rows, _ = crosscheck_plain(root / entry["path"], STAGES[entry["stage"]],
                                   entry["entry"], [root / d for d in entry["include_dirs"]],
                                   entry["defines"])
    except Exception as error:
        return {"ran": False, "error": f"{type(error).__name__}: {error}"[:200]}
    floats = [r.max_difference for r in rows if r.kind == "float"]
    equal = bool(rows) and all(r.max_difference <= (tolerance if r.kind == "float" else 0)
                               and r.kind in ("float", "integer") for r in rows)
    return {"ran": True, "equal": equal, "max_diff": max(floats, default=0.0),
            "outputs": len(rows)}


class _CrosstlWorker:
    """crosstl in a child process, restarted when a call hangs."""

    def __init__(self) -> None:
        self.pool = multiprocessing.get_context("spawn").Pool(1)

    def __call__(self, entry: dict[str, Any], root: Path, timeout: float = 30.0
                 ) -> tuple[str | None, float, str]:
        job = self.pool.apply_async(_crosstl, (str(root / entry["path"]), entry["entry"],
                                               [str(root / d) for d in entry["include_dirs"]],
                                               entry["defines"]))
        try:
            return job.get(timeout)
        except multiprocessing.TimeoutError:
            self.pool.terminate()
            self.pool = multiprocessing.get_context("spawn").Pool(1)
            return None, timeout, "timed out"

    def close(self) -> None:
        self.pool.terminate()


def _share(values: list[bool]) -> str:
    return f"{sum(values)}/{len(values)}" if values else "-"


def _median_ms(values: list[float]) -> float | None:
    return statistics.median(values) * 1000 if values else None


def sample(corpus: Path, limit: int, seed: int) -> tuple[Path, list[dict[str, Any]], int]:
    """(the corpus's root, the benchmark's shaders, how many glslang accepts): the first
    `limit` of each stage in a seeded order, stage by stage."""
    manifest = json.loads(corpus.read_text(encoding="utf-8"))
    entries = [e for e in manifest["entries"] if e.get("glslang_accepts")
               and e["stage"] in STAGES]
    random.Random(seed).shuffle(entries)
    chosen = [e for glslang_stage in STAGES
              for e in [e for e in entries if e["stage"] == glslang_stage][:limit]]
    return corpus.parent / manifest["root"], chosen, len(entries)


def run(args: argparse.Namespace) -> BenchResult:
    root, chosen, accepted = sample(args.corpus, args.limit, args.seed)
    worker = _CrosstlWorker()
    shaders: list[dict[str, Any]] = []
    batches: dict[str, dict[str, Any] | None] = {}
    _warm_up(chosen, root)
    # each tool timed in a pass of its own over the shaders: a translation timed right
    # after a child process ran would pay for the caches that process evicted
    translated = [_ours(entry, root) for entry in chosen]
    colds = [_ours(entry, root, cold=True)[0] for entry in chosen]
    oracles = [_oracle(entry, root) for entry in chosen]
    try:
        crosstls = [worker(entry, root) for entry in chosen]
    finally:
        worker.close()
    ran: dict[str, int] = {}
    for entry, (ours, glsl), cold, oracle, (text, seconds, error) in zip(
            chosen, translated, colds, oracles, crosstls, strict=True):
        stage = STAGES[entry["stage"]]
        ours = {**_compiled(ours, glsl, entry["stage"]), "cold cpu": cold["cpu"]}
        crosstl = {"ok": text is not None and _compiles(text, entry["stage"]),
                   "seconds": seconds, "lines": _lines(text or ""), "error": error}
        row = {"stage": stage, "path": entry["path"], "entry": entry["entry"],
               "ours": ours, "oracle": oracle, "crosstl": crosstl, "manifest": entry}
        if ours["ok"] and stage in _RUNNABLE and ran.get(stage, 0) < args.runs:
            row["run"] = _run_equal(entry, root, args.tolerance)
            ran[stage] = ran.get(stage, 0) + 1
        shaders.append(row)
    for stage in STAGES.values():
        batches[stage] = _batch([s["manifest"] for s in _paired(
            [r for r in shaders if r["stage"] == stage])], root)
    batches["all"] = _batch([s["manifest"] for s in _paired(shaders)], root)
    rows = [_summary(stage, [s for s in shaders if s["stage"] == stage], batches[stage])
            for stage in STAGES.values() if any(s["stage"] == stage for s in shaders)]
    rows.append(_summary("all", shaders, batches["all"]))
    for row in shaders:
        del row["manifest"]
    notes = [f"corpus: {args.corpus} ({accepted} shaders glslang accepts)",
             "compiles: glslang's GLSL front end accepts the output; runs equal: floats "
             f"within {args.tolerance:g} (relative to the oracle's value above 1; max diff "
             "likewise), integers exactly, against glslang + SPIRV-Cross",
             "cpu ms / wall ms: medians per shader that compiled (cpu: user + system of "
             "this process and the tools it ran); oracle/ours: ratio of the medians; "
             "ours in-process and warm, each shader translated once, in a pass over "
             "the shaders of its own; the oracle as two processes per shader, in its own "
             "pass",
             "ours cold cpu ms: the same translations in a second pass, every per-text cache "
             "emptied before each (nothing reused from another entry point of the same file "
             "or a shared include; the process's caches of pure functions, such as "
             "intrinsic overloads and each stage's template, warm by then)",
             "batch cpu ms: one `shadergen translate --batch --no-validate` process per "
             "stage (all: one for every shader) over the shaders both sides translated, "
             "interpreter start and imports included (shadergen's bytecode compiled "
             "first, as pip install leaves it), per shader; oracle/batch: the "
             "oracle's total over the same shaders against that process's",
             "crosstl's output is compiled, not run (see the module docstring)"]
    device = {**host(), "crosstl": _crosstl_version(),
              "glslang": tool_version("glslangValidator"),
              "spirv-cross": tool_version("spirv-cross")}
    return BenchResult("translate", COLUMNS, rows, device, notes,
                       {"shaders": shaders, "batches": batches})


def _summary(stage: str, shaders: list[dict[str, Any]],
             batch: dict[str, Any] | None) -> dict[str, Any]:
    ours = [s["ours"] for s in shaders]
    oracle = [s["oracle"] for s in shaders]
    crosstl = [s["crosstl"] for s in shaders]
    runs = [s["run"] for s in shaders if "run" in s]
    ours_cpu = _median_ms([o["cpu"] for o in ours if o["ok"]])
    oracle_cpu = _median_ms([o["cpu"] for o in oracle if o["ok"]])
    cold_cpu = _median_ms([o["cold cpu"] for o in ours if o["ok"]])
    ours_ms = _median_ms([o["seconds"] for o in ours if o["ok"]])
    oracle_ms = _median_ms([o["seconds"] for o in oracle if o["ok"]])
    paired = [s["oracle"] for s in _paired(shaders)]
    return {
        "stage": stage, "shaders": len(shaders),
        "ours compiles": _share([o["ok"] for o in ours]),
        "crosstl compiles": _share([c["ok"] for c in crosstl]),
        "oracle compiles": _share([o["ok"] for o in oracle]),
        "ours runs equal": _share([bool(r.get("equal")) for r in runs]),
        "ours cpu ms": ours_cpu, "oracle cpu ms": oracle_cpu,
        "oracle/ours cpu": _ratio(oracle_cpu, ours_cpu),
        "ours cold cpu ms": cold_cpu, "oracle/cold cpu": _ratio(oracle_cpu, cold_cpu),
        "ours wall ms": ours_ms, "oracle wall ms": oracle_ms,
        "oracle/ours wall": _ratio(oracle_ms, ours_ms),
        "batch cpu ms": batch["cpu"] / batch["shaders"] * 1000 if batch else None,
        "oracle/batch cpu": _ratio(sum(o["cpu"] for o in paired), batch and batch["cpu"]),
        "oracle/batch wall": _ratio(sum(o["seconds"] for o in paired),
                                    batch and batch["seconds"]),
        "crosstl ms": _median_ms([c["seconds"] for c in crosstl if c["ok"]]),
        "ours lines": _median([o["lines"] for o in ours if o["ok"]]),
        "oracle lines": _median([o["lines"] for o in oracle if o["ok"]]),
        "crosstl lines": _median([c["lines"] for c in crosstl if c["ok"]]),
        "max diff": max((r["max_diff"] for r in runs if r.get("ran")), default=None),
    }


def _ratio(numerator: float | None, denominator: float | None) -> float | None:
    return numerator / denominator if numerator and denominator else None


def _median(values: list[int]) -> float | None:
    return float(statistics.median(values)) if values else None


def _crosstl_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("crosstl")
    except PackageNotFoundError:
        return "not installed"


def plot(result: BenchResult, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in result.rows if r["stage"] != "all"]
    stages = [r["stage"] for r in rows]

    def share(text: str) -> float:
        done, total = text.split("/") if text != "-" else ("0", "1")
        return int(done) / max(int(total), 1)

    figure, axis = plt.subplots(figsize=(7, 3.5))
    width = 0.27
    for offset, column in enumerate(["ours compiles", "crosstl compiles", "ours runs equal"]):
        axis.bar([i + (offset - 1) * width for i in range(len(stages))],
                 [share(r[column]) for r in rows], width, label=column)
    axis.set_xticks(range(len(stages)), stages)
    axis.set_ylabel("share of shaders")
    axis.legend()
    save_plot(figure, path, dpi=120)


def _missing(options: argparse.Namespace) -> str | None:
    """The corpus, or crosstl (the 'bench' extra), absent."""
    import importlib.util

    if importlib.util.find_spec("crosstl") is None:
        return "crosstl is not installed (pip install 'shadergen[bench]')"
    return missing_file(options.corpus, "corpus manifest")


BENCHMARK = Benchmark("translate", "plain HLSL → GLSL against glslang + SPIRV-Cross and crosstl",
                      _arguments, run, plot, _missing)
