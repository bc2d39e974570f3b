"""The grammar's table cache: read when valid, built again when stale or damaged, and never
in the way of a translation (each case in a fresh interpreter, its own cache folder)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from shadergen.util.resources import cache_folder

ROOT = Path(__file__).resolve().parent.parent

_PROGRAM = """
import sys
from shadergen.build.translate import translate
from shadergen.util.diagnostics import CompileError
good, bad = sys.argv[1:]
print(translate(good, "ps", "main", validate=False).text)
try:
    translate(bad, "ps", "main", validate=False)
except CompileError as error:  # read again with Lark's own lexer, from the loaded table
    print(error.diagnostics[0].message)
"""


@pytest.fixture(scope="module")
def shaders(tmp_path_factory):
    folder = tmp_path_factory.mktemp("shaders")
    (folder / "good.hlsl").write_text(
        "float4 main(float4 c : COLOR0) : SV_Target { return c * 2; }\n")
    (folder / "bad.hlsl").write_text(
        "float4 main() : SV_Target { float x = 1 @ 2; return x; }\n")
    return folder


def _run(shaders: Path, home: Path, **env: str) -> str:
    environment = {**os.environ, "XDG_CACHE_HOME": str(home), **env}
    environment.pop("SHADERGEN_NO_CACHE", None) if "SHADERGEN_NO_CACHE" not in env else None
    run = subprocess.run([sys.executable, "-c", _PROGRAM, str(shaders / "good.hlsl"),
                          str(shaders / "bad.hlsl")], capture_output=True, text=True,
                         cwd=ROOT, env=environment, check=True)
    assert run.stderr == ""
    return run.stdout


def _tables(home: Path) -> list[Path]:
    return sorted((home / "shadergen" / "grammar").glob("*.lark-cache"))


@pytest.fixture(scope="module")
def warm(shaders, tmp_path_factory):
    """A cache folder after a first run, which found two tables of an earlier grammar
    (one of this flavour, one of the other), and that run's output."""
    home = tmp_path_factory.mktemp("warm")
    grammar = home / "shadergen" / "grammar"
    grammar.mkdir(parents=True)
    for name in ("hlsl-cython-0000000000000000", "hlsl-lark-0000000000000000"):
        (grammar / f"{name}.lark-cache").write_bytes(b"an earlier grammar's table")
    output = _run(shaders, home)
    return home, output


def test_a_first_run_writes_the_table_and_removes_its_flavours_earlier_one(warm):
    home, output = warm
    assert "#version 450" in output and "unexpected character '@'" in output
    names = [table.name for table in _tables(home)]
    assert len(names) == 2
    flavour = [n for n in names if "0000000000000000" not in n][0].split("-")[1]
    other = "lark" if flavour == "cython" else "cython"
    assert f"hlsl-{other}-0000000000000000.lark-cache" in names  # not this flavour's
    assert f"hlsl-{flavour}-0000000000000000.lark-cache" not in names


@pytest.fixture
def table(warm):
    """The warm folder's table (Lark's key names its path: it is not moved), put back as it
    was after the test."""
    home, _ = warm
    (path,) = [t for t in _tables(home) if "0000000000000000" not in t.name]
    good = path.read_bytes()
    yield home, path, good
    path.write_bytes(good)


def test_a_valid_table_is_read_not_written(warm, shaders, table):
    home, path, good = table
    os.utime(path, ns=(1, 1))
    assert _run(shaders, home) == warm[1]
    assert path.stat().st_mtime_ns == 1 and path.read_bytes() == good


@pytest.mark.parametrize("damage", ["truncated", "stale key"])
def test_a_damaged_or_stale_table_is_built_again_and_rewritten(warm, shaders, table, damage):
    home, path, good = table
    if damage == "truncated":
        path.write_bytes(good[:len(good) // 2])
    else:  # Lark's key is the first line: another grammar's or options' table
        path.write_bytes(b"0" * 64 + good[good.index(b"\n"):])
    assert _run(shaders, home) == warm[1]
    assert path.read_bytes()[:65] == good[:65] and len(path.read_bytes()) > len(good) // 2


def test_without_a_cache_nothing_is_written(shaders, tmp_path):
    assert _run(shaders, tmp_path, SHADERGEN_NO_CACHE="1").startswith("#version 450")
    assert not (tmp_path / "shadergen").exists()


def test_a_cache_folder_that_cannot_be_made_is_no_cache(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "file"))
    monkeypatch.delenv("SHADERGEN_NO_CACHE", raising=False)
    assert cache_folder("grammar") is None
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache_folder("grammar") == tmp_path / "shadergen" / "grammar"
    monkeypatch.setenv("SHADERGEN_NO_CACHE", "1")
    assert cache_folder("grammar") is None
