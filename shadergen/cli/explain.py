"""`shadergen explain`: what pruning removed from a variant and why the rest is kept."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    EXIT_USAGE,
    add_frontend_options,
    add_keyword_option,
    chosen_keywords,
    missing_file,
    report,
)
from shadergen.util.diagnostics import CompileError, Diagnostic
from shadergen.util.naming import MESH_TYPE_NAMES


def add_parser(commands: argparse._SubParsersAction) -> None:
    explaining = commands.add_parser(
        "explain", help="say what pruning removed from a variant and why the rest is kept")
    add_frontend_options(explaining)
    add_keyword_option(explaining)
    explaining.add_argument("path", metavar="PATH")
    explaining.add_argument("--pass", dest="pass_name", required=True, metavar="P")
    explaining.add_argument("--mesh", default="static", choices=MESH_TYPE_NAMES)
    explaining.add_argument("--template-dir", dest="template_dirs", action="append",
                            default=[], type=Path, metavar="DIR")
    explaining.add_argument("--json", action="store_true", help="write the report as JSON")
    explaining.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from shadergen.codegen.generator import SurfaceProgram
    from shadergen.codegen.mesh_types import MESH_TYPES
    from shadergen.codegen.passes import discover_passes
    from shadergen.report.explain import explain_variant, render_explanation
    from shadergen.semantics.check import check

    missing = missing_file(args.path)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    try:
        known = discover_passes(args.template_dirs, on_request=True)
        if args.pass_name not in known:
            sys.stderr.write(f"shadergen: error: unknown pass '{args.pass_name}'; known "
                             f"passes: {', '.join(known)}\n")
            return EXIT_USAGE
        spec = known[args.pass_name]
        checked = check(Path(args.path), include_dirs=args.include_dirs,
                        template_dirs=args.template_dirs,
                        defines=dict(args.defines),
                        keywords=chosen_keywords(args.path, args.keywords))
        report(checked.diagnostics, args.diagnostics_format)
        if checked.errors:
            return EXIT_INPUT
        if checked.surface is None:
            report([Diagnostic.error(f"'{args.path}' is not a surface file")],
                    args.diagnostics_format)
            return EXIT_INPUT
        program = SurfaceProgram(checked, args.path, dict(args.defines), args.template_dirs)
        if not spec.applies_to(program.render_state.type):
            sys.stderr.write(f"shadergen: error: pass '{spec.name}' does not apply to "
                             f"{program.render_state.type} surfaces\n")
            return EXIT_INPUT
        variant = program.variant(spec, MESH_TYPES[args.mesh])
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    data = explain_variant(program, variant)
    sys.stdout.write(json.dumps(data, indent=2) + "\n" if args.json else
                     render_explanation(data))
    return EXIT_OK
