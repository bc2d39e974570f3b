"""The generator on every sample: golden files, glslang validation, reflection vs glslang.

Every sample × pass × mesh type is generated once per session (paths relative
to the repository root, as a user would give them, so `#line` names are
stable), compared with `tests/golden/` (shaders once per
distinct program, see tests/golden_store.py), compiled by glslang's HLSL
front end and checked against the reflection's schema and glslang's own
reflection.
"""

from __future__ import annotations

import json
import os
import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import jsonschema
import pytest
from conftest import ROOT
from test_layout import parse_glslang_reflection

from shadergen.build.driver import generate
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import BUILTIN_PASSES, discover_passes
from shadergen.codegen.program import Variant
from shadergen.codegen.reflection import schema
from shadergen.codegen.stages import stage_of_file
from shadergen.tools.glslang import find_tool
from shadergen.tools.validate import validate_hlsl

GOLDEN = ROOT / "tests" / "golden" / "generated"
SAMPLE_FILES = sorted(p.relative_to(ROOT).as_posix()
                      for folder in ("samples", "tests/surfaces")
                      for p in (ROOT / folder).glob("*.surf.hlsl"))


def _generate_all() -> dict[str, list[Variant]]:
    previous = os.getcwd()
    os.chdir(ROOT)
    try:
        passes = list(discover_passes().values())
        out = {}
        for path in SAMPLE_FILES:
            variants, diagnostics = generate(path, passes, list(MESH_TYPES), ["samples"],
                                             targets=("hlsl", "glsl"))
            assert not diagnostics, [d.message for d in diagnostics]  # no errors, no warnings
            out[path] = variants
        return out
    finally:
        os.chdir(previous)


@pytest.fixture(scope="session")
def variants() -> dict[str, list[Variant]]:
    return _generate_all()


@pytest.fixture(scope="session")
def written(variants, tmp_path_factory) -> list[tuple[Path, Variant]]:
    """Every generated file on disk (validation reads files), with its variant."""
    folder = tmp_path_factory.mktemp("generated")
    files = []
    for surface_variants in variants.values():
        for variant in surface_variants:
            (folder / variant.surface).mkdir(exist_ok=True)
            for name, text in variant.files.items():
                path = folder / variant.surface / name
                path.write_text(text, encoding="utf-8")
                files.append((path, variant))
    return files


def _shaders(written):
    return [(p, v) for p, v in written if p.suffix == ".hlsl"]


def _glsl_shaders(written):
    return [(p, v) for p, v in written if p.suffix == ".glsl"]


def _stage(path: Path) -> str:
    """glslang's -S name of a generated file (vs, hs, ds, gs, ps)."""
    found = stage_of_file(path.name)
    assert found is not None, path.name
    return found.glslang


def test_every_sample_gets_every_applicable_variant(variants):
    for path, surface_variants in variants.items():
        keys = {(v.pass_name, v.mesh) for v in surface_variants}
        transparent = "glass" in path
        passes = ("forward",) if transparent else BUILTIN_PASSES
        assert keys == {(p, m) for p in passes for m in MESH_TYPES}, path


@pytest.mark.parametrize("sample", SAMPLE_FILES)
def test_generated_files_match_golden(sample, variants, golden, golden_programs):
    """Reflection JSON per variant; shaders once per distinct program (tests/golden_store.py)."""
    surface_variants = variants[sample]
    folder = GOLDEN / surface_variants[0].surface
    folder.mkdir(parents=True, exist_ok=True)
    expected = set()
    for variant in surface_variants:
        name = f"{variant.stem}.json"
        golden.check(folder / name, variant.files[name])
        expected.add(name)
    golden_programs.check_variants(surface_variants[0].surface, surface_variants)
    stale = {p.name for p in folder.iterdir()} - expected
    assert not stale, f"golden files no variant produces any more: {sorted(stale)}"


def test_every_generated_shader_compiles_with_glslang(written):
    shaders = _shaders(written)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda s: (s[0], validate_hlsl(s[0], _stage(s[0]))), shaders))
    failures = [(p.name, r.user_errors, r.internal_errors) for p, r in results if not r.ok]
    assert not failures
    assert len(results) == len(shaders) > 150


def test_every_generated_glsl_shader_compiles_with_glslang(written):
    from shadergen.tools.validate import validate_glsl

    shaders = _glsl_shaders(written)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda s: (s[0], validate_glsl(s[0], _stage(s[0]))), shaders))
    assert not [(p.name, r.internal_errors) for p, r in results if not r.ok]
    assert len(results) > 150


def test_reflection_matches_the_schema(written):
    validator = jsonschema.Draft202012Validator(schema())
    for path, _ in written:
        if path.suffix == ".json":
            errors = [e.message for e in validator.iter_errors(json.loads(path.read_text()))]
            assert not errors, (path.name, errors)


_LOCATION = re.compile(r"Decorate \d+\((attributes|input|@entryPointOutput)\.(\w+)\) "
                       r"Location (\d+)$")


def _glslang_reflection(path: Path) -> tuple[dict, dict[tuple[str, str], int]]:
    run = find_tool("glslangValidator").run(
        ["-D", "-V", "-S", _stage(path), "-e", "main", "-l", "-q", "-H", "-o", os.devnull,
         str(path)])
    text = run.stdout.decode()
    assert run.returncode == 0, text
    locations = {}
    for line in text.splitlines():
        if match := _LOCATION.search(line.strip()):
            locations[match[1], match[2]] = int(match[3])
    return parse_glslang_reflection(text), locations


def test_reflection_agrees_with_glslangs_reflection(written):
    """Offsets, block sizes, bindings and locations as glslang compiled them."""
    shaders = _shaders(written)
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        compiled = list(pool.map(lambda s: (s, _glslang_reflection(s[0])), shaders))
    checked_members = checked_locations = 0
    for (path, variant), (uniforms, locations) in compiled:
        reflection = variant.reflection
        stage = stage_of_file(path.name).name
        tessellated = reflection["stages"].get("domain") is not None
        for cbuffer in reflection["constant_buffers"]:
            if stage not in cbuffer["stages"]:
                continue
            block = uniforms[cbuffer["name"]]
            assert block["binding"] == cbuffer["slot"], (path.name, cbuffer["name"])
            last = cbuffer["members"][-1]
            assert block["size"] <= cbuffer["size"], (path.name, cbuffer["name"])
            if last["name"] in uniforms and "[" not in last["type"] and \
                    "x" not in last["type"][-3:]:  # glslang sizes trailing arrays std140-style
                assert block["size"] == cbuffer["size"], (path.name, cbuffer["name"])
            for member in cbuffer["members"]:
                if member["name"] in uniforms:  # glslang lists only what the code reads
                    assert uniforms[member["name"]]["offset"] == member["offset"], \
                        (path.name, member["name"])
                    checked_members += 1
        for texture in reflection["textures"] + reflection["samplers"]:
            if stage in texture["stages"] and texture["name"] in uniforms:
                assert uniforms[texture["name"]]["binding"] == texture["slot"], texture["name"]
        if stage == "hull" or (stage == "vertex" and tessellated):  # control points
            locations = {k: v for k, v in locations.items() if k[0] == "attributes"}
        if stage in ("vertex", "domain"):
            wanted = {("attributes", a["name"]): a["location"]
                      for a in reflection["vertex_attributes"]}
            wanted |= {("@entryPointOutput", i["name"]): i["location"]
                       for i in reflection["interpolants"]}
        else:
            wanted = {("input", i["name"]): i["location"] for i in reflection["interpolants"]}
            wanted |= {("@entryPointOutput", t["name"]): int(t["semantic"][len("SV_Target"):])
                       for t in reflection["render_targets"]}
        for key, location in locations.items():
            assert wanted.get(key) == location, (path.name, key)
            checked_locations += 1
        if stage == "vertex":  # every attribute reaches the vertex shader's interface
            assert {k for k in locations if k[0] == "attributes"} == \
                {k for k in wanted if k[0] == "attributes"}, path.name
    assert checked_members > 500 and checked_locations > 300


def test_output_is_deterministic(variants):
    again = _generate_all()
    for path, surface_variants in variants.items():
        assert [v.files for v in again[path]] == [v.files for v in surface_variants]


def _names_in(text: str) -> set[str]:
    return set(re.findall(r"[A-Za-z_]\w*", "\n".join(
        ln for ln in text.splitlines() if not ln.startswith(("#line", "//")))))


def test_material_parameters_agree_with_the_buffers_and_the_code(variants):
    """Zero disagreement: a material parameter's `used` is its cbuffer member's `used` (or
    its texture being bound), which is whether the generated code names it; its offset and
    register are the same in every variant of the surface."""
    disagreements = []
    for surface_variants in variants.values():
        places: dict[str, set] = {}
        for variant in surface_variants:
            reflection = variant.reflection
            names = set().union(*(_names_in(s.text) for s in variant.stages))
            members = {m["name"]: m for b in reflection["constant_buffers"]
                       if b["name"] == "Material" for m in b["members"]}
            textures = {t["name"]: t for t in reflection["textures"]}
            for member in members.values():
                if member["used"] != (member["name"] in names):
                    disagreements.append((variant.stem, "member", member["name"]))
            for param in reflection["material_parameters"]:
                name = param["name"]
                if param["register"] is not None:
                    expected = name in textures
                    if expected and textures[name]["register"] != param["register"]:
                        disagreements.append((variant.stem, "register", name))
                else:
                    expected = name in members and members[name]["used"]
                    if name in members and members[name]["offset"] != param["offset"]:
                        disagreements.append((variant.stem, "offset", name))
                if param["used"] != expected or param["used"] != (name in names):
                    disagreements.append((variant.stem, "used", name))
                places.setdefault(name, set()).add((param["offset"], param["register"]))
        disagreements += [(surface_variants[0].surface, "moves", n) for n, p in places.items()
                          if len(p) != 1 or p == {(None, None)}]
    assert not disagreements
