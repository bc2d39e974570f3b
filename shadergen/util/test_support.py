"""Helpers shared by the test suite and the benchmarks (kept in the package so both import it)."""

from __future__ import annotations

import shlex
from pathlib import Path


def corpus_header(path: Path) -> tuple[str | None, str, list[Path], dict[str, str]]:
    """(stage, entry, include dirs, defines) from a corpus file's `// glslang: ...` first line."""
    first = path.read_text(encoding="utf-8").splitlines()[0]
    if not first.startswith("// glslang:"):
        raise ValueError(f"{path.name}: first line must say how to compile it")
    words = shlex.split(first[len("// glslang:"):])
    stage, entry, includes, defines = None, "main", [], {}
    index = 0
    while index < len(words):
        word = words[index]
        if word in ("-S", "-e", "-I"):
            value = words[index + 1]
            index += 2
            if word == "-S":
                stage = value
            elif word == "-e":
                entry = value
            else:
                includes.append(path.parent / value)
            continue
        if word.startswith("-I"):
            includes.append(path.parent / word[2:])
        elif word.startswith("-D"):
            name, _, value = word[2:].partition("=")
            defines[name] = value or "1"
        index += 1
    return stage, entry, includes, defines
