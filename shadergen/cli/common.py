"""What every command shares: exit codes, usage errors, front-end options, reporting."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from shadergen.util.diagnostics import Diagnostic, render_json, render_text

EXIT_OK, EXIT_INPUT, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3


class ArgumentParser(argparse.ArgumentParser):
    """argparse that reports usage errors with exit code 2 and our prefix."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"shadergen: error: {message}\n")


def parse_define(text: str) -> tuple[str, str]:
    name, _, value = text.partition("=")
    if not name.isidentifier():
        raise argparse.ArgumentTypeError(f"invalid macro name in -D {text!r}")
    return name, value if "=" in text else "1"


def add_frontend_options(command: argparse.ArgumentParser) -> None:
    command.add_argument("-I", dest="include_dirs", action="append", default=[],
                         metavar="DIR", help="add DIR to the include search path")
    command.add_argument("-D", dest="defines", action="append", default=[],
                         type=parse_define, metavar="NAME[=VAL]", help="define a macro")
    command.add_argument("--diagnostics-format", choices=("text", "json"), default="text",
                         help="how errors and warnings are written to stderr")


def add_keyword_option(command: argparse.ArgumentParser) -> None:
    command.add_argument("-K", dest="keywords", action="append", default=None,
                         metavar="KEYWORD", help="enable KEYWORD of the surface's Keywords "
                         "block (repeatable): only that combination, each set not named "
                         "taking its first entry")


def chosen_keywords(path: str | Path, keywords: Sequence[str] | None) -> tuple[str, ...] | None:
    """The combination `-K` names for the surface at `path` (None without -K); an unknown
    keyword, or two of one set, raises CompileError."""
    if keywords is None:
        return None
    from shadergen.build.scene import surface_keywords
    from shadergen.semantics.keywords import KeywordError
    from shadergen.util.diagnostics import CompileError

    try:
        return surface_keywords(Path(path)).resolve(keywords)
    except KeywordError as error:
        raise CompileError(Diagnostic.error(f"{path}: {error} (-K)")) from None


def report(diagnostics: list[Diagnostic], fmt: str) -> None:
    if diagnostics:
        sys.stderr.write(render_json(diagnostics) if fmt == "json" else render_text(diagnostics))


def missing_file(path: str) -> Diagnostic | None:
    if not Path(path).is_file():
        return Diagnostic.error(f"no such file: '{path}'")
    return None


def parse_file(args: argparse.Namespace, path: str):
    from shadergen.frontend.parse import parse

    return parse(Path(path), include_dirs=args.include_dirs, defines=dict(args.defines))


def pass_names(template_dirs: Sequence[Path]) -> list[str]:
    """Pass folders, found without reading their manifests (that happens on a cache miss)."""
    from shadergen.util.resources import data_dir

    names: list[str] = []
    for root in [data_dir("templates"), *template_dirs]:
        folder = root / "passes"
        if folder.is_dir():
            names += [p.name for p in sorted(folder.iterdir())
                      if (p / "pass.toml").is_file() and p.name not in names]
    return names
