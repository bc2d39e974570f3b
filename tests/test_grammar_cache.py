"""The grammar's table cache: read when valid, built again when stale or damaged, and never
in the way of a translation (each case in a fresh interpreter, its own cache folder)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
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


PYTHON = "py{}{}".format(*sys.version_info[:2])
OLD, RECENT = "0000000000000000", "1111111111111111"  # keys of other grammars' tables


@pytest.fixture(scope="module")
def warm(shaders, tmp_path_factory):
    """A cache folder after a first run, which found tables of other grammars: of each
    flavour one not written for two days, and of one flavour one written just now (another
    checkout's) and one for another Python; and that run's output."""
    home = tmp_path_factory.mktemp("warm")
    grammar = home / "shadergen" / "grammar"
    grammar.mkdir(parents=True)
    for name in (f"hlsl-cython-{PYTHON}-{OLD}", f"hlsl-lark-{PYTHON}-{OLD}",
                 f"hlsl-cython-{PYTHON}-{RECENT}", f"hlsl-lark-{PYTHON}-{RECENT}",
                 f"hlsl-cython-py20-{OLD}", f"hlsl-lark-py20-{OLD}"):
        table = grammar / f"{name}.lark-cache"
        table.write_bytes(b"another grammar's table")
        if RECENT not in name:
            os.utime(table, (time.time() - 2 * 86400,) * 2)
    output = _run(shaders, home)
    return home, output


def test_a_first_run_writes_the_table_and_removes_its_flavours_stale_ones(warm):
    home, output = warm
    assert "#version 450" in output and "unexpected character '@'" in output
    names = [table.name for table in _tables(home)]
    (new,) = [n for n in names if OLD not in n and RECENT not in n]
    flavour = new.split("-")[1]
    other = "lark" if flavour == "cython" else "cython"
    assert f"hlsl-{flavour}-{PYTHON}-{OLD}.lark-cache" not in names  # stale: removed
    assert f"hlsl-{flavour}-{PYTHON}-{RECENT}.lark-cache" in names  # another checkout's
    assert f"hlsl-{other}-{PYTHON}-{OLD}.lark-cache" in names  # not this flavour's
    assert f"hlsl-{flavour}-py20-{OLD}.lark-cache" in names  # another Python's
    assert len(names) == 6


@pytest.fixture
def table(warm):
    """The warm folder's table (Lark's key names its path: it is not moved), put back as it
    was after the test."""
    home, _ = warm
    (path,) = [t for t in _tables(home) if OLD not in t.name and RECENT not in t.name]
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
