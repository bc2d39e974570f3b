"""Where a translation's time goes: per-phase CPU medians over `bench translate`'s sample.

    python scripts/translate_phases.py [--corpus MANIFEST] [--limit 40] [--seed 1] [--repeat 1]

Each shader of the benchmark's sample (same corpus, limit and seed) is translated to GLSL
as the benchmark times it (`build.translate.translate`, validate=False) with a CPU timer
around each phase's function: load, preprocess, the reach pass, parse, analyze (the
checker), find_program (selection), pruned HLSL, assemble (GLSL printing and the
template).  `--repeat 1` times each shader's first translation (the benchmark's measure);
more takes the fastest of that many, where per-process caches keyed by a file's text then
hit.  Prints the median of each phase, and its lower and upper quartile, over the shaders
that translate.  A measuring script, not part of the package: it wraps the phase functions
in place.
"""

from __future__ import annotations

import argparse
import functools
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import shadergen.build.translate as build_translate
import shadergen.codegen.translate as codegen_translate
import shadergen.semantics.check as semantics_check
from shadergen.bench.translate import DEFAULT_CORPUS, STAGES, sample

PHASES = [(semantics_check, "load_source", "load"), (semantics_check, "preprocess", "preprocess"),
          (semantics_check, "blank_unreached", "reach"), (semantics_check, "parse_text", "parse"),
          (semantics_check, "analyze", "analyze"),
          (codegen_translate, "find_program", "find_program"),
          (codegen_translate, "pruned_hlsl", "pruned_hlsl"),
          (codegen_translate._Assembler, "run", "assemble")]


def _timed(function: Callable, label: str, spent: dict[str, float]) -> Callable:
    @functools.wraps(function)
    def timed(*args: Any, **kwargs: Any) -> Any:
        start = time.process_time()
        try:
            return function(*args, **kwargs)
        finally:
            spent[label] += time.process_time() - start
    return timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    parser.add_argument("--limit", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args()
    sys.setrecursionlimit(10_000)
    spent: dict[str, float] = defaultdict(float)
    for owner, name, label in PHASES:
        setattr(owner, name, _timed(getattr(owner, name), label, spent))
    root, chosen, _ = sample(args.corpus, args.limit, args.seed)

    def translate(entry: dict[str, Any]) -> dict[str, float] | None:
        spent.clear()
        start = time.process_time()
        try:
            build_translate.translate(root / entry["path"], STAGES[entry["stage"]],
                                      entry["entry"], [root / d for d in entry["include_dirs"]],
                                      entry["defines"], validate=False)
        except Exception:
            return None
        return {**spent, "total": time.process_time() - start}

    translate(chosen[0])  # the grammar and templates loaded, as the benchmark warms up
    rows = []
    for entry in chosen:
        runs = [translate(entry) for _ in range(args.repeat)]
        if all(runs):
            rows.append(min(runs, key=lambda r: r["total"]))
    labels = [label for _, _, label in PHASES] + ["total"]
    print(f"{len(rows)} shaders translated, CPU ms, "
          f"{'first translation' if args.repeat == 1 else f'fastest of {args.repeat}'}")
    print(f"{'phase':<14}{'q1':>8}{'median':>8}{'q3':>8}")
    for label in labels:
        values = sorted(r.get(label, 0.0) * 1000 for r in rows)
        q1, median, q3 = statistics.quantiles(values, n=4)
        print(f"{label:<14}{q1:>8.3f}{median:>8.3f}{q3:>8.3f}")


if __name__ == "__main__":
    main()
