"""`shadergen crosscheck`: shadergen's GLSL rendered against glslang + SPIRV-Cross's."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    EXIT_USAGE,
    add_frontend_options,
    missing_file,
    pass_names,
    report,
)
from shadergen.util.diagnostics import CompileError
from shadergen.util.naming import MESH_TYPE_NAMES


def add_parser(commands: argparse._SubParsersAction) -> None:
    crossing = commands.add_parser(
        "crosscheck", help="render shadergen's GLSL against glslang + SPIRV-Cross's")
    add_frontend_options(crossing)
    crossing.add_argument("paths", nargs="+", metavar="PATH")
    crossing.add_argument("--pass", dest="passes", action="append", default=[], metavar="P")
    crossing.add_argument("--mesh", dest="meshes", action="append", default=[], metavar="M",
                          choices=MESH_TYPE_NAMES)
    crossing.add_argument("--tolerance", type=float, default=1e-5,
                          help="largest allowed difference of floats (default 1e-5): "
                               "absolute for a surface's pixels; for plain HLSL relative to "
                               "the oracle's value where its magnitude is above 1")
    crossing.add_argument("--seed", type=int, default=1, help="inputs' random seed")
    crossing.add_argument("--size", type=int, default=48, help="render target size (pixels)")
    crossing.add_argument("--stage", choices=("vs", "hs", "ds", "gs", "ps", "cs"),
                          help="plain HLSL: the stage of --entry (instead of surfaces)")
    crossing.add_argument("--entry", metavar="NAME", help="plain HLSL: the entry point")
    crossing.add_argument("--template-dir", dest="template_dirs", action="append", default=[],
                          type=Path, metavar="DIR",
                          help="user passes (DIR/passes/<name>/), as for build")
    crossing.set_defaults(run=run)


def run_plain(args: argparse.Namespace) -> int:
    """Plain HLSL entry points: every written resource or target, ours against the oracle."""
    from shadergen.render.crosscheck import NotCrossCheckable, crosscheck_plain
    from shadergen.tools.glslang import ToolError

    rows = []
    renderer = ""
    try:
        for path in args.paths:
            found, renderer = crosscheck_plain(path, args.stage, args.entry, args.include_dirs,
                                               dict(args.defines), args.seed)
            rows += [(path, row) for row in found]
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except NotCrossCheckable as error:
        sys.stderr.write(f"shadergen: error: cannot cross-check {error}\n")
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    sys.stdout.write(f"# {renderer} · floats within {args.tolerance:g} (relative above 1), "
                     "integers exactly\n")
    sys.stdout.write(f"{'file':<40} {'resource':<14} {'kind':<8} {'max diff':>12} "
                     f"{'values':>7}\n")
    failures = 0
    for path, row in rows:
        limit = args.tolerance if row.kind == "float" else 0.0
        bad = not row.max_difference <= limit
        failures += bad
        sys.stdout.write(f"{path:<40} {row.resource:<14} {row.kind:<8} "
                         f"{row.max_difference:>12.3g} {row.values:>7}{'  FAIL' if bad else ''}\n")
    sys.stdout.write(f"{len(rows)} outputs, {failures} differ\n")
    return EXIT_INPUT if failures else EXIT_OK


def run(args: argparse.Namespace) -> int:
    from shadergen.render.crosscheck import crosscheck
    from shadergen.tools.glslang import ToolError

    missing = [d for p in args.paths if (d := missing_file(p))]
    if missing:
        report(missing, args.diagnostics_format)
        return EXIT_INPUT
    if (args.stage is None) != (args.entry is None):
        sys.stderr.write("shadergen: error: --stage and --entry go together (plain HLSL)\n")
        return EXIT_USAGE
    if args.stage is not None:
        return run_plain(args)
    unknown = [p for p in args.passes if p not in pass_names(args.template_dirs)]
    if unknown:
        sys.stderr.write(f"shadergen: error: unknown pass '{unknown[0]}'\n")
        return EXIT_USAGE
    try:
        result, diagnostics = crosscheck(args.paths, args.passes, args.meshes,
                                         args.include_dirs, dict(args.defines), args.seed,
                                         (args.size, args.size), args.template_dirs)
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    report(diagnostics, args.diagnostics_format)
    if any(d.severity.value == "error" for d in diagnostics):
        return EXIT_INPUT
    sys.stdout.write(f"# {result.renderer} · {result.version} · tolerance {args.tolerance:g}\n")
    sys.stdout.write(f"{'variant':<40} {'target':<10} {'max |diff|':>12} {'pixels':>7}\n")
    for row in result.rows:
        verdict = "" if row.max_difference <= args.tolerance else "  FAIL"
        sys.stdout.write(f"{row.variant:<40} {row.target:<10} {row.max_difference:>12.3g} "
                         f"{row.covered:>7}{verdict}\n")
    failures = result.failures(args.tolerance)
    sys.stdout.write(f"{len(result.rows)} render targets, {len(failures)} over tolerance\n")
    return EXIT_INPUT if failures else EXIT_OK
