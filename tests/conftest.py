"""Shared fixtures: the repository layout and golden-file comparison with --update-golden."""

from __future__ import annotations

import atexit
import contextlib
import difflib
import os
import shutil
import tempfile
from pathlib import Path

import pytest

# The suite's caches (the grammar table, compiled templates) live in a folder of its own,
# never the user's: every process the tests start inherits it.
os.environ["XDG_CACHE_HOME"] = tempfile.mkdtemp(prefix="shadergen-test-cache-")
atexit.register(shutil.rmtree, os.environ["XDG_CACHE_HOME"], True)

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
GRAMMAR_CASES = ROOT / "tests" / "grammar_cases"
CORPUS = ROOT / "tests" / "hlsl" / "corpus"


def pytest_addoption(parser: pytest.Parser) -> None:
    # shadergen's own pytest plugin (shadergen/testing) may have registered it first
    with contextlib.suppress(ValueError):
        parser.addoption("--update-golden", action="store_true",
                         help="rewrite golden files from the current output "
                              "(then review the diff)")


class Golden:
    """Compares text against a committed file; with --update-golden, rewrites it instead."""

    def __init__(self, update: bool) -> None:
        self.update = update

    def check(self, path: Path, actual: str) -> None:
        if self.update or not path.exists():
            if not self.update:
                pytest.fail(f"golden file {path.relative_to(ROOT)} is missing: "
                            "run pytest --update-golden and review it")
            path.write_text(actual, encoding="utf-8")
            return
        expected = path.read_text(encoding="utf-8")
        if expected != actual:
            diff = "".join(difflib.unified_diff(
                expected.splitlines(keepends=True), actual.splitlines(keepends=True),
                fromfile=f"{path.name} (golden)", tofile=f"{path.name} (now)", n=2))
            pytest.fail(f"output differs from {path.relative_to(ROOT)}:\n{diff}"
                        "\n(if intended: pytest --update-golden, then review git diff)",
                        pytrace=False)


@pytest.fixture
def golden(request: pytest.FixtureRequest) -> Golden:
    return Golden(request.config.getoption("--update-golden"))


@pytest.fixture(scope="session")
def golden_programs(request: pytest.FixtureRequest):
    """The generated shaders' golden store (tests/golden_store.py); written at session end."""
    from golden_store import ProgramStore

    store = ProgramStore(ROOT / "tests" / "golden", request.config.getoption("--update-golden"))
    yield store
    store.write()


@pytest.fixture
def checker_gap(monkeypatch: pytest.MonkeyPatch):
    """Make glslang read `bad` wherever the generated HLSL has `good`: an error the checker
    did not see, as where it has a gap, for the tests of where glslang's messages land (the
    checker reports every error found so far itself)."""
    from shadergen.codegen.hlsl import backend as hlsl_backend
    from shadergen.codegen.spirv import backend as spirv_backend
    from shadergen.tools.validate import validate_hlsl

    def install(good: str, bad: str) -> None:
        def validate(path: Path, stage: str, entry: str = "main"):
            text = path.read_text(encoding="utf-8")
            path.write_text(text.replace(good, bad), encoding="utf-8")
            return validate_hlsl(path, stage, entry)

        for backend in (hlsl_backend, spirv_backend):
            monkeypatch.setattr(backend, "validate_hlsl", validate)

    return install
