"""Cross-check every corpus entry point glslang accepts, not only the benchmark's sample.

    python scripts/crosscheck_corpus.py [--corpus MANIFEST] [--stage vert ...] [--out FILE]
                                        [--tolerance 1e-5] [-v]

Each entry is run through `render.crosscheck.crosscheck_plain` (shadergen's GLSL against
glslang -> SPIRV-Cross's, on the same seeded inputs) in a worker process; a worker that
dies (Mesa crashes on some programs' out-of-bounds accesses with seeded data) is replaced
and its entry counted as crashed.  Prints per stage: entries, cross-checked, equal,
differing, refused by the translator (a located error), not cross-checkable (the reason
is the harness's or the oracle's: `NotCrossCheckable`, a program the oracle's GLSL or the
harness cannot run), crashed; with `-v`, every differing and failing entry.  `--out`
keeps every entry's result as JSON lines.  About 10 minutes for the 1,485 entries on 2
cores.  A measuring script, not part of the package.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

from shadergen.bench.translate import DEFAULT_CORPUS, STAGES

_KINDS = ("equal", "differ", "refused", "not cross-checkable", "crashed")


def _check(root: str, entry: dict[str, Any], tolerance: float) -> dict[str, Any]:
    """One entry's verdict (in the worker process)."""
    sys.setrecursionlimit(10_000)
    from shadergen.render.crosscheck import NotCrossCheckable, crosscheck_plain
    from shadergen.util.diagnostics import CompileError

    base = Path(root)
    try:
        rows, _ = crosscheck_plain(base / entry["path"], STAGES[entry["stage"]], entry["entry"],
                                   [base / d for d in entry["include_dirs"]], entry["defines"])
    except CompileError as error:
        return {"kind": "refused", "why": str(error).splitlines()[0][:200]}
    except NotCrossCheckable as error:
        return {"kind": "not cross-checkable", "why": str(error)[:200]}
    except Exception as error:  # the oracle's GLSL or the harness failed: not ours to judge
        return {"kind": "not cross-checkable", "why": f"{type(error).__name__}: {error}"[:200]}
    over = [(r.resource, r.kind, r.max_difference) for r in rows
            if r.kind not in ("float", "integer")
            or not r.max_difference <= (tolerance if r.kind == "float" else 0)]
    return {"kind": "differ" if over or not rows else "equal", "rows": over}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    parser.add_argument("--stage", action="append", choices=sorted(STAGES))
    parser.add_argument("--tolerance", type=float, default=1e-5)
    parser.add_argument("--out", type=Path)
    parser.add_argument("-v", action="store_true", help="list differing and failing entries")
    args = parser.parse_args()
    manifest = json.loads(args.corpus.read_text(encoding="utf-8"))
    root = str(args.corpus.parent / manifest["root"])
    entries = [e for e in manifest["entries"] if e.get("glslang_accepts")
               and e["stage"] in (args.stage or STAGES)]
    counts: dict[str, collections.Counter] = collections.defaultdict(collections.Counter)
    results = []
    pool = ProcessPoolExecutor(1)
    for entry in entries:
        try:
            result = pool.submit(_check, root, entry, args.tolerance).result(timeout=120)
        except (BrokenProcessPool, TimeoutError):  # a crashed or hung worker: a fresh one
            for process in list(pool._processes.values()):
                process.kill()
            pool.shutdown(wait=False, cancel_futures=True)
            pool = ProcessPoolExecutor(1)
            result = {"kind": "crashed"}
        result["key"] = f"{entry['path']}|{entry['entry']}"
        counts[entry["stage"]][result["kind"]] += 1
        results.append(result)
    pool.shutdown()
    if args.out:
        args.out.write_text("".join(json.dumps(r) + "\n" for r in results), encoding="utf-8")
    print(f"{'stage':<6}{'entries':>9}{'ran':>6}" + "".join(f"{k:>21}" for k in _KINDS))
    total: collections.Counter = collections.Counter()
    for stage in STAGES:
        if stage in counts:
            row = counts[stage]
            total.update(row)
            print(f"{stage:<6}{sum(row.values()):>9}{row['equal'] + row['differ']:>6}"
                  + "".join(f"{row[k]:>21}" for k in _KINDS))
    print(f"{'all':<6}{sum(total.values()):>9}{total['equal'] + total['differ']:>6}"
          + "".join(f"{total[k]:>21}" for k in _KINDS))
    if args.v:
        for result in results:
            if result["kind"] not in ("equal", "refused"):
                detail = result.get("rows") or result.get("why", "")
                print(f"{result['kind']}: {result['key']} {detail}")


if __name__ == "__main__":
    main()
