"""Real HLSL that glslang accepts parses, and its printed form compiles to the same SPIR-V.

Each corpus file's first line says how to compile it:
`// glslang: -S frag -e main [-I dir] [-DX=1]`.
The printed text has its includes inlined and macros expanded, so it is compiled without them.
"""

from __future__ import annotations

import pytest
from conftest import CORPUS

from shadergen import parse
from shadergen.frontend.printer import print_hlsl
from shadergen.tools.glslang import compile_hlsl, strip_debug
from shadergen.util.test_support import corpus_header

FILES = sorted(CORPUS.glob("*.hlsl"))


def test_corpus_is_big_enough():
    assert len(FILES) >= 12
    stages = {corpus_header(p)[0] for p in FILES}
    assert stages >= {"vert", "frag", "comp"}


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_printed_shader_compiles_to_identical_spirv(path, tmp_path):
    stage, entry, includes, defines = corpus_header(path)
    original = strip_debug(compile_hlsl(path, stage, entry, includes, defines))
    tree = parse(path, include_dirs=includes, defines=defines)
    printed = tmp_path / path.name
    printed.write_text(print_hlsl(tree), encoding="utf-8")
    assert strip_debug(compile_hlsl(printed, stage, entry)) == original
