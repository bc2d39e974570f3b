"""`shadergen bench [WHAT]`: run one benchmark, or all of them, print tables, write JSON/plots."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shadergen.cli.common import EXIT_INPUT, EXIT_OK, EXIT_USAGE


def add_parser(commands: argparse._SubParsersAction) -> None:
    from shadergen.bench.registry import MODULES, all_benchmarks

    bench = commands.add_parser("bench", help="run benchmarks: tables, JSON, plots")
    _outputs(bench)
    bench.set_defaults(run=run, what=None)
    if not MODULES:
        return
    which = bench.add_subparsers(dest="what", metavar="WHAT")
    for benchmark in all_benchmarks():
        one = which.add_parser(benchmark.name, help=benchmark.help)
        _outputs(one)
        benchmark.add_arguments(one)


def _outputs(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", type=Path, metavar="FILE", help="write the results as JSON")
    parser.add_argument("--plot", type=Path, metavar="FILE.png",
                        help="draw the results (needs matplotlib: the 'bench' extra)")


def run(args: argparse.Namespace) -> int:
    from shadergen.bench.base import write_json
    from shadergen.bench.registry import MODULES, all_benchmarks, benchmark

    if args.what is None and not MODULES:
        sys.stderr.write("shadergen: error: no benchmarks are registered\n")
        return EXIT_USAGE
    chosen = [benchmark(args.what)] if args.what else all_benchmarks()
    results = []
    for one in chosen:
        if args.what is None:  # each benchmark's own defaults
            parser = argparse.ArgumentParser()
            one.add_arguments(parser)
            options = parser.parse_args([])
            reason = one.missing(options)
            if reason:
                sys.stderr.write(f"shadergen bench: skipping {one.name}: {reason}\n")
                continue
        else:
            options = args
            reason = one.missing(options)
            if reason:
                sys.stderr.write(f"shadergen bench {one.name}: error: {reason}\n")
                return EXIT_INPUT
        result = one.run(options)
        sys.stdout.write(result.table() + "\n")
        sys.stdout.flush()
        results.append(result)
        if args.plot and one.plot is not None:
            target = args.plot if len(chosen) == 1 else args.plot.with_name(
                f"{args.plot.stem}-{one.name}{args.plot.suffix}")
            one.plot(result, target)
    if args.json:
        write_json(results, args.json)
    return EXIT_OK
