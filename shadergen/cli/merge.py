"""`shadergen merge`: the manifest of OUT from the part manifests of per-surface builds."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shadergen.cli.common import EXIT_INPUT, EXIT_INTERNAL, EXIT_OK, report


def add_parser(commands: argparse._SubParsersAction) -> None:
    merging = commands.add_parser(
        "merge", help="merge the part manifests of per-surface builds into OUT's manifest")
    merging.add_argument("parts", nargs="+", type=Path, metavar="PART",
                         help="manifests written by `shadergen build S -o OUT --manifest PART`")
    merging.add_argument("-o", "--output", required=True, type=Path, metavar="MANIFEST",
                         help="the merged manifest, normally OUT/shadergen-manifest.json")
    merging.add_argument("--no-wait", dest="wait", action="store_false",
                         help="fail at once if another build is writing MANIFEST")
    merging.add_argument("-q", "--quiet", action="store_true", help="no summary line")
    merging.add_argument("--diagnostics-format", choices=("text", "json"), default="text",
                         help="how errors are written to stderr")
    merging.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from shadergen.build.lock import Busy, exclusive
    from shadergen.build.merge import merge
    from shadergen.util.cancel import CANCELLED

    try:
        with exclusive(args.output, args.wait, sys.stderr.write, CANCELLED.is_set):
            errors, written = merge(args.parts, args.output)
    except Busy as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    report(errors, args.diagnostics_format)
    if errors:
        return EXIT_INPUT
    if not args.quiet:
        sys.stderr.write(f"shadergen: merged {len(args.parts)} parts into {args.output}"
                         f"{'' if written else ' (unchanged)'}\n")
    return EXIT_OK
