"""`shadergen bench front-end`: the front end's time beside glslang's on the same large file.

The input is the pixel shaders of an HLSL corpus (default: the repository's
tests/hlsl/corpus), preprocessed and copied until it has `--lines` lines, each copy's
top-level names suffixed so the copies do not collide: one file that glslang compiles
whole (entry point `main_0`) and that shadergen preprocesses, parses and prints (what
`shadergen print` does) and checks.  Times are CPU seconds (this process, or glslang's
child process), the median of `--repeat` runs: on a shared machine wall time mostly
measures the neighbours.  Wall seconds are recorded beside them.

The parse is also split into phases, each path run side by side on the same text:
the lexer alone (tokens, no parser), lexer + LALR loop with no tree built, and the full
parse + AST, for the hand-written lexer (the real path) and for Lark's contextual lexer
(what the front end used before, still its path for syntax-error diagnostics); the AST
build's share is the difference of the last two.
"""

from __future__ import annotations

import argparse
import gc
import re
import resource
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from shadergen.bench.base import Benchmark, BenchResult, save_plot
from shadergen.bench.device import host

COLUMNS = ["stage", "lines", "cpu s", "wall s", "lines/s", "x glslang"]
DEFAULT_CORPUS = Path(__file__).resolve().parents[2] / "tests" / "hlsl" / "corpus"


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def median_of(function: Callable[[], Any], repeat: int) -> tuple[float, float]:
    """(CPU seconds, wall seconds), each the median of `repeat` runs."""
    cpus, walls = [], []
    for _ in range(repeat):
        cpu, wall = _cpu(), time.perf_counter()
        function()
        cpus.append(_cpu() - cpu)
        walls.append(time.perf_counter() - wall)
    return statistics.median(cpus), statistics.median(walls)


def _discard(children: list) -> None:
    return None


def parse_phases(text: str) -> list[tuple[str, Callable[[], Any]]]:
    """(name, function) for each parse phase of both lexers, on preprocessed `text`."""
    from shadergen.frontend import parser as front

    lark_parser = front._parser()
    fast = front._fast_lexer()
    lalr = fast.lalr
    no_tree = type(lalr.parser)(lalr._parse_table, dict.fromkeys(
        lark_parser.parser.parser_conf.callbacks, _discard))
    thread_class = type(lark_parser.parser.lexer.make_lexer_thread(""))
    names = front._TYPE_NAMES

    def fast_parse(parser: Any = None) -> Any:
        names.reset(text)
        return fast.parse(text, names, parser)

    def lark_no_tree() -> Any:
        names.reset(text)
        return no_tree.parse(thread_class.from_text(lark_parser.parser.lexer, text), "start")

    def lark_parse() -> Any:
        names.reset(text)
        return lark_parser.parse(text)

    def paused(function: Callable[[], Any]) -> Callable[[], Any]:
        def run() -> None:  # as parse_text does: the cyclic collector paused
            gc.disable()
            try:
                function()
            finally:
                names.reset("")
                gc.enable()
        return run

    return [("lex (hand-written lexer: tokens only)", paused(lambda: fast.scan(text))),
            ("lex + LALR, no tree (hand-written lexer)", paused(lambda: fast_parse(no_tree))),
            ("lex + LALR, no tree (Lark's contextual lexer)", paused(lark_no_tree)),
            ("parse + AST (Lark's contextual lexer)", paused(lark_parse)),
            ("parse + AST (hand-written lexer) = parse_text", paused(fast_parse))]


def top_level_names(unit: Any) -> set[str]:
    from shadergen.frontend import ast

    names: set[str] = set()
    for decl in unit.decls:
        if isinstance(decl, ast.FunctionDecl | ast.StructDecl):
            names.add(decl.name)
        elif isinstance(decl, ast.VarDecl | ast.TypedefDecl):
            names |= {d.name for d in decl.declarators}
        elif isinstance(decl, ast.BufferDecl):
            names.add(decl.name)
            for member in decl.members:
                names |= {d.name for d in member.declarators}
    return names


def renamed_copies(texts: list[str], lines: int) -> str:
    """The preprocessed `texts`, copied until there are `lines` lines, names suffixed `_<n>`.

    Chunk 0 is the first text's first copy, so its entry point `main` becomes `main_0`.
    """
    from shadergen.frontend.parser import parse_text

    patterns = []
    for text in texts:
        names = top_level_names(parse_text(text, None))
        patterns.append((text, re.compile(r"\b(" + "|".join(map(re.escape, sorted(names)))
                                          + r")\b")))
    chunks: list[str] = []
    total = 0
    while total < lines:
        for text, pattern in patterns:
            suffix = f"_{len(chunks)}"
            chunks.append(pattern.sub(lambda m, s=suffix: m.group(1) + s, text))
            total += text.count("\n")
    return "".join(chunks)


def pixel_shaders(corpus: Path) -> list[str]:
    """Preprocessed text of each pixel shader (`// glslang: -S frag -e main`) in `corpus`,
    leaving out those that define a function named like an intrinsic (renaming breaks them)."""
    from shadergen.frontend.parser import parse_text
    from shadergen.frontend.preprocessor import preprocess
    from shadergen.semantics.intrinsics import INTRINSIC_NAMES
    from shadergen.util.source import SourceFile
    from shadergen.util.test_support import corpus_header

    texts = []
    for path in sorted(corpus.glob("*.hlsl")):
        stage, entry, includes, defines = corpus_header(path)
        if stage != "frag" or entry != "main":
            continue
        text = preprocess(SourceFile.read(path), [path.parent, *includes], defines).text
        if not top_level_names(parse_text(text, None)) & INTRINSIC_NAMES:
            texts.append(text)
    return texts


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--lines", type=int, default=80_000,
                        help="size of the input file (default 80,000 lines)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS,
                        help="folder of corpus shaders with `// glslang:` headers")


def run(args: argparse.Namespace) -> BenchResult:
    from shadergen.frontend.parser import parse_text
    from shadergen.frontend.preprocessor import preprocess
    from shadergen.frontend.printer import print_hlsl
    from shadergen.semantics.checker import analyze
    from shadergen.tools.glslang import find_tool
    from shadergen.util.source import SourceFile

    text = renamed_copies(pixel_shaders(args.corpus), args.lines)
    lines = text.count("\n")
    tool = find_tool("glslangValidator")
    with tempfile.TemporaryDirectory(prefix="shadergen-bench-") as folder:
        source = Path(folder) / "big.hlsl"
        source.write_text(text, encoding="utf-8")
        command = ["-D", "-V", "-S", "frag", "-e", "main_0", "-o", str(Path(folder) / "o.spv"),
                   str(source)]

        def glslang() -> None:
            result = tool.run(command)
            if result.returncode != 0:
                raise RuntimeError("glslang rejected the benchmark input:\n"
                                   + result.stdout.decode(errors="replace")[-2000:])

        file = SourceFile(str(source), text)
        pre = preprocess(file)
        unit = parse_text(pre.text, pre.source_map)

        def print_path() -> None:
            done = preprocess(file)
            print_hlsl(parse_text(done.text, done.source_map))

        def check_path() -> None:
            done = preprocess(file)
            tree = parse_text(done.text, done.source_map)
            gc.disable()  # as parse_text does: the tree has no cycles to collect
            try:
                analyze(tree)
            finally:
                gc.enable()

        parse_text("float warm_up;", None)
        stages = [("glslangValidator (full compile to SPIR-V)", glslang),
                  ("preprocess", lambda: preprocess(file)),
                  *parse_phases(pre.text),
                  ("print (tree to text)", lambda: print_hlsl(unit)),
                  ("shadergen print (preprocess + parse + print)", print_path),
                  ("shadergen check (preprocess + parse + analysis)", check_path)]
        timings = [(name, *median_of(function, args.repeat)) for name, function in stages]
    by_name = {name: (cpu, wall) for name, cpu, wall in timings}
    for lexer in ("hand-written lexer", "Lark's contextual lexer"):
        whole = next(v for k, v in by_name.items() if k.startswith(f"parse + AST ({lexer})"))
        no_tree = by_name[f"lex + LALR, no tree ({lexer})"]
        timings.append((f"AST build (difference of the two, {lexer})",
                        whole[0] - no_tree[0], whole[1] - no_tree[1]))
    glslang_cpu = timings[0][1]
    rows = [{"stage": name, "lines": lines, "cpu s": cpu, "wall s": wall,
             "lines/s": round(lines / cpu) if cpu else None,
             "x glslang": cpu / glslang_cpu if glslang_cpu else None}
            for name, cpu, wall in timings]
    version = subprocess.run([tool.path, "--version"], capture_output=True, env=tool.env,
                             text=True).stdout.splitlines()[0]
    device = {**host(), "glslang": version.split(":", 1)[-1].strip()}
    return BenchResult("front-end", COLUMNS, rows, device,
                       [f"one {lines:,}-line file; CPU seconds, median of {args.repeat}"])


def plot(result: BenchResult, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [row["stage"] for row in result.rows]
    ratios = [row["x glslang"] for row in result.rows]
    figure, axes = plt.subplots(figsize=(8, 0.5 * len(names) + 1))
    axes.barh(names[::-1], ratios[::-1])
    axes.axvline(3.0, color="red", linestyle="--", label="goal: print ≤ 3× glslang")
    axes.set_xlabel("CPU time relative to glslang's full compile")
    axes.legend(loc="lower right")
    save_plot(figure, path, dpi=100)


BENCHMARK = Benchmark("front-end", "preprocess/parse/print/check time beside glslang's compile",
                      add_arguments, run, plot)
