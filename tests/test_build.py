"""`shadergen build`: files, exit codes, and who gets blamed for what."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import ROOT, SAMPLES

from shadergen.cli.main import main

SEED = (SAMPLES / "seed.surf.hlsl").read_text()
EXAMPLE_TEMPLATES = ROOT / "examples" / "templates"


def _surface(folder: Path, name: str, text: str) -> str:
    (folder / f"{name}.surf.hlsl").write_text(text)
    return f"{name}.surf.hlsl"


def _build(*args: str) -> int:
    return main(["build", *args])


@pytest.fixture
def work(tmp_path, monkeypatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


TOP_LEVEL = {".shadergen-cache", "shadergen-manifest.json", ".shadergen-manifest.json.lock"}


def test_build_writes_every_variant_once_and_nothing_else(work, capsys):
    assert _build(_surface(work, "seed", SEED), "-o", "out", "-q") == 0
    names = sorted(p.name for p in (work / "out" / "seed").iterdir())
    assert len([n for n in names if n.endswith(".json")]) == 12
    assert "depth.static.ps.hlsl" not in names  # opaque, no side effects: no pixel shader
    assert "material.instanced.vs.hlsl" in names
    # the gbuffer pixel shader does not depend on the mesh type: written once, shared
    assert "gbuffer.static.ps.hlsl" in names and "gbuffer.skinned.ps.hlsl" not in names
    skinned = json.loads((work / "out" / "seed" / "gbuffer.skinned.json").read_text())
    assert skinned["stages"]["pixel"]["file"] == "seed/gbuffer.static.ps.hlsl"
    assert skinned["stages"]["vertex"]["file"] == "seed/gbuffer.skinned.vs.hlsl"
    assert {p.name for p in (work / "out").iterdir()} == {"seed", *TOP_LEVEL}
    depth = json.loads((work / "out" / "seed" / "depth.static.json").read_text())
    assert depth["stages"]["pixel"] is None and "no side effects" in depth["pixel_shader_omitted"]
    assert capsys.readouterr().err == ""
    manifest = json.loads((work / "out" / "shadergen-manifest.json").read_text())
    assert len(manifest["variants"]) == 12
    assert all((work / "out" / f).is_file() for f in manifest["files"])


def test_pass_and_mesh_selection(work):
    assert _build(_surface(work, "seed", SEED), "-o", "out", "--pass", "gbuffer",
                  "--mesh", "skinned", "-q") == 0
    assert sorted(p.name for p in (work / "out" / "seed").iterdir()) == [
        "gbuffer.skinned.json", "gbuffer.skinned.ps.hlsl", "gbuffer.skinned.vs.hlsl"]
    reflection = json.loads((work / "out" / "seed" / "gbuffer.skinned.json").read_text())
    attributes = [(a["name"], a["semantic"], a["location"]) for a in
                  reflection["vertex_attributes"]]
    assert attributes == [("position", "POSITION", 0), ("normal", "NORMAL", 1),
                          ("boneIndices", "BLENDINDICES", 2), ("boneWeights", "BLENDWEIGHT", 3)]
    assert "Skinning" in [c["name"] for c in reflection["constant_buffers"]]


def test_a_pass_that_does_not_apply_is_skipped_with_a_warning(work, capsys):
    glass = str(SAMPLES / "glass.surf.hlsl")
    assert _build(glass, "-I", str(SAMPLES), "-o", "out", "--pass", "gbuffer",
                  "--pass", "forward", "--mesh", "static") == 0
    assert "pass 'gbuffer' does not apply to transparent surfaces" in capsys.readouterr().err
    assert sorted(p.name for p in (work / "out" / "glass").iterdir()) == [
        "forward.static.json", "forward.static.ps.hlsl", "forward.static.vs.hlsl"]


def test_glsl_targets(work):
    assert _build(_surface(work, "seed", SEED), "-o", "all", "--target", "all", "-q",
                  "--pass", "material") == 0
    names = sorted(p.name for p in (work / "all" / "seed").iterdir())
    assert "material.static.vs.glsl" in names and "material.static.vs.hlsl" in names
    reflection = json.loads((work / "all" / "seed" / "material.skinned.json").read_text())
    assert reflection["glsl"]["vertex"]["file"] == "seed/material.skinned.vs.glsl"
    assert reflection["glsl"]["pixel"]["file"] == "seed/material.static.ps.glsl"  # shared
    assert {s["name"] for s in reflection["glsl"]["combined_samplers"]} == {
        "diffuseTex_samplerLinear", "lightBuffer_samplerLinear"}
    assert _build(_surface(work, "seed", SEED), "-o", "glsl", "--target", "glsl", "-q",
                  "--pass", "material") == 0
    names = {p.suffix for p in (work / "glsl" / "seed").iterdir()}
    assert names == {".glsl", ".json"}


def test_unknown_pass_is_bad_usage(work, capsys):
    assert _build(_surface(work, "seed", SEED), "-o", "out", "--pass", "shadow") == 2
    assert "unknown pass 'shadow'; known passes:" in capsys.readouterr().err


def test_glslang_error_in_sufFunc_is_reported_at_the_surface_line(work, capsys, checker_gap):
    """An error only glslang finds points into the surface: glslang reads the declaration
    of `g` renamed (`checker_gap`), so the line after it names an unknown variable."""
    good = _surface(work, "seed", SEED)
    assert _build(good, "-o", "out") == 0
    before = {p.name: p.read_bytes() for p in (work / "out" / "seed").iterdir()}
    text = SEED.replace("    output.glossiness = glossiness;\n",
                        "    float g = glossiness;\n"
                        "    g *= 0.5f;\n"
                        "    output.glossiness = g;\n")
    line = text.splitlines().index("    g *= 0.5f;") + 1
    _surface(work, "seed", text)
    checker_gap("float g = glossiness;", "float h = glossiness;")
    capsys.readouterr()
    assert _build(good, "-o", "out", "--pass", "gbuffer", "--mesh", "static") == 1
    err = capsys.readouterr().err
    assert err.startswith(f"seed.surf.hlsl:{line}:5: error: 'g': unknown variable\n"
                          "    g *= 0.5f;\n"
                          f"{' ' * 4}^\n"), err
    assert "Traceback" not in err
    after = {p.name: p.read_bytes() for p in (work / "out" / "seed").iterdir()}
    assert after == before  # the failed build left the previous outputs alone
    assert {p.name for p in (work / "out").iterdir()} == {"seed", *TOP_LEVEL}


def _user_pass(root: Path, name: str, ps: str, manifest: str | None = None) -> Path:
    folder = root / "templates" / "passes" / name
    folder.mkdir(parents=True)
    (folder / "pass.toml").write_text(manifest or (
        f'description = "{name}"\n[[targets]]\nname = "color"\nsemantic = "SV_Target0"\n'
        'type = "float4"\n'))
    (folder / "ps.hlsl.j2").write_text(ps)
    return root / "templates"


def test_error_in_template_code_is_internal_and_keeps_the_file(work, capsys):
    templates = _user_pass(work, "broken", '{% extends frame %}\n'
                           "{% block outputs %}\n    result.color = notDeclaredAnywhere;\n"
                           "{% endblock %}\n")
    code = _build(_surface(work, "seed", SEED), "-o", "out", "--template-dir", str(templates),
                  "--pass", "broken", "--mesh", "static")
    err = capsys.readouterr().err
    assert code == 3, err
    assert "internal error" in err and "notDeclaredAnywhere" in err
    kept = work / "out" / "seed" / "broken.static.ps.hlsl"
    assert f"generated file kept at {Path('out') / 'seed' / kept.name}" in err
    assert "notDeclaredAnywhere" in kept.read_text()


def test_template_syntax_error_is_internal(work, capsys):
    templates = _user_pass(work, "typo", '{% extends frame %}\n{% block outputs %}\n')
    code = _build(_surface(work, "seed", SEED), "-o", "out", "--template-dir", str(templates),
                  "--pass", "typo", "--no-validate")
    err = capsys.readouterr().err
    assert code == 3
    assert "ps.hlsl.j2:2: template syntax error" in err


def test_bad_manifest_is_reported_at_its_line(work, capsys):
    manifest = 'description = "x"\npixel_shaders = "always"\n'
    templates = _user_pass(work, "odd", "", manifest=manifest)
    code = _build(_surface(work, "seed", SEED), "-o", "out", "--template-dir", str(templates))
    err = capsys.readouterr().err
    assert code == 1
    assert err.startswith(f"{templates / 'passes' / 'odd' / 'pass.toml'}:2:1: error: unknown key "
                          "'pixel_shaders'")


def test_example_user_pass_builds_and_validates(work):
    glass = str(SAMPLES / "glass.surf.hlsl")
    assert _build(glass, "-I", str(SAMPLES), "-o", "out", "--template-dir",
                  str(EXAMPLE_TEMPLATES), "--pass", "unlit") == 0
    text = (work / "out" / "glass" / "unlit.static.ps.hlsl").read_text()
    assert "result.color.rgb = surface.diffuse + float3(0.0f, 0.0f, 0.0f);" in text
    assert "result.color.a = surface.alpha;" in text


def _expect_error(work, capsys, text: str, *args: str) -> str:
    code = _build(_surface(work, "surf", text), "-o", "out", *args)
    err = capsys.readouterr().err
    assert code == 1, err
    assert not (work / "out" / "surf").exists()
    return err


def test_light_buffer_outside_the_material_pass_is_an_error(work, capsys):
    text = SEED.replace("lightFuncLPP", "lightFuncForward")
    err = _expect_error(work, capsys, text, "--pass", "forward")
    assert "'lightBuffer' is not available in pass 'forward'" in err
    line = text.splitlines().index(next(x for x in text.splitlines() if "lightBuffer.Sample" in x))
    assert f"surf.surf.hlsl:{line + 1}:" in err


def test_per_instance_matrices_are_vertex_only(work, capsys):
    text = SEED.replace("output.normal = input.normal;",
                        "output.normal = mul(float4(input.normal, 0), world).xyz;")
    err = _expect_error(work, capsys, text, "--mesh", "instanced")
    assert "'world' is per instance in the 'instanced' mesh type" in err


def test_pixel_only_operations_in_vtxFunc_are_an_error(work, capsys):
    text = SEED.replace("output.uv0 = input.uv0;", "output.uv0 = ddx(input.uv0);")
    err = _expect_error(work, capsys, text)
    assert "'ddx()' needs a pixel shader" in err


def test_check_reports_pixel_only_operations_with_the_call_chain(work, capsys):
    """`check` reports what `build` refuses before glslang: a Sample reached from vtxFunc
    through helpers, at the Sample, with the chain and each call site."""
    text = SEED.replace("VTX_FUNC_OUTPUT vtxFunc", "float bumpAt(float2 uv)\n{\n"
                        "    return diffuseTex.Sample(samplerLinear, uv).r;\n}\n"
                        "float3 lift(float3 p, float2 uv) { return p + bumpAt(uv); }\n"
                        "VTX_FUNC_OUTPUT vtxFunc").replace(
        "float4(input.position, 1)", "float4(lift(input.position, input.uv0), 1)")
    path = _surface(work, "surf", text)
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    line = text.splitlines().index("    return diffuseTex.Sample(samplerLinear, uv).r;") + 1
    assert f"surf.surf.hlsl:{line}:12: error: '.Sample()' needs a pixel shader" in err
    assert "(through vtxFunc \u2192 lift \u2192 bumpAt)" in err
    assert "note: 'lift' is called here" in err and "note: 'bumpAt' is called here" in err
    assert _build(path, "-o", "out") == 1  # build refuses it the same way
    assert "(through vtxFunc \u2192 lift \u2192 bumpAt)" in capsys.readouterr().err


def test_interpolant_semantics_and_flat_integers(work):
    text = SEED.replace("    output.uv0 = input.uv0;\n",
                        "    output.uv0 = input.uv0;\n"
                        "    output.frame = float3x3(input.normal, input.normal, input.normal);\n"
                        "    output.id = 3u;\n")
    assert _build(_surface(work, "surf", text), "-o", "out", "--pass", "forward",
                  "--mesh", "static", "--no-prune") == 0
    reflection = json.loads((work / "out" / "surf" / "forward.static.json").read_text())
    assert [(i["name"], i["semantic"], i["location"], i["interpolation"])
            for i in reflection["interpolants"]] == [
        ("normal", "TEXCOORD0", 0, "linear"), ("uv0", "TEXCOORD1", 1, "linear"),
        ("frame", "TEXCOORD2", 2, "linear"), ("id", "TEXCOORD5", 5, "nointerpolation"),
        ("worldPos", "TEXCOORD6", 6, "linear")]  # the built-in forward lighting's derived input


def test_two_surfaces_with_one_name_are_refused(work, capsys):
    (work / "a").mkdir()
    (work / "a" / "seed.surf.hlsl").write_text(SEED)
    code = _build("a/seed.surf.hlsl", _surface(work, "seed", SEED), "-o", "out")
    assert code == 1
    assert "would both write" in capsys.readouterr().err
