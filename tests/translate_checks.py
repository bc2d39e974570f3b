"""What the translate rule tests share: a compute program cross-checked by running it both
ways (shadergen's GLSL and glslang → SPIRV-Cross's GLSL of the same HLSL), and the located
error a refused construct gives."""

from __future__ import annotations

from pathlib import Path

import pytest

from shadergen.build.translate import Translation, translate
from shadergen.render.crosscheck import crosscheck_compute
from shadergen.util.diagnostics import CompileError, Severity

TOLERANCE = 1e-5  # floats; integers must be equal


def assert_equal(rows) -> None:
    """Every written resource of a cross-check agrees (and something was written)."""
    assert rows, "the program wrote nothing"
    for row in rows:
        assert row.kind in ("float", "integer"), row
        assert row.max_difference <= (TOLERANCE if row.kind == "float" else 0), row


def run_compute(tmp_path: Path, source: str, entry: str = "main") -> Translation:
    """Cross-check `source`'s compute entry; its translation."""
    path = tmp_path / "rule.hlsl"
    path.write_text(source)
    rows, _ = crosscheck_compute(path, entry)
    assert_equal(rows)
    return translate(path, "cs", entry, [], {})


def translated(tmp_path: Path, source: str, stage: str = "cs",
               entry: str = "main") -> Translation:
    """`source`'s translation (glslang has compiled its GLSL): what a refusal must not hit."""
    path = tmp_path / "good.hlsl"
    path.write_text(source)
    return translate(path, stage, entry, [], {})


def refusal(tmp_path: Path, source: str, stage: str = "cs",
            entry: str = "main") -> tuple[int, str]:
    """The line and message of the (first) error translating `source` gives."""
    path = tmp_path / "bad.hlsl"
    path.write_text(source)
    with pytest.raises(CompileError) as caught:
        translate(path, stage, entry, [], {})
    diagnostic = next(d for d in caught.value.diagnostics if d.severity is Severity.ERROR)
    assert diagnostic.location is not None
    return diagnostic.location.line, diagnostic.message
