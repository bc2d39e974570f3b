"""`shadergen check` and `shadergen print`: the front end on its own."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_OK,
    add_frontend_options,
    add_keyword_option,
    chosen_keywords,
    missing_file,
    parse_file,
    report,
)
from shadergen.util.atomic import write_atomically
from shadergen.util.diagnostics import CompileError, Diagnostic


def add_check_parser(commands: argparse._SubParsersAction) -> None:
    checking = commands.add_parser("check", help="preprocess, parse and type-check files")
    add_frontend_options(checking)
    add_keyword_option(checking)
    checking.add_argument("paths", nargs="+", metavar="PATH")
    checking.set_defaults(run=run_check)


def run_check(args: argparse.Namespace) -> int:
    from shadergen.semantics.check import check

    diagnostics: list[Diagnostic] = []
    for path in args.paths:
        missing = missing_file(path)
        if missing:
            diagnostics.append(missing)
            continue
        try:
            diagnostics += check(Path(path), include_dirs=args.include_dirs,
                                 defines=dict(args.defines),
                                 keywords=chosen_keywords(path, args.keywords)).diagnostics
        except CompileError as error:
            diagnostics.extend(error.diagnostics)
    report(diagnostics, args.diagnostics_format)
    return EXIT_INPUT if any(d.severity.value == "error" for d in diagnostics) else EXIT_OK


def add_print_parser(commands: argparse._SubParsersAction) -> None:
    show = commands.add_parser("print", help="print the parsed translation unit back as HLSL")
    add_frontend_options(show)
    show.add_argument("path", metavar="PATH")
    show.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    show.set_defaults(run=run_print)


def run_print(args: argparse.Namespace) -> int:
    from shadergen.frontend.printer import print_hlsl

    missing = missing_file(args.path)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    try:
        text = print_hlsl(parse_file(args, args.path))
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if args.output:
        write_atomically(Path(args.output), text)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def add_parser(commands: argparse._SubParsersAction) -> None:
    add_check_parser(commands)
    add_print_parser(commands)
