"""`shadergen bench build`: what the build step costs as the project grows.

For each N in `--surfaces`, N distinct surfaces are generated from the samples
(each sample copied with its own constants, so that no two surfaces share a
program) and `shadergen build` runs on them as a build system would run it, a
subprocess with interpreter start included:

  start           the interpreter alone (`python -c pass`), best of --repeat
  cold            empty output folder and cache, `--no-validate`; its peak memory
  cold+validate   the same with glslang (only for N <= --validate-up-to: slow)
  no-op           everything up to date (best of --repeat), also per variant
  one touched     one surface edited; next to it, that surface built alone into
                  an empty folder: the difference is what the other N-1 cost
                  (each best of --repeat: the surface is edited again each time)
  merge           `shadergen merge` of N per-surface part manifests (the last step
                  of a build with per-surface nodes, after the touched surface's own
                  node); the parts are the build's manifest split by surface

Goals (issue 21): no-op <= 0.2 ms per variant, one touched <= 0.2 s above the
surface alone, peak memory flat in N.  Times are wall clock; the `_cpu_s` columns are
the CPU time of the same processes (user + system, workers included), which a busy
machine inflates less.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import host, tool_version
from shadergen.util.resources import data_dir

COLUMNS = ["surfaces", "variants", "start_s", "cold_s", "cold_validate_s", "noop_s",
           "noop_ms_per_variant", "touched_s", "alone_s", "touched_minus_alone_s", "merge_s",
           "start_cpu_s", "noop_cpu_s", "touched_minus_alone_cpu_s", "peak_rss_mb",
           "noop_rss_mb"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--surfaces", type=int, nargs="+", default=[8, 64, 200], metavar="N",
                        help="project sizes to measure (default 8 64 200)")
    parser.add_argument("--validate-up-to", type=int, default=64, metavar="N",
                        help="measure cold builds with glslang only up to N surfaces")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="-j of every build")
    parser.add_argument("--repeat", type=int, default=3, help="no-op runs (best is kept)")


def synthetic_surfaces(folder: Path, count: int) -> list[Path]:
    """`count` distinct surfaces made from the samples (round robin), with the include
    folder beside them; each copy scales its glossiness and position by its own factor."""
    samples = sorted(data_dir("samples").glob("*.surf.hlsl"))
    shutil.copytree(data_dir("samples") / "include", folder / "include", dirs_exist_ok=True)
    texts = {sample: sample.read_text() for sample in samples}
    out = []
    for number in range(count):
        sample = samples[number % len(samples)]
        factor = f"{1 + (number + 1) / 4096:.9f}f"
        path = folder / f"{sample.name.split('.')[0]}_{number:04d}.surf.hlsl"
        path.write_text(_perturbed(texts[sample], factor))
        out.append(path)
    return out


def _perturbed(text: str, factor: str) -> str:
    """Scale the vertex position and the surface's glossiness just before each returns."""
    for function, statement in (("vtxFunc", "output.position = output.position * "),
                                ("sufFunc", "output.glossiness = output.glossiness * ")):
        start = text.index(f" {function}(")
        at = re.compile(r"return\s+output\s*;").search(text, start)
        if at is None:
            raise ValueError(f"no 'return output;' in {function}")
        text = text[:at.start()] + f"{statement}{factor};\n    " + text[at.start():]
    return text


def _build(work: Path, surfaces: list[Path], out: str, *options: str
           ) -> tuple[float, float, float]:
    """Seconds, peak resident MiB and CPU seconds of one `shadergen build` process."""
    return _run([sys.executable, "-m", "shadergen", "build", *[p.name for p in surfaces],
                 "-I", ".", "-o", out, "-q", *options], work)


def _run(command: list[str], work: Path) -> tuple[float, float, float]:
    start = time.perf_counter()
    process = subprocess.Popen(command, cwd=work, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    error = process.stderr.read().decode() if process.stderr else ""
    if process.returncode != 0:
        raise RuntimeError(f"{' '.join(command[:6])} ... exited {process.returncode}:\n{error}")
    return seconds, usage.ru_maxrss / 1024, usage.ru_utime + usage.ru_stime


def _variants(manifest: Path) -> int:
    return len(json.loads(manifest.read_text())["variants"])


def _merge(work: Path, manifest: Path) -> float:
    """Seconds of `shadergen merge` over the build's manifest split into one part per
    surface (each part a manifest as `build --manifest PART` writes it)."""
    from shadergen.build.manifest import compose, entry_texts

    data = json.loads(manifest.read_text())
    entries = entry_texts(manifest.read_text(), data["variants"]) or []
    surfaces: dict[str, tuple[list[str], list[str]]] = {}
    for variant, text in zip(data["variants"], entries, strict=True):
        surfaces.setdefault(variant["surface"], ([], []))[0].append(text)
    for name in data["files"]:
        surfaces[name.split("/", 1)[0]][1].append(name)
    parts = work / "parts"
    parts.mkdir(exist_ok=True)
    for surface, (texts, files) in surfaces.items():
        (parts / f"{surface}.json").write_text(compose(data["shadergen"], texts, files))
    names = sorted(str(p) for p in parts.glob("*.json"))
    command = [sys.executable, "-m", "shadergen", "merge", *names, "-o",
               str(work / "out" / "merged.json"), "-q"]
    start = time.perf_counter()
    subprocess.run(command, check=True, cwd=work)
    return time.perf_counter() - start


def _measure(count: int, args: argparse.Namespace) -> dict:
    jobs = ("-j", str(args.jobs))
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-build-") as folder:
        work = Path(folder)
        surfaces = synthetic_surfaces(work, count)
        cold, rss, _ = _build(work, surfaces, "out", "--no-validate", *jobs)
        noops = [_build(work, surfaces, "out", "--no-validate", *jobs)
                 for _ in range(args.repeat)]
        noop, noop_rss, noop_cpu = min(noops)
        starts = [_run([sys.executable, "-c", "pass"], work) for _ in range(args.repeat)]
        touched_surface = surfaces[len(surfaces) // 2]
        text = touched_surface.read_text()
        touched, alone = [], []
        for number in range(args.repeat):
            touched_surface.write_text(f"{text}\n// touched {number}\n")
            touched.append(_build(work, surfaces, "out", "--no-validate", *jobs))
            shutil.rmtree(work / "alone", ignore_errors=True)
            alone.append(_build(work, [touched_surface], "alone", "--no-validate", *jobs))
        variants = _variants(work / "out" / "shadergen-manifest.json")
        merged = _merge(work, work / "out" / "shadergen-manifest.json")
        validated = None
        if count <= args.validate_up_to:
            shutil.rmtree(work / "out")
            validated = _build(work, surfaces, "out", *jobs)[0]
    best = {name: min(runs) for name, runs in (("touched", touched), ("alone", alone))}
    return {"surfaces": count, "variants": variants, "start_s": min(starts)[0], "cold_s": cold,
            "cold_validate_s": validated, "noop_s": noop,
            "noop_ms_per_variant": noop * 1e3 / variants, "touched_s": best["touched"][0],
            "alone_s": best["alone"][0],
            "touched_minus_alone_s": best["touched"][0] - best["alone"][0], "merge_s": merged,
            "start_cpu_s": min(s[2] for s in starts), "noop_cpu_s": noop_cpu,
            "touched_minus_alone_cpu_s": min(t[2] for t in touched) - min(a[2] for a in alone),
            "peak_rss_mb": rss, "noop_rss_mb": noop_rss}


def run(args: argparse.Namespace) -> BenchResult:
    rows = []
    for count in args.surfaces:
        rows.append(_measure(count, args))
        sys.stderr.write(f"shadergen bench build: {count} surfaces done\n")
    return BenchResult(
        "build", COLUMNS, rows, {**host(), "glslang": tool_version("glslangValidator")},
        [f"-j {args.jobs}; subprocesses, interpreter start included (start_s: `python -c "
         f"pass`); no-op, touched and alone best of {args.repeat}; cold_validate_s only up "
         f"to {args.validate_up_to} surfaces; _cpu_s: user + system CPU of the processes",
         "peak_rss_mb: the build process and its workers (ru_maxrss), cold --no-validate; "
         "noop_rss_mb: the same for the no-op",
         "merge_s: shadergen merge of N per-surface parts (per-surface build nodes)",
         "goals: no-op <= 0.2 ms/variant; touched - alone <= 0.2 s; peak memory flat in N"])


def plot(result: BenchResult, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    n = [r["surfaces"] for r in rows]
    figure, (times, memory) = plt.subplots(1, 2, figsize=(11, 4))
    for column, label in (("cold_s", "cold (--no-validate)"),
                          ("cold_validate_s", "cold (validated)"), ("noop_s", "no-op"),
                          ("touched_s", "one touched"), ("alone_s", "that surface alone"),
                          ("merge_s", "merge of N parts")):
        points = [(x, r[column]) for x, r in zip(n, rows, strict=True) if r[column] is not None]
        if points:
            times.plot(*zip(*points, strict=True), marker="o", label=label)
    times.set_xscale("log")
    times.set_yscale("log")
    times.set_xlabel("surfaces")
    times.set_ylabel("seconds")
    times.legend()
    times.grid(True, which="both", alpha=0.3)
    memory.plot(n, [r["peak_rss_mb"] for r in rows], marker="o", label="cold")
    memory.plot(n, [r["noop_rss_mb"] for r in rows], marker="o", label="no-op")
    memory.legend()
    memory.set_xscale("log")
    memory.set_xlabel("surfaces")
    memory.set_ylabel("peak RSS of the build (MiB)")
    memory.set_ylim(bottom=0)
    memory.grid(True, which="both", alpha=0.3)
    figure.suptitle("shadergen build: cost against project size")
    save_plot(figure, path, dpi=120)


BENCHMARK = Benchmark("build", "build-step cost against the number of surfaces (issue 21)",
                      add_arguments, run, plot)
