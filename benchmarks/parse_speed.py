"""Front-end throughput: lines/s for preprocess, parse and parse+AST, beside glslang.

Builds a large input from the samples and the HLSL corpus (each copy's top-level names
suffixed so the copies do not collide), then times, side by side in one run:

  preprocess            shadergen's preprocessor on the raw files (includes, macros)
  parse (Lark tree)     the same grammar without the tree builder: Lark's own tree
  parse+AST             shadergen's parser building AST nodes (the real path)
  check                 parse + semantic analysis, file by file (what `shadergen check` does)
  ... each with lark-cython and with pure-Python Lark

and, on the compilable part (the pixel-shader corpus, same text for both), shadergen's
preprocess+parse+AST against glslangValidator's full compile of that text.

    python benchmarks/parse_speed.py [--copies N] [--repeat R] [--plot FILE.png]
"""

from __future__ import annotations

import argparse
import gc
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import lark  # noqa: E402

from shadergen.frontend import ast  # noqa: E402
from shadergen.frontend import parser as sg_parser  # noqa: E402
from shadergen.frontend.parse import parse  # noqa: E402
from shadergen.frontend.preprocessor import preprocess  # noqa: E402
from shadergen.semantics.check import check  # noqa: E402
from shadergen.semantics.intrinsics import INTRINSIC_NAMES  # noqa: E402
from shadergen.tools.glslang import find_tool  # noqa: E402
from shadergen.util import resources  # noqa: E402
from shadergen.util.source import SourceFile  # noqa: E402
from shadergen.util.test_support import corpus_header  # noqa: E402

CORPUS = ROOT / "tests" / "hlsl" / "corpus"
SAMPLES = ROOT / "samples"


def _include_dirs(path: Path) -> list[Path]:
    return [path.parent, path.parent / "include"]


def _defines(path: Path) -> dict[str, str]:
    """The `-DNAME=VAL` flags of a corpus file's `// glslang:` header line."""
    return corpus_header(path)[3] if path.parent == CORPUS else {}


def _top_level_names(unit: ast.TranslationUnit) -> set[str]:
    names: set[str] = set()
    for decl in unit.decls:
        if isinstance(decl, ast.FunctionDecl | ast.StructDecl):
            names.add(decl.name)
        elif isinstance(decl, ast.VarDecl | ast.TypedefDecl):
            names |= {d.name for d in decl.declarators}
        elif isinstance(decl, ast.BufferDecl | ast.ShaderConstantBlock | ast.TextureResourceBlock):
            if isinstance(decl, ast.BufferDecl):
                names.add(decl.name)
            for member in decl.members:
                names |= {d.name for d in member.declarators}
    return names


def _defines_intrinsic(path: Path) -> bool:
    """A file that overloads an intrinsic by name cannot be renamed into copies safely."""
    text = preprocess(SourceFile.read(path), _include_dirs(path), _defines(path)).text
    return bool(_top_level_names(sg_parser.parse_text(text, None)) & INTRINSIC_NAMES)


def _renamed_copies(files: list[Path], copies: int) -> str:
    """Preprocessed text of every file, `copies` times, each chunk's names suffixed `_<n>`.

    Chunk 0 is the first file's first copy, so its entry point is `main_0`.
    """
    texts = []
    for path in files:
        text = preprocess(SourceFile.read(path), _include_dirs(path), _defines(path)).text
        names = _top_level_names(sg_parser.parse_text(text, None))
        texts.append((text, re.compile(r"\b(" + "|".join(sorted(map(re.escape, names))) + r")\b")))
    chunks = []
    for _ in range(copies):
        for text, pattern in texts:
            suffix = f"_{len(chunks)}"
            chunks.append(pattern.sub(lambda m, s=suffix: m.group(1) + s, text))
    return "".join(chunks)


def _best(function, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def _lark_tree_parser(plugins: dict) -> lark.Lark:
    """The same grammar and lexer hack, but Lark building its own Tree (no AST builder)."""
    parser = lark.Lark(resources.grammar_text("hlsl.lark"), parser="lalr", lexer="contextual",
                       postlex=sg_parser._AlwaysAcceptIdentifiers(),
                       lexer_callbacks={"IDENTIFIER": sg_parser._TYPE_NAMES},
                       maybe_placeholders=True, _plugins=plugins)
    parser.parser.lexer = parser.parser.lexer.lexer
    return parser


def _use_lark_cython(enabled: bool) -> None:
    """Make shadergen's own parser (built on first use) use lark-cython or pure Lark."""
    if enabled:
        os.environ.pop("SHADERGEN_PURE_LARK", None)
    else:
        os.environ["SHADERGEN_PURE_LARK"] = "1"
    sg_parser._parser.cache_clear()


def _without_gc(function):
    """Run with the cyclic collector paused, as shadergen's parse_text does."""
    def run() -> None:
        gc.disable()
        try:
            function()
        finally:
            gc.enable()
    return run


def main() -> int:
    options = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    options.add_argument("--copies", type=int, default=40)
    options.add_argument("--repeat", type=int, default=3)
    options.add_argument("--plot", type=Path,
                         default=ROOT / "benchmarks" / "results" / "parse_speed.png")
    args = options.parse_args()

    raw_files = sorted([*SAMPLES.glob("*.surf.hlsl"), *CORPUS.glob("*.hlsl")])
    big = _renamed_copies(raw_files, args.copies)
    lines = big.count("\n")
    raw_lines = sum(p.read_text(encoding="utf-8").count("\n") for p in raw_files)

    try:
        import lark_cython
        cython_plugins = lark_cython.plugins
    except ImportError:
        cython_plugins = None

    rows: list[tuple[str, float, int]] = []

    def preprocess_raw() -> None:
        for _ in range(args.copies):
            for path in raw_files:
                preprocess(SourceFile.read(path), _include_dirs(path), _defines(path))

    rows.append(("preprocess (raw files, includes+macros)",
                 _best(preprocess_raw, args.repeat), raw_lines * args.copies))
    big_file = SourceFile("<big>", big)
    rows.append(("preprocess (large input)",
                 _best(lambda: preprocess(big_file), args.repeat), lines))

    variants = [("lark-cython", cython_plugins)] if cython_plugins is not None else []
    variants.append(("pure Lark", {}))
    for label, plugins in variants:
        tree_parser = _lark_tree_parser(plugins)

        def parse_tree(p=tree_parser) -> None:
            sg_parser._TYPE_NAMES.reset(big)
            p.parse(big)

        _use_lark_cython(bool(plugins))
        sg_parser.parse_text("float warm_up;", None)
        rows.append((f"parse, Lark tree ({label})", _best(_without_gc(parse_tree), args.repeat),
                     lines))
        rows.append((f"parse+AST ({label})",
                     _best(lambda: sg_parser.parse_text(big, None), args.repeat), lines))

        def parse_ast_with_gc() -> None:
            sg_parser._TYPE_NAMES.reset(big)
            sg_parser._parser().parse(big)

        rows.append((f"parse+AST ({label}, GC not paused)",
                     _best(parse_ast_with_gc, args.repeat), lines))
    _use_lark_cython(cython_plugins is not None)

    def per_file(function) -> None:
        for _ in range(args.copies):
            for path in raw_files:
                function(path, _include_dirs(path), _defines(path))

    # counted in preprocessed lines: each file's includes are parsed and checked with it
    file_lines = sum(preprocess(SourceFile.read(p), _include_dirs(p), _defines(p)).text.count("\n")
                     for p in raw_files) * args.copies
    rows.append(("parse, file by file", _best(lambda: per_file(parse), args.repeat), file_lines))
    rows.append(("check (parse + analysis), file by file",
                 _best(lambda: per_file(check), args.repeat), file_lines))

    print(f"python {platform.python_version()}, lark {lark.__version__}, "
          f"{os.cpu_count()} cpus; large input: {lines:,} lines "
          f"({len(raw_files)} files x {args.copies} copies), best of {args.repeat}")
    print()
    print(f"{'stage':<44} {'seconds':>9} {'lines/s':>11}")
    for name, seconds, count in rows:
        print(f"{name:<44} {seconds:9.3f} {count / seconds:11,.0f}")

    _versus_glslang(args)
    if args.plot:
        _plot(rows, args.plot)
    return 0


def _versus_glslang(args: argparse.Namespace) -> None:
    """Same text for both: the pixel-shader corpus, renamed copies, compiled as one file."""
    pixel = [p for p in sorted(CORPUS.glob("*.hlsl")) if corpus_header(p)[0] == "frag"
             and not _defines_intrinsic(p)]
    copies = max(1, args.copies // 4)
    text = _renamed_copies(pixel, copies)
    lines = text.count("\n")
    entry = "main_0"
    tool = find_tool("glslangValidator")
    with tempfile.TemporaryDirectory() as folder:
        source = Path(folder) / "big.hlsl"
        source.write_text(text, encoding="utf-8")
        command = ["-D", "-V", "-S", "frag", "-e", entry, "-o", str(Path(folder) / "o.spv"),
                   str(source)]

        def glslang() -> None:
            result = tool.run(command)
            if result.returncode != 0:
                raise SystemExit("glslang failed on the benchmark input:\n"
                                 + result.stdout.decode(errors="replace")[-2000:])

        def ours() -> None:
            pre = preprocess(SourceFile(str(source), text))
            sg_parser.parse_text(pre.text, pre.source_map)

        glslang_time = _best(glslang, args.repeat)
        ours_time = _best(ours, args.repeat)
    version = subprocess.run([tool.path, "--version"], capture_output=True, env=tool.env,
                             text=True).stdout.splitlines()[0]
    print()
    print(f"same input for both: {len(pixel)} pixel shaders x {copies} copies = {lines:,} lines; "
          f"{version}")
    print(f"{'':<44} {'seconds':>9} {'lines/s':>11}")
    print(f"{'glslangValidator (parse+compile to SPIR-V)':<44} {glslang_time:9.3f} "
          f"{lines / glslang_time:11,.0f}")
    print(f"{'shadergen preprocess+parse+AST':<44} {ours_time:9.3f} {lines / ours_time:11,.0f}")
    print(f"shadergen's front end takes {ours_time / glslang_time:.2f}x glslang's time "
          f"on the same text")


def _plot(rows: list[tuple[str, float, int]], path: Path) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"\n(matplotlib not installed: no plot written to {path})")
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    names = [r[0] for r in rows]
    rates = [r[2] / r[1] for r in rows]
    figure, axes = plt.subplots(figsize=(8, 0.5 * len(rows) + 1))
    axes.barh(names[::-1], rates[::-1])
    axes.axvline(20000, color="red", linestyle="--", label="goal: 20,000 lines/s parse+AST")
    axes.set_xscale("log")
    axes.set_xlabel("lines / second (log scale)")
    axes.legend(loc="lower right")
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    print(f"\nplot: {path}")


if __name__ == "__main__":
    sys.exit(main())
