"""`shadergen build`: surfaces or a scene to validated shaders, reflection and a manifest."""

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
    add_keyword_option,
    chosen_keywords,
    missing_file,
    pass_names,
    report,
)
from shadergen.codegen.targets import TARGETS
from shadergen.util.diagnostics import CompileError
from shadergen.util.naming import MESH_TYPE_NAMES


def add_parser(commands: argparse._SubParsersAction) -> None:
    building = commands.add_parser(
        "build", help="generate, validate and write every (pass, mesh type) variant")
    add_frontend_options(building)
    add_keyword_option(building)
    building.add_argument("paths", nargs="*", metavar="PATH")
    building.add_argument("--scene", metavar="FILE",
                          help="build only the variants a scene manifest draws (TOML)")
    building.add_argument("--depfile", metavar="FILE",
                          help="write a Make/Ninja depfile for OUT/shadergen-manifest.json")
    building.add_argument("-q", "--quiet", action="store_true",
                          help="no progress bar and no summary line")
    building.add_argument("--cache-dir", type=Path, metavar="DIR",
                          help="content-hash cache (default: OUT/.shadergen-cache)")
    building.add_argument("--no-cache", dest="cache", action="store_false",
                          help="neither read nor write the cache")
    building.add_argument("-o", "--output", required=True, metavar="OUT",
                          help="output folder: OUT/<surface>/<pass>.<mesh>.{vs,ps}.hlsl, .json")
    building.add_argument("--pass", dest="passes", action="append", default=[], metavar="P",
                          help="build pass P (repeatable; default: every pass found)")
    building.add_argument("--mesh", dest="meshes", action="append", default=[], metavar="M",
                          help="build mesh type M (repeatable; default: all of "
                          f"{', '.join(MESH_TYPE_NAMES)})")
    building.add_argument("--target", choices=(*TARGETS, "all"), default="hlsl",
                          help="output language (default hlsl; all: every one)")
    building.add_argument("--template-dir", dest="template_dirs", action="append", default=[],
                          type=Path, metavar="DIR",
                          help="also look for passes (DIR/passes/<name>/) and templates in DIR")
    building.add_argument("--no-validate", dest="validate", action="store_false",
                          help="skip compiling the generated shaders with glslang")
    building.add_argument("--no-prune", dest="prune", action="store_false",
                          help="keep whole functions: no dataflow pruning (for comparisons)")
    building.add_argument("--report-sharing", action="store_true",
                          help="print which generated shaders are identical programs")
    building.add_argument("--stable-cbuffers", action="store_true",
                          help="declare every member of each cbuffer in every pass")
    building.add_argument("-j", "--jobs", type=int, default=0, metavar="N",
                          help="glslang processes to run at once (default: one per CPU)")
    building.add_argument("--no-wait", dest="wait", action="store_false",
                          help="fail at once (exit 3) if another build is writing the same "
                          "manifest, instead of waiting for it")
    building.add_argument("--manifest", metavar="FILE", type=Path,
                          help="write the manifest to FILE instead of OUT/shadergen-manifest."
                          "json: one part of OUT, for one build node per surface (merge the "
                          "parts with `shadergen merge`)")
    building.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from shadergen.build.driver import MANIFEST, BuildOptions, build, write_depfile
    from shadergen.build.lock import Busy
    from shadergen.tools.glslang import ToolError

    if not args.paths and args.scene is None:
        sys.stderr.write("shadergen: error: build needs surface files or --scene FILE\n")
        return EXIT_USAGE
    missing = [d for p in [*args.paths, *([args.scene] if args.scene else [])]
               if (d := missing_file(p))]
    if missing:
        report(missing, args.diagnostics_format)
        return EXIT_INPUT
    known = pass_names(args.template_dirs)
    unknown = [p for p in args.passes if p not in known]
    if unknown:
        sys.stderr.write(f"shadergen: error: unknown pass '{unknown[0]}'; known passes: "
                         f"{', '.join(known)}\n")
        return EXIT_USAGE
    bad_mesh = [m for m in args.meshes if m not in MESH_TYPE_NAMES]
    if bad_mesh:
        sys.stderr.write(f"shadergen: error: unknown mesh type '{bad_mesh[0]}'; known: "
                         f"{', '.join(MESH_TYPE_NAMES)}\n")
        return EXIT_USAGE
    try:
        for path in args.paths:
            chosen_keywords(path, args.keywords)
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    options = BuildOptions(out=Path(args.output), passes=args.passes, meshes=args.meshes,
                           keywords=tuple(args.keywords) if args.keywords is not None else None,
                           include_dirs=args.include_dirs, defines=dict(args.defines),
                           template_dirs=args.template_dirs, validate=args.validate,
                           jobs=args.jobs, prune=args.prune,
                           stable_cbuffers=args.stable_cbuffers, cache_dir=args.cache_dir,
                           use_cache=args.cache, manifest=args.manifest, wait=args.wait,
                           progress=not args.quiet and sys.stderr.isatty(),
                           targets=tuple(TARGETS) if args.target == "all" else (args.target,))
    try:
        requests = None
        extra = []
        if args.scene is not None:
            from shadergen.build.driver import requests_for, requests_for_scene
            from shadergen.render.registry import RENDERERS

            requests = requests_for_scene(Path(args.scene), options, RENDERERS)
            requests += requests_for(args.paths, options)
            extra.append(Path(args.scene))
        result = build(args.paths, options, requests, extra)
    except CompileError as error:
        report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except (ToolError, Busy) as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    report(result.diagnostics, args.diagnostics_format)
    for message in result.internal_errors:
        sys.stderr.write(f"shadergen: internal error (a bug in shadergen or a template): "
                         f"{message}\n")
    if not args.quiet:
        sys.stderr.write(result.summary() + "\n")
    if result.internal_errors:
        return EXIT_INTERNAL
    if result.has_errors:
        return EXIT_INPUT
    if args.depfile:
        write_depfile(Path(args.depfile), args.manifest or Path(args.output) / MANIFEST,
                      result.inputs)
    if args.report_sharing:
        for program, files in sorted(result.programs.items()):
            if len(files) > 1:
                sys.stdout.write(f"{program}: {', '.join(files)}\n")
    return EXIT_OK
