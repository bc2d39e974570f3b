"""The front end's entry: `parse` (preprocess, then parse into the AST)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from shadergen.frontend import ast
from shadergen.frontend.ast import TranslationUnit
from shadergen.frontend.parser import parse_text
from shadergen.frontend.preprocessor import PreprocessedSource, preprocess
from shadergen.util.source import SourceFile


def load_source(source_or_path: str | Path) -> SourceFile:
    """A `Path`, or a `str` naming an existing file, is read; any other `str` is source text."""
    if isinstance(source_or_path, Path):
        return SourceFile.read(source_or_path)
    text = source_or_path
    if "\n" not in text and len(text) < 4096 and os.path.isfile(text):
        return SourceFile.read(text)
    return SourceFile("<input>", text.removeprefix("\ufeff"))


def preprocess_source(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
                      defines: Mapping[str, str] | None = None) -> PreprocessedSource:
    return preprocess(load_source(source_or_path), include_dirs, defines or {})


def parse(source_or_path: str | Path, include_dirs: Sequence[str | Path] = (),
          defines: Mapping[str, str] | None = None) -> TranslationUnit:
    """Preprocess and parse HLSL or a surface file; bad input raises `CompileError`."""
    pre = preprocess_source(source_or_path, include_dirs, defines)
    return parse_text(pre.text, pre.source_map)


def is_surface(unit: ast.TranslationUnit, path: str | None) -> bool:
    """`*.surf.hlsl` files are surfaces; so is source text with surface blocks or entries."""
    if path is not None and path != "<input>":
        return path.endswith(".surf.hlsl")
    return any(isinstance(d, ast.RenderTypeBlock | ast.ShaderConstantBlock |
                          ast.TextureResourceBlock | ast.TessellationBlock |
                          ast.KeywordsBlock) or
               (isinstance(d, ast.FunctionDecl) and d.name in ("vtxFunc", "sufFunc"))
               for d in unit.decls)
