"""`shadergen build --target spirv`: glslang's SPIR-V of every generated HLSL stage,
through the build's hashing, sharing, placement, cache and manifest."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from conftest import SAMPLES

from shadergen.build.cache import Cache
from shadergen.cli.main import main
from shadergen.codegen.reflection import schema
from shadergen.tools.glslang import compile_hlsl
from shadergen.tools.validate import validate_spirv

SEED = (SAMPLES / "seed.surf.hlsl").read_text()
SPIRV_MAGIC = bytes.fromhex("03022307")  # 0x07230203, little-endian
BUILD = ["build", "seed.surf.hlsl", "--pass", "material", "-q"]


@pytest.fixture
def work(tmp_path, monkeypatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "seed.surf.hlsl").write_text(SEED)
    return tmp_path


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_spirv_is_glslangs_compile_of_the_generated_hlsl(work):
    assert main([*BUILD, "-o", "spv", "--target", "spirv"]) == 0
    assert main([*BUILD, "-o", "hlsl", "--target", "hlsl", "--no-cache"]) == 0
    spv = _files(work / "spv" / "seed")
    assert {Path(n).suffix for n in spv} == {".spv", ".json"}
    modules = {n: data for n, data in spv.items() if n.endswith(".spv")}
    # the pixel shader does not depend on the mesh type: one module, shared
    assert sorted(modules) == ["material.instanced.vs.spv", "material.skinned.vs.spv",
                               "material.static.ps.spv", "material.static.vs.spv"]
    for name, data in modules.items():
        assert data[:4] == SPIRV_MAGIC and len(data) % 4 == 0
        assert validate_spirv(work / "spv" / "seed" / name).ok
        stage = "frag" if ".ps." in name else "vert"
        hlsl = work / "hlsl" / "seed" / name.replace(".spv", ".hlsl")
        assert compile_hlsl(hlsl, stage, "main") == data, name
    reflection = json.loads(spv["material.skinned.json"])
    assert reflection["spirv"]["vertex"] == {"file": "seed/material.skinned.vs.spv",
                                             "entry": "main"}
    assert reflection["spirv"]["pixel"]["file"] == "seed/material.static.ps.spv"
    assert reflection["spirv"]["geometry"] is None
    jsonschema.Draft202012Validator(schema()).validate(reflection)
    manifest = json.loads((work / "spv" / "shadergen-manifest.json").read_text())
    assert "seed/material.skinned.vs.spv" in manifest["files"]
    skinned = next(v for v in manifest["variants"] if v["mesh"] == "skinned")
    assert skinned["pixel"] == "seed/material.static.ps.spv"


def test_a_rebuild_changes_no_byte_and_the_cache_gives_the_same_modules(work, capsys):
    assert main([*BUILD, "-o", "out", "--target", "spirv"]) == 0
    folder = work / "out" / "seed"
    first = _files(folder)
    stamps = {p.name: p.stat().st_mtime_ns for p in folder.iterdir()}
    capsys.readouterr()
    assert main([*BUILD[:-1], "-o", "out", "--target", "spirv"]) == 0
    assert "0 built, 3 from cache" in capsys.readouterr().err
    assert _files(folder) == first
    assert {p.name: p.stat().st_mtime_ns for p in folder.iterdir()} == stamps  # not rewritten
    (folder / "material.static.ps.spv").unlink()  # a lost output comes back from the cache
    assert main([*BUILD, "-o", "out", "--target", "spirv"]) == 0
    assert _files(folder) == first
    assert main([*BUILD, "-o", "fresh", "--target", "spirv", "--no-cache"]) == 0
    assert _files(work / "fresh" / "seed") == first  # built again: the same bytes


def test_cache_entries_keep_binary_files_and_reject_damaged_ones(tmp_path):
    cache = Cache(tmp_path / "cache")
    module = SPIRV_MAGIC + bytes(range(256)) * 3  # not UTF-8
    cache.store("k", {"a.ps.spv": module, "a.json": "{}\n"})
    entry = cache.load("k")
    assert entry is not None and entry.files == {"a.ps.spv": module, "a.json": "{}\n"}
    (tmp_path / "cache" / "entries" / "k" / "a.ps.spv").write_bytes(module[:-4])
    assert cache.load("k") is None  # does not match its hash: never trusted


def test_an_error_only_glslang_finds_is_at_the_surface_line(work, capsys, checker_gap):
    text = SEED.replace("    output.glossiness = glossiness;\n",  # (see test_build.py)
                        "    float g = glossiness;\n"
                        "    g *= 0.5f;\n"
                        "    output.glossiness = g;\n")
    line = text.splitlines().index("    g *= 0.5f;") + 1
    (work / "seed.surf.hlsl").write_text(text)
    checker_gap("float g = glossiness;", "float h = glossiness;")
    assert main(["build", "seed.surf.hlsl", "--pass", "gbuffer", "--mesh", "static", "-o", "out",
                 "--target", "spirv"]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"seed.surf.hlsl:{line}:5: error: 'g': unknown variable\n"), err
    assert "Traceback" not in err
    assert not (work / "out" / "shadergen-manifest.json").exists()
