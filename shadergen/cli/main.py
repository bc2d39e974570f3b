"""The `shadergen` command line: one module per command, each adding its subparser.

Exit codes (DESIGN §5): 0 ok, 1 errors in the user's input, 2 bad usage,
3 a tool or internal failure.  Bad input never shows a Python traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
import traceback
from collections.abc import Callable, Sequence

from shadergen.cli.common import EXIT_INTERNAL, ArgumentParser
from shadergen.util.cancel import CANCELLED
from shadergen.util.version import __version__

# The modules of shadergen.cli that add the commands, in --help's order: each is imported
# only when its command runs (or --help lists them all), since importing every one cost
# more than a single translation.
COMMANDS = ("check", "build", "merge", "explain", "crosscheck", "render", "translate", "truth",
            "bake", "bench")
_ALSO = {"print": "check"}  # commands a module adds beside the one it is named after


def _build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser; when `argv` names a command, with that command's subparser only:
    adding them all imports every benchmark, which took longer than a no-op build."""
    parser = ArgumentParser(prog="shadergen", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"shadergen {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND",
                                     parser_class=ArgumentParser)
    commands.required = True
    named = _named(sys.argv[1:] if argv is None else argv)
    for command in COMMANDS:
        if named is None or command == named:
            importlib.import_module(f"shadergen.cli.{command}").add_parser(commands)
    return parser


def _named(argv: Sequence[str]) -> str | None:
    """The module of the command `argv` starts with (None: no command, or an unknown one)."""
    first = next((word for word in argv if not word.startswith("-")), None)
    if first in COMMANDS:
        return first
    return _ALSO.get(first) if first is not None else None


def _with_deep_stack(function: Callable[[], int]) -> int:
    """Run `function` on a thread with a large stack and recursion limit.

    Trees walked recursively (printing, later stages) are as deep as the input's
    nesting; 20,000 nested parentheses must print, not crash.
    """
    result: list[int] = []
    failure: list[BaseException] = []

    def target() -> None:
        # Ctrl-C must reach the main thread, waiting in join(): blocked here, and so in
        # every thread and process this one starts, the kernel cannot deliver it elsewhere
        # (where it would wait unseen until the work is done).
        if hasattr(signal, "pthread_sigmask"):
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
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


# optional packages, by the extra of pyproject.toml that installs them
_EXTRAS = {"numpy": "render", "moderngl": "render", "PIL": "render", "embreex": "render",
           "scipy": "render", "xatlas": "bake", "matplotlib": "bench"}
_RECURSION_LIMIT = 400_000
_STACK_BYTES = 1024 * 1024 * 1024


def main(argv: Sequence[str] | None = None) -> int:
    args = _build_parser(argv).parse_args(argv)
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
    except Exception as error:  # a shadergen bug: say so, keep the details for the report
        if isinstance(error, ModuleNotFoundError) and error.name in _EXTRAS:
            sys.stderr.write(f"shadergen: error: '{args.command}' needs {error.name}, which is "
                             f"not installed: pip install -e '.[{_EXTRAS[error.name]}]' (or "
                             "'.[all]' for every command)\n")
            return EXIT_INTERNAL
        sys.stderr.write("shadergen: internal error (a bug in shadergen; please report it)\n")
        if os.environ.get("SHADERGEN_DEBUG"):
            traceback.print_exc()
        else:
            last = traceback.format_exc().strip().splitlines()[-1]
            sys.stderr.write(f"  {last}\n  (set SHADERGEN_DEBUG=1 for the full traceback)\n")
        return EXIT_INTERNAL

if __name__ == "__main__":
    sys.exit(main())
