"""`shadergen translate`: one entry point of a plain HLSL file as GLSL, SPIR-V or pruned HLSL."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    add_frontend_options,
    missing_file,
    report,
)
from shadergen.util.atomic import write_atomically
from shadergen.util.diagnostics import CompileError

STAGE_CHOICES = ("vs", "hs", "ds", "gs", "ps", "cs")


def add_parser(commands: argparse._SubParsersAction) -> None:
    command = commands.add_parser(
        "translate", help="translate one entry point of an HLSL file to GLSL, SPIR-V or HLSL")
    add_frontend_options(command)
    command.add_argument("--stage", required=True, choices=STAGE_CHOICES)
    command.add_argument("--entry", required=True, metavar="NAME")
    command.add_argument("--target", choices=("glsl", "spirv", "hlsl"), default="glsl")
    command.add_argument("-o", "--output", required=True, metavar="OUT",
                         help="the output file ('-' for stdout; not for spirv)")
    command.add_argument("--bindings", metavar="FILE",
                         help="also write the bindings (JSON) a renderer binds from")
    command.add_argument("path", metavar="PATH")
    command.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from shadergen.build.translate import translate
    from shadergen.tools.glslang import ToolError

    missing = missing_file(args.path)
    if missing:
        report([missing], args.diagnostics_format)
        return EXIT_INPUT
    try:
        result = translate(args.path, args.stage, args.entry, args.include_dirs,
                           dict(args.defines), args.target)
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    report(result.diagnostics, args.diagnostics_format)
    if args.target == "spirv":
        if args.output == "-":
            sys.stderr.write("shadergen: error: SPIR-V is binary: give -o a file\n")
            return EXIT_INPUT
        assert result.spirv is not None
        write_atomically(Path(args.output), result.spirv)
    elif args.output == "-":
        sys.stdout.write(result.text)
    else:
        write_atomically(Path(args.output), result.text)
    if args.bindings:
        write_atomically(Path(args.bindings), json.dumps(result.bindings, indent=2) + "\n")
    return EXIT_OK
