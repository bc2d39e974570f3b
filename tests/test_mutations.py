"""Seeded random edits of real shaders: the front end either accepts the result (and then
printing round-trips and type checking reports, never raises) or reports CompileError —
never any other exception."""

from __future__ import annotations

import random

import pytest
from conftest import CORPUS, GRAMMAR_CASES, SAMPLES

from shadergen import check, parse
from shadergen.frontend.printer import print_hlsl
from shadergen.util.diagnostics import CompileError, render_text

TEXTS = [p.read_text(encoding="utf-8") for p in sorted(
    [*CORPUS.glob("*.hlsl"), *GRAMMAR_CASES.glob("*.hlsl"), *SAMPLES.glob("*.hlsl")])]
PIECES = list("(){}[];,.:?<>=+-*/%&|^!~#\"'\\ \n\tax0") + [
    "float4", "struct", "typedef", "return", "else", "cbuffer", "Texture2D", "<<=", "/*", "*/",
    "//", "#define X(", "#if", "#endif", "\0", "\ufeff", "\r"]


def _mutate(rng: random.Random, text: str) -> str:
    chars = list(text)
    for _ in range(rng.randint(1, 4)):
        position = rng.randrange(len(chars) + 1)
        choice = rng.random()
        if choice < 0.4:
            del chars[position:position + rng.randint(1, 10)]
        elif choice < 0.85:
            chars.insert(position, rng.choice(PIECES))
        else:
            chars = chars[:position]
    return "".join(chars)


@pytest.mark.parametrize("seed", range(4))
def test_random_edits_never_crash(seed):
    rng = random.Random(seed)
    accepted = rejected = 0
    for _ in range(60):
        source = _mutate(rng, rng.choice(TEXTS))
        try:
            unit = parse(source)
        except CompileError as error:
            assert error.diagnostics and render_text(error.diagnostics)
            rejected += 1
            continue
        assert parse(print_hlsl(unit)) == unit
        render_text(check(source).diagnostics)
        accepted += 1
    assert accepted and rejected
