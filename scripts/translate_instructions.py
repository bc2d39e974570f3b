"""Instructions per translation, counted by valgrind: the speed measure the machine's load
does not move (CPU time on this shared machine moves by up to 50 % from run to run).

    python scripts/translate_instructions.py [--corpus MANIFEST] [--limit 10] [--seed 1]

Runs this script's `--passes N` mode under `valgrind --tool=callgrind` twice, with one and
with two passes over the benchmark's sample (`--limit` shaders per stage), every per-text
cache emptied before each shader (the benchmark's cold pass); the difference of the two
runs' instruction counts, divided by the shaders, is one cold translation's mean, without
the interpreter's start, imports and first-use costs.  Needs valgrind (Debian's
`valgrind`); PYTHONHASHSEED is fixed so both runs hash alike.  Compare two trees by
running each tree's copy of this script.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import subprocess
import sys
from pathlib import Path

from shadergen.bench.translate import DEFAULT_CORPUS, STAGES, sample


def _passes(corpus: Path, limit: int, seed: int, passes: int) -> None:
    """The measured work: `passes` cold passes over the sample."""
    import shadergen.build.translate as build_translate
    from shadergen.util.text_cache import clear_all

    sys.setrecursionlimit(10000)
    root, chosen, _ = sample(corpus, limit, seed)
    for _ in range(passes):
        for entry in chosen:
            clear_all()
            with contextlib.suppress(Exception):  # one that does not translate costs too
                build_translate.translate(root / entry["path"], STAGES[entry["stage"]],
                                          entry["entry"],
                                          [root / d for d in entry["include_dirs"]],
                                          entry["defines"], validate=False)
    print(len(chosen))


def _counted(args: argparse.Namespace, passes: int) -> tuple[int, int]:
    """Instructions valgrind counted for a run of `passes` passes, and the sample's size."""
    run = subprocess.run(
        ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
         __file__, "--corpus", str(args.corpus), "--limit", str(args.limit), "--seed",
         str(args.seed), "--passes", str(passes)],
        capture_output=True, text=True, check=True, env={**os.environ, "PYTHONHASHSEED": "0"})
    collected = re.search(r"Collected : ([\d,]+)", run.stderr)
    if collected is None:
        raise SystemExit(f"valgrind printed no instruction count:\n{run.stderr[-2000:]}")
    return int(collected.group(1).replace(",", "")), int(run.stdout.split()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    parser.add_argument("--limit", type=int, default=10)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--passes", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.passes is not None:
        _passes(args.corpus, args.limit, args.seed, args.passes)
        return
    one, shaders = _counted(args, 1)
    two, _ = _counted(args, 2)
    print(f"{(two - one) / shaders / 1e6:.2f} million instructions per cold translation "
          f"(mean of {shaders} shaders, {args.limit} per stage, seed {args.seed})")


if __name__ == "__main__":
    main()
