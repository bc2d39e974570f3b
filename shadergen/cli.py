"""The `shadergen` command line.

Exit codes (DESIGN §5): 0 ok, 1 errors in the user's input, 2 bad usage,
3 a tool or internal failure.  Bad input never shows a Python traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import threading
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path

from . import __version__
from .atomic import write_atomically
from .build import CANCELLED
from .diagnostics import CompileError, Diagnostic, render_json, render_text
from .naming import MESH_TYPE_NAMES

EXIT_OK, EXIT_INPUT, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3


class _ArgumentParser(argparse.ArgumentParser):
    """argparse that reports usage errors with exit code 2 and our prefix."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"shadergen: error: {message}\n")


def _parse_define(text: str) -> tuple[str, str]:
    name, _, value = text.partition("=")
    if not name.isidentifier():
        raise argparse.ArgumentTypeError(f"invalid macro name in -D {text!r}")
    return name, value if "=" in text else "1"


def _add_frontend_options(command: argparse.ArgumentParser) -> None:
    command.add_argument("-I", dest="include_dirs", action="append", default=[],
                         metavar="DIR", help="add DIR to the include search path")
    command.add_argument("-D", dest="defines", action="append", default=[],
                         type=_parse_define, metavar="NAME[=VAL]", help="define a macro")
    command.add_argument("--diagnostics-format", choices=("text", "json"), default="text",
                         help="how errors and warnings are written to stderr")


def _build_parser() -> argparse.ArgumentParser:
    parser = _ArgumentParser(prog="shadergen", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"shadergen {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND",
                                     parser_class=_ArgumentParser)
    commands.required = True

    checking = commands.add_parser("check", help="preprocess, parse and type-check files")
    _add_frontend_options(checking)
    checking.add_argument("paths", nargs="+", metavar="PATH")
    checking.set_defaults(run=_run_check)

    show = commands.add_parser("print", help="print the parsed translation unit back as HLSL")
    _add_frontend_options(show)
    show.add_argument("path", metavar="PATH")
    show.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    show.set_defaults(run=_run_print)

    building = commands.add_parser(
        "build", help="generate, validate and write every (pass, mesh type) variant")
    _add_frontend_options(building)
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
    building.add_argument("--target", choices=("hlsl", "glsl", "all"), default="hlsl",
                          help="output language (default hlsl)")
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
    building.set_defaults(run=_run_build)

    explaining = commands.add_parser(
        "explain", help="say what pruning removed from a variant and why the rest is kept")
    _add_frontend_options(explaining)
    explaining.add_argument("path", metavar="PATH")
    explaining.add_argument("--pass", dest="pass_name", required=True, metavar="P")
    explaining.add_argument("--mesh", default="static", choices=MESH_TYPE_NAMES)
    explaining.add_argument("--template-dir", dest="template_dirs", action="append",
                            default=[], type=Path, metavar="DIR")
    explaining.add_argument("--json", action="store_true", help="write the report as JSON")
    explaining.set_defaults(run=_run_explain)

    crossing = commands.add_parser(
        "crosscheck", help="render shadergen's GLSL against glslang + SPIRV-Cross's")
    _add_frontend_options(crossing)
    crossing.add_argument("paths", nargs="+", metavar="PATH")
    crossing.add_argument("--pass", dest="passes", action="append", default=[], metavar="P")
    crossing.add_argument("--mesh", dest="meshes", action="append", default=[], metavar="M",
                          choices=MESH_TYPE_NAMES)
    crossing.add_argument("--tolerance", type=float, default=1e-5,
                          help="largest allowed absolute difference (default 1e-5)")
    crossing.add_argument("--seed", type=int, default=1, help="inputs' random seed")
    crossing.add_argument("--size", type=int, default=48, help="render target size (pixels)")
    crossing.set_defaults(run=_run_crosscheck)

    rendering = commands.add_parser("render", help="render a scene with a reference renderer")
    rendering.add_argument("renderer", choices=("lpp", "forward"),
                           help="lpp: the light pre-pass; forward: the forward pass only")
    rendering.add_argument("--scene", required=True, metavar="FILE")
    rendering.add_argument("-o", "--output", required=True, metavar="PNG")
    rendering.add_argument("--size", default="256x192", metavar="WxH")
    rendering.add_argument("--aov", default="color",
                           choices=("color", "normal", "depth", "light", "albedo"))
    rendering.add_argument("-q", "--quiet", action="store_true", help="no progress display")
    rendering.add_argument("--diagnostics-format", choices=("text", "json"), default="text")
    rendering.set_defaults(run=_run_render)
    return parser


def _report(diagnostics: list[Diagnostic], fmt: str) -> None:
    if diagnostics:
        sys.stderr.write(render_json(diagnostics) if fmt == "json" else render_text(diagnostics))


def _missing(path: str) -> Diagnostic | None:
    if not Path(path).is_file():
        return Diagnostic.error(f"no such file: '{path}'")
    return None


def _parse_file(args: argparse.Namespace, path: str):
    from .frontend import parse

    return parse(Path(path), include_dirs=args.include_dirs, defines=dict(args.defines))


def _run_check(args: argparse.Namespace) -> int:
    from .frontend import check

    diagnostics: list[Diagnostic] = []
    for path in args.paths:
        missing = _missing(path)
        if missing:
            diagnostics.append(missing)
            continue
        try:
            diagnostics += check(Path(path), include_dirs=args.include_dirs,
                                 defines=dict(args.defines)).diagnostics
        except CompileError as error:
            diagnostics.extend(error.diagnostics)
    _report(diagnostics, args.diagnostics_format)
    return EXIT_INPUT if any(d.severity.value == "error" for d in diagnostics) else EXIT_OK


def _run_print(args: argparse.Namespace) -> int:
    from .printer import print_hlsl

    missing = _missing(args.path)
    if missing:
        _report([missing], args.diagnostics_format)
        return EXIT_INPUT
    try:
        text = print_hlsl(_parse_file(args, args.path))
    except CompileError as error:
        _report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if args.output:
        write_atomically(Path(args.output), text)
    else:
        sys.stdout.write(text)
    return EXIT_OK


def _pass_names(template_dirs: Sequence[Path]) -> list[str]:
    """Pass folders, found without reading their manifests (that happens on a cache miss)."""
    from .resources import data_dir

    names: list[str] = []
    for root in [data_dir("templates"), *template_dirs]:
        folder = root / "passes"
        if folder.is_dir():
            names += [p.name for p in sorted(folder.iterdir())
                      if (p / "pass.toml").is_file() and p.name not in names]
    return names


def _run_build(args: argparse.Namespace) -> int:
    from .build import MANIFEST, BuildOptions, build, write_depfile
    from .glslang import ToolError

    if not args.paths and args.scene is None:
        sys.stderr.write("shadergen: error: build needs surface files or --scene FILE\n")
        return EXIT_USAGE
    missing = [d for p in [*args.paths, *([args.scene] if args.scene else [])]
               if (d := _missing(p))]
    if missing:
        _report(missing, args.diagnostics_format)
        return EXIT_INPUT
    known = _pass_names(args.template_dirs)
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
    options = BuildOptions(out=Path(args.output), passes=args.passes, meshes=args.meshes,
                           include_dirs=args.include_dirs, defines=dict(args.defines),
                           template_dirs=args.template_dirs, validate=args.validate,
                           jobs=args.jobs, prune=args.prune,
                           stable_cbuffers=args.stable_cbuffers, cache_dir=args.cache_dir,
                           use_cache=args.cache,
                           progress=not args.quiet and sys.stderr.isatty(),
                           targets={"hlsl": ("hlsl",), "glsl": ("glsl",),
                                    "all": ("hlsl", "glsl")}[args.target])
    try:
        requests = None
        extra = []
        if args.scene is not None:
            from .build import requests_for, requests_for_scene

            requests = requests_for_scene(Path(args.scene), options)
            requests += requests_for(args.paths, options)
            extra.append(Path(args.scene))
        result = build(args.paths, options, requests, extra)
    except CompileError as error:
        _report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    _report(result.diagnostics, args.diagnostics_format)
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
        write_depfile(Path(args.depfile), Path(args.output) / MANIFEST, result.inputs)
    if args.report_sharing:
        for program, files in sorted(result.programs.items()):
            if len(files) > 1:
                sys.stdout.write(f"{program}: {', '.join(files)}\n")
    return EXIT_OK


def _run_render(args: argparse.Namespace) -> int:
    import re

    from .render.lpp import Renderer
    from .render.scene_file import load_render_scene

    size = re.fullmatch(r"(\d+)x(\d+)", args.size)
    if size is None or not (8 <= int(size[1]) <= 4096 and 8 <= int(size[2]) <= 4096):
        sys.stderr.write(f"shadergen: error: --size {args.size!r}: expected WxH, 8 to 4096\n")
        return EXIT_USAGE
    missing = _missing(args.scene)
    if missing:
        _report([missing], args.diagnostics_format)
        return EXIT_INPUT
    if args.renderer == "forward" and args.aov != "color":
        sys.stderr.write("shadergen: error: the forward renderer has only the color AOV\n")
        return EXIT_USAGE
    show = not args.quiet and sys.stderr.isatty()

    def progress(message: str) -> None:
        if show:
            sys.stderr.write(f"\r\033[K{args.renderer}: {message}")
            sys.stderr.flush()

    try:
        scene = load_render_scene(Path(args.scene))
        renderer = Renderer(scene, (int(size[1]), int(size[2])), progress)
        frame = renderer.render() if args.renderer == "lpp" else renderer.render_forward()
    except CompileError as error:
        if show:
            sys.stderr.write("\r\033[K")
        _report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    if show:
        sys.stderr.write("\r\033[K")
    from PIL import Image

    path = Path(args.output)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp.png")
    Image.fromarray(frame.image(args.aov)).save(temporary)
    os.replace(temporary, path)
    return EXIT_OK


def _run_crosscheck(args: argparse.Namespace) -> int:
    from .crosscheck import crosscheck
    from .glslang import ToolError

    missing = [d for p in args.paths if (d := _missing(p))]
    if missing:
        _report(missing, args.diagnostics_format)
        return EXIT_INPUT
    unknown = [p for p in args.passes if p not in _pass_names(())]
    if unknown:
        sys.stderr.write(f"shadergen: error: unknown pass '{unknown[0]}'\n")
        return EXIT_USAGE
    try:
        result, diagnostics = crosscheck(args.paths, args.passes, args.meshes,
                                         args.include_dirs, dict(args.defines), args.seed,
                                         (args.size, args.size))
    except CompileError as error:
        _report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    except ToolError as error:
        sys.stderr.write(f"shadergen: error: {error}\n")
        return EXIT_INTERNAL
    _report(diagnostics, args.diagnostics_format)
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


def _run_explain(args: argparse.Namespace) -> int:
    from .explain import explain_variant, render_explanation
    from .frontend import check
    from .generator import SurfaceProgram
    from .mesh_types import MESH_TYPES
    from .passes import discover_passes

    missing = _missing(args.path)
    if missing:
        _report([missing], args.diagnostics_format)
        return EXIT_INPUT
    try:
        known = discover_passes(args.template_dirs)
        if args.pass_name not in known:
            sys.stderr.write(f"shadergen: error: unknown pass '{args.pass_name}'; known "
                             f"passes: {', '.join(known)}\n")
            return EXIT_USAGE
        spec = known[args.pass_name]
        checked = check(Path(args.path), include_dirs=args.include_dirs,
                        defines=dict(args.defines))
        _report(checked.diagnostics, args.diagnostics_format)
        if checked.errors:
            return EXIT_INPUT
        if checked.surface is None:
            _report([Diagnostic.error(f"'{args.path}' is not a surface file")],
                    args.diagnostics_format)
            return EXIT_INPUT
        program = SurfaceProgram(checked, args.path, dict(args.defines), args.template_dirs)
        if not spec.applies_to(program.render_state.type):
            sys.stderr.write(f"shadergen: error: pass '{spec.name}' does not apply to "
                             f"{program.render_state.type} surfaces\n")
            return EXIT_INPUT
        variant = program.variant(spec, MESH_TYPES[args.mesh])
    except CompileError as error:
        _report(error.diagnostics, args.diagnostics_format)
        return EXIT_INPUT
    data = explain_variant(program, variant)
    sys.stdout.write(json.dumps(data, indent=2) + "\n" if args.json else
                     render_explanation(data))
    return EXIT_OK


def _with_deep_stack(function: Callable[[], int]) -> int:
    """Run `function` on a thread with a large stack and recursion limit.

    Trees walked recursively (printing, later stages) are as deep as the input's
    nesting; 20,000 nested parentheses must print, not crash.
    """
    result: list[int] = []
    failure: list[BaseException] = []

    def target() -> None:
        try:
            result.append(function())
        except BaseException as error:  # re-raised on the calling thread
            failure.append(error)

    previous_limit = sys.getrecursionlimit()
    previous_size = threading.stack_size()
    sys.setrecursionlimit(max(previous_limit, _RECURSION_LIMIT))
    threading.stack_size(_STACK_BYTES)
    try:
        worker = threading.Thread(target=target, name="shadergen", daemon=True)
        worker.start()
        try:
            worker.join()
        except KeyboardInterrupt:  # Ctrl-C reaches this thread: stop the worker cleanly
            CANCELLED.set()
            worker.join(timeout=30)
            raise
    finally:
        threading.stack_size(previous_size)
        sys.setrecursionlimit(previous_limit)
    if failure:
        raise failure[0]
    return result[0]


_RECURSION_LIMIT = 400_000
_STACK_BYTES = 1024 * 1024 * 1024


def main(argv: Sequence[str] | None = None) -> int:
    args = _build_parser().parse_args(argv)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        return _with_deep_stack(lambda: run(args))
    except KeyboardInterrupt:
        sys.stderr.write("shadergen: interrupted\n")
        return EXIT_INTERNAL
    except OSError as error:
        sys.stderr.write(f"shadergen: error: {error.strerror or error}: "
                         f"'{error.filename or ''}'\n")
        return EXIT_INTERNAL
    except Exception:  # a shadergen bug: say so, keep the details for the report
        sys.stderr.write("shadergen: internal error (a bug in shadergen; please report it)\n")
        if os.environ.get("SHADERGEN_DEBUG"):
            traceback.print_exc()
        else:
            last = traceback.format_exc().strip().splitlines()[-1]
            sys.stderr.write(f"  {last}\n  (set SHADERGEN_DEBUG=1 for the full traceback)\n")
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
