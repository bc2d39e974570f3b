"""Real HLSL that glslang accepts parses, and its printed form compiles to the same SPIR-V.

Each corpus file's first line says how to compile it:
`// glslang: -S frag -e main [-I dir] [-DX=1]`.
The printed text has its includes inlined and macros expanded, so it is compiled without them.
"""

from __future__ import annotations

import shlex

import pytest
from conftest import CORPUS

from shadergen import parse
from shadergen.glslang import compile_hlsl, strip_debug
from shadergen.printer import print_hlsl

FILES = sorted(CORPUS.glob("*.hlsl"))


def _header(path):
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("// glslang:"), f"{path.name}: first line must say how to compile it"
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


def test_corpus_is_big_enough():
    assert len(FILES) >= 12
    stages = {_header(p)[0] for p in FILES}
    assert stages >= {"vert", "frag", "comp"}


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_printed_shader_compiles_to_identical_spirv(path, tmp_path):
    stage, entry, includes, defines = _header(path)
    original = strip_debug(compile_hlsl(path, stage, entry, includes, defines))
    tree = parse(path, include_dirs=includes, defines=defines)
    printed = tmp_path / path.name
    printed.write_text(print_hlsl(tree), encoding="utf-8")
    assert strip_debug(compile_hlsl(printed, stage, entry)) == original
