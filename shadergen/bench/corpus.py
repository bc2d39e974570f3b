"""`shadergen bench corpus`: the front end over a real-code corpus, acceptance by repository.

A corpus is a folder of fetched shaders plus a manifest (JSON) naming, for each entry
point, its file, stage, entry, include folders, defines, and whether glslang accepts it:

    {"root": "src", "entries": [{"repo": "owner/name", "commit": "...", "licence": "MIT",
      "path": "owner+name/dir/File.hlsl", "stage": "frag", "entry": "PSMain",
      "include_dirs": ["owner+name/dir"], "defines": {"X": "1"}, "glslang_accepts": true}]}

Paths are relative to `root` (itself relative to the manifest).  Only entries glslang
accepts count.  For each such file it runs `check` (clean = no error) and `print`, then
compiles the printed text with glslang and compares the SPIR-V (debug stripped) with the
original's, entry point by entry point.  A file counts as printing the same SPIR-V when
all of its entry points do.  The table gives the rates per repository; the notes give the
causes of failure, most common first, each with one example.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tempfile
import traceback
from collections import Counter, defaultdict
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.bench.base import Benchmark, BenchResult, missing_file, save_plot
from shadergen.bench.device import host, tool_version

COLUMNS = ["repository", "files", "check clean", "check %", "same SPIR-V", "SPIR-V %",
           "internal errors"]


@dataclass
class FileJob:
    """One file with its include folders and defines, and its glslang-accepted entry points."""

    repo: str
    path: str
    include_dirs: list[str]
    defines: dict[str, str]
    entries: list[tuple[str, str]] = field(default_factory=list)  # (stage, entry)


@dataclass
class FileOutcome:
    repo: str
    path: str
    check_cause: str | None  # None: checks clean
    print_cause: str | None  # None: every entry point prints to the same SPIR-V
    internal: bool


def load_jobs(manifest: Path, repo_filter: str | None = None) -> list[FileJob]:
    """The manifest's glslang-accepted entries, grouped by (file, include dirs, defines);
    a missing or malformed manifest is a message and exit code 1."""
    try:
        data = json.loads(manifest.read_text(encoding="utf-8"))
        root = manifest.parent / data.get("root", ".")
        entries = [e for e in data["entries"] if e["path"] and e["stage"] and e["entry"]]
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
        detail = (error.strerror if isinstance(error, OSError)
                  else f"{type(error).__name__}: {error}")
        sys.stderr.write(f"shadergen: error: corpus manifest '{manifest}': {detail}\n")
        raise SystemExit(1) from None
    jobs: dict[tuple, FileJob] = {}
    for entry in entries:
        if not entry.get("glslang_accepts") or (repo_filter and repo_filter not in entry["repo"]):
            continue
        defines = dict(entry.get("defines") or {})
        includes = [str(root / d) for d in entry.get("include_dirs") or []]
        key = (entry["path"], tuple(includes), tuple(sorted(defines.items())))
        job = jobs.get(key)
        if job is None:
            job = jobs[key] = FileJob(entry["repo"], str(root / entry["path"]), includes, defines)
        job.entries.append((entry["stage"], entry["entry"]))
    return list(jobs.values())


def _cause(text: str) -> str:
    """A diagnostic's message with names and numbers blanked, so like failures group."""
    first = text.strip().splitlines()[0] if text.strip() else "(no message)"
    first = re.sub(r"^.*?:\d+:\d+: ", "", first)
    first = re.sub(r"'[^']*'", "'_'", first)
    return re.sub(r"\b\d+\b", "N", first)[:120]


def run_file(job: FileJob) -> FileOutcome:
    """Check one file, then print it and compare SPIR-V per entry point (in a worker)."""
    from shadergen.frontend.parse import parse
    from shadergen.frontend.printer import print_hlsl
    from shadergen.semantics.check import check
    from shadergen.tools.glslang import ToolError, compile_hlsl
    from shadergen.util.diagnostics import CompileError

    path = Path(job.path)
    check_cause = print_cause = None
    if not path.is_file():
        return FileOutcome(job.repo, job.path, "missing file", "missing file", False)
    try:
        errors = check(path, job.include_dirs, job.defines).errors
        if errors:
            check_cause = "check: " + _cause(errors[0].message)
    except CompileError as error:
        check_cause = "syntax: " + _cause(error.diagnostics[0].message)
    except Exception as error:  # noqa: BLE001 - a crash is what this benchmark counts
        return FileOutcome(job.repo, job.path, f"internal: {type(error).__name__}: {error}"[:160],
                           "internal", True)
    try:
        printed = print_hlsl(parse(path, job.include_dirs, job.defines))
    except CompileError as error:
        return FileOutcome(job.repo, job.path, check_cause,
                           "syntax: " + _cause(error.diagnostics[0].message), False)
    except Exception as error:  # noqa: BLE001
        detail = traceback.format_exception_only(error)[-1].strip()
        return FileOutcome(job.repo, job.path, check_cause, f"internal: {detail}"[:160], True)
    with tempfile.TemporaryDirectory(prefix="shadergen-corpus-") as folder:
        copy = Path(folder) / path.name
        copy.write_text(printed, encoding="utf-8")
        for stage, entry in job.entries:
            try:
                original = compile_hlsl(path, stage, entry, job.include_dirs, job.defines)
            except ToolError:  # the manifest was made with another glslang, or is stale
                print_cause = "original rejected by this glslang (stale manifest?)"
                break
            try:
                again = compile_hlsl(copy, stage, entry)
            except ToolError as error:
                print_cause = "printed text rejected: " + _cause(_glslang_error(error.output))
                break
            if not _same_program(original, again):
                print_cause = "different SPIR-V"
                break
    return FileOutcome(job.repo, job.path, check_cause, print_cause, False)


def _same_program(original: bytes, again: bytes) -> bool:
    """Equal after stripping debug info, without validating: glslang emits invalid SPIR-V
    for some real code (an atomic on a mismatched type).  Where spirv-opt cannot read
    glslang's output at all (an id defined twice), the unstripped modules are compared:
    the printer keeps every name, so they are equal when the programs are."""
    from shadergen.tools.glslang import ToolError, spirv_opt

    try:
        return (spirv_opt(original, "--skip-validation", "--strip-debug")
                == spirv_opt(again, "--skip-validation", "--strip-debug"))
    except ToolError:
        return original == again


def _glslang_error(output: str) -> str:
    for line in output.splitlines():
        if line.startswith("ERROR:"):
            return re.sub(r"^ERROR: [^:]*:\d+: ", "", line)
    return output


def run_corpus(jobs: list[FileJob], workers: int) -> list[FileOutcome]:
    if workers <= 1:
        return [run_file(job) for job in jobs]
    with ProcessPoolExecutor(workers) as pool:
        return list(pool.map(run_file, jobs, chunksize=4))


def summarize(outcomes: list[FileOutcome]) -> tuple[list[dict[str, Any]], list[str]]:
    """Rows per repository plus a total; notes: failure causes with counts and an example."""
    by_repo: dict[str, list[FileOutcome]] = defaultdict(list)
    for outcome in outcomes:
        by_repo[outcome.repo].append(outcome)
    rows = [_row(repo, group) for repo, group in sorted(by_repo.items())]
    rows.append(_row("all", outcomes))
    causes: Counter[str] = Counter()
    example: dict[str, str] = {}
    for outcome in outcomes:
        for cause in {outcome.check_cause, outcome.print_cause} - {None}:
            causes[cause] += 1
            example.setdefault(cause, outcome.path)
    notes = [f"{count:4d} × {cause}  (e.g. {example[cause]})"
             for cause, count in causes.most_common()]
    return rows, notes


def _row(repo: str, group: list[FileOutcome]) -> dict[str, Any]:
    files = len(group)
    clean = sum(o.check_cause is None for o in group)
    same = sum(o.print_cause is None for o in group)
    return {"repository": repo, "files": files, "check clean": clean,
            "check %": 100.0 * clean / files if files else None, "same SPIR-V": same,
            "SPIR-V %": 100.0 * same / files if files else None,
            "internal errors": sum(o.internal for o in group)}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--manifest", type=Path,
                        default=Path(os.environ.get("SHADERGEN_CORPUS",
                                                    "/work/corpus/manifest.json")),
                        help="the corpus manifest (default: $SHADERGEN_CORPUS or "
                             "/work/corpus/manifest.json)")
    parser.add_argument("--repo", help="only repositories whose name contains this")
    parser.add_argument("-j", "--jobs", type=int, default=min(4, os.cpu_count() or 1))


def run(args: argparse.Namespace) -> BenchResult:
    jobs = load_jobs(args.manifest, args.repo)
    outcomes = run_corpus(jobs, args.jobs)
    rows, notes = summarize(outcomes)
    device = {**host(), "glslang": tool_version("glslangValidator"),
              "spirv-opt": tool_version("spirv-opt")}
    return BenchResult("corpus", COLUMNS, rows, device, notes,
                       {"manifest": str(args.manifest),
                        "failures": [vars(o) for o in outcomes
                                     if o.check_cause or o.print_cause]})


def plot(result: BenchResult, path: Path) -> None:
    """Per repository: the share of files that check clean and that print to equal SPIR-V."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result.rows
    names = [f"{r['repository']} ({r['files']})" for r in rows]
    figure, axes = plt.subplots(figsize=(8, 0.35 * len(rows) + 1.2))
    positions = range(len(rows))
    axes.barh([p + 0.2 for p in positions], [r["check %"] or 0 for r in rows],
              height=0.4, label="check clean")
    axes.barh([p - 0.2 for p in positions], [r["SPIR-V %"] or 0 for r in rows], height=0.4,
              label="print → same SPIR-V")
    axes.set_yticks(list(positions), names, fontsize=7)
    axes.invert_yaxis()
    axes.set_xlim(0, 100)
    axes.set_xlabel("% of the repository's files")
    axes.legend(fontsize=8, loc="lower right")
    save_plot(figure, path, dpi=100)


BENCHMARK = Benchmark("corpus", "check and print→SPIR-V over a real-code corpus, by repository",
                      add_arguments, run, plot,
                      lambda options: missing_file(options.manifest, "corpus manifest"))
