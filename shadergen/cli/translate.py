"""`shadergen translate`: entry points of plain HLSL files as GLSL, SPIR-V or pruned HLSL.

One translation from the command line (`--stage`, `--entry`, `-o`, PATH), or many in
one process with `--batch JOBS.json` (a JSON list of jobs, each the same options:
`path`, `stage`, `entry`, `output`, and optionally `target`, `include_dirs`,
`defines`, `bindings`), as a build system batches: the interpreter start, the
imports and the grammar load (about half a second) are paid once, not per shader.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shadergen.cli.common import (
    EXIT_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    EXIT_USAGE,
    add_frontend_options,
    missing_file,
    report,
)
from shadergen.util.atomic import write_atomically
from shadergen.util.diagnostics import CompileError

STAGE_CHOICES = ("vs", "hs", "ds", "gs", "ps", "cs")
TARGET_CHOICES = ("glsl", "spirv", "hlsl")
_JOB_KEYS = {"path", "stage", "entry", "output", "target", "include_dirs", "defines",
             "bindings"}


@dataclass
class Job:
    """One translation: what the single-file options say."""

    path: str
    stage: str
    entry: str
    output: str
    target: str = "glsl"
    include_dirs: list[str] = field(default_factory=list)
    defines: dict[str, str] = field(default_factory=dict)
    bindings: str | None = None


def add_parser(commands: argparse._SubParsersAction) -> None:
    command = commands.add_parser(
        "translate", help="translate entry points of HLSL files to GLSL, SPIR-V or HLSL")
    add_frontend_options(command)
    command.add_argument("--stage", choices=STAGE_CHOICES)
    command.add_argument("--entry", metavar="NAME")
    command.add_argument("--target", choices=TARGET_CHOICES, default=None,
                         help="glsl (default), spirv or hlsl")
    command.add_argument("-o", "--output", metavar="OUT",
                         help="the output file ('-' for stdout; not for spirv)")
    command.add_argument("--bindings", metavar="FILE",
                         help="also write the bindings (JSON) a renderer binds from")
    command.add_argument("--batch", metavar="JOBS.json",
                         help="translate every job of a JSON list in this one process "
                         "(-I, -D and --target apply to each)")
    command.add_argument("--no-validate", dest="validate", action="store_false",
                         help="skip compiling the GLSL with glslang before writing it")
    command.add_argument("path", metavar="PATH", nargs="?")
    command.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    jobs = _jobs(args)
    if isinstance(jobs, str):
        sys.stderr.write(f"shadergen: error: {jobs}\n")
        return EXIT_USAGE
    return max((_translate(job, args.validate, args.diagnostics_format) for job in jobs),
               default=EXIT_OK)


def _jobs(args: argparse.Namespace) -> list[Job] | str:
    """The jobs the command line or its batch file asks for, or what is wrong with them."""
    single = [args.stage, args.entry, args.output, args.path]
    defines = dict(args.defines)
    if args.batch is None:
        if None in single:
            return "translate needs --stage, --entry, -o and PATH (or --batch JOBS.json)"
        return [Job(args.path, args.stage, args.entry, args.output, args.target or "glsl",
                    list(args.include_dirs), defines, args.bindings)]
    if any(value is not None for value in [*single, args.bindings]):
        return "--batch takes every job's options from its file: no PATH, --stage, " \
               "--entry, -o or --bindings beside it"
    try:
        listed = json.loads(Path(args.batch).read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        return f"cannot read the batch file '{args.batch}': {error}"
    if not isinstance(listed, list):
        return f"{args.batch}: expected a JSON list of jobs"
    jobs = []
    for number, entry in enumerate(listed, start=1):
        job = _job(entry, args, defines)
        if isinstance(job, str):
            return f"{args.batch}: job {number}: {job}"
        jobs.append(job)
    return jobs


def _job(entry: Any, args: argparse.Namespace, defines: Mapping[str, str]) -> Job | str:
    if not isinstance(entry, dict):
        return "expected an object"
    unknown = sorted(set(entry) - _JOB_KEYS)
    if unknown:
        return f"unknown key '{unknown[0]}' (known: {', '.join(sorted(_JOB_KEYS))})"
    for key in ("path", "stage", "entry", "output"):
        if not isinstance(entry.get(key), str):
            return f"'{key}' must be a string"
    target = entry.get("target", args.target or "glsl")
    if entry["stage"] not in STAGE_CHOICES or target not in TARGET_CHOICES:
        return (f"stage '{entry['stage']}' or target '{target}' is not one of "
                f"{', '.join(STAGE_CHOICES)} / {', '.join(TARGET_CHOICES)}")
    include_dirs = entry.get("include_dirs", [])
    more = entry.get("defines", {})
    if not (_strings(include_dirs) and isinstance(more, dict) and _strings(list(more.values()))):
        return "'include_dirs' must be a list of strings and 'defines' an object of strings"
    bindings = entry.get("bindings")
    if bindings is not None and not isinstance(bindings, str):
        return "'bindings' must be a string"
    return Job(entry["path"], entry["stage"], entry["entry"], entry["output"], target,
               [*args.include_dirs, *include_dirs], {**defines, **more}, bindings)


def _strings(values: Any) -> bool:
    return isinstance(values, list) and all(isinstance(v, str) for v in values)


def _translate(job: Job, validate: bool, diagnostics_format: str) -> int:
    from shadergen.build.translate import translate
    from shadergen.tools.glslang import ToolError

    missing = missing_file(job.path)
    if missing:
        report([missing], diagnostics_format)
        return EXIT_INPUT
    if job.target == "spirv" and job.output == "-":
        sys.stderr.write("shadergen: error: SPIR-V is binary: give -o a file\n")
        return EXIT_INPUT
    try:
        result = translate(job.path, job.stage, job.entry, job.include_dirs, job.defines,
                           job.target, validate=validate)
    except CompileError as error:
        report(error.diagnostics, diagnostics_format)
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    report(result.diagnostics, diagnostics_format)
    if job.target == "spirv":
        assert result.spirv is not None
        write_atomically(Path(job.output), result.spirv)
    elif job.output == "-":
        sys.stdout.write(result.text)
    else:
        write_atomically(Path(job.output), result.text)
    if job.bindings:
        write_atomically(Path(job.bindings), json.dumps(result.bindings, indent=2) + "\n")
    return EXIT_OK
