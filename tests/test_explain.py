"""`shadergen explain`: every removal is listed, every kept item has its chain."""

from __future__ import annotations

import json

from conftest import ROOT

from shadergen.cli.main import main

SEED = "samples/seed.surf.hlsl"


def _explain(capsys, monkeypatch, *args: str) -> tuple[int, str]:
    monkeypatch.chdir(ROOT)
    code = main(["explain", *args])
    return code, capsys.readouterr().out


def test_seed_gbuffer_removals(capsys, monkeypatch):
    code, out = _explain(capsys, monkeypatch, SEED, "--pass", "gbuffer")
    assert code == 0
    for line in ("removed interpolant uv0: no live pixel code reads it",
                 "removed texture diffuseTex", "removed sampler samplerLinear",
                 "removed surface output diffuse", "removed vertex attribute uv0",
                 "kept    surface output normal", "kept    surface output glossiness"):
        assert line in out, line
    assert "samples/seed.surf.hlsl:33  (sufFunc)  output.diffuse = diffuseTex.Sample(" in out
    assert "samples/seed.surf.hlsl:25  (vtxFunc)  output.uv0 = input.uv0;" in out


def test_the_chain_that_keeps_uv0_in_the_material_pass(capsys, monkeypatch):
    code, out = _explain(capsys, monkeypatch, SEED, "--pass", "material")
    assert code == 0
    line = next(ln for ln in out.splitlines() if "kept    interpolant uv0" in ln)
    assert line == ("  kept    interpolant uv0 \u2190 output.diffuse = diffuseTex.Sample("
                    "samplerLinear, input.uv0).rgb; \u2190 defines output.diffuse \u2190 "
                    "return output; \u2190 lightFuncLPP reads input.diffuse \u2190 pass "
                    "'material' writes lightFuncLPP(...).color")


def test_json_and_every_item_has_a_reason(capsys, monkeypatch):
    code, out = _explain(capsys, monkeypatch, "samples/helpers_loops.surf.hlsl", "-I",
                         "samples", "--pass", "material", "--mesh", "skinned", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["variant"] == "helpers_loops/material.skinned"
    items = [i for s in data["stages"] for i in s["items"]]
    assert all(i["why"] and all(i["why"]) for i in items)
    kept = {(i["kind"], i["name"]) for i in items if i["kept"]}
    removed = {(i["kind"], i["name"]) for i in items if not i["kept"]}
    assert ("function", "filteredOcclusion") in kept  # occlusion feeds lightFuncLPP
    assert ("function", "unpackNormalRG") in removed  # the normal does not
    assert ("interpolant", "worldNormal") in removed
    assert ("vertex attribute", "boneIndices") in kept


def test_each_kept_item_is_explained_by_the_field_it_feeds(capsys, monkeypatch):
    """A helper returning a struct and taking several arguments: each kept constant and
    attribute is justified by the returned field it really feeds, not by the statement's
    first live field."""
    code, out = _explain(capsys, monkeypatch, "tests/surfaces/unity_triplanar.surf.hlsl",
                         "--pass", "material")
    assert code == 0
    lines = {ln.split(" \u2190 ")[0].strip(): ln for ln in out.splitlines() if "kept" in ln}
    world_inv = lines["kept    constant worldInv"]
    assert "wv.normal = normalize(mul(worldInv" in world_inv
    assert world_inv.endswith("the pixel shader reads input.normal"), world_inv
    assert "worldPos" not in world_inv and "wv.position" not in world_inv
    world = lines["kept    constant world"]
    assert world.endswith("the pixel shader reads input.worldPos") and "wv.normal" not in world
    normal = lines["kept    vertex attribute normal"]  # through toWorld's parameter n
    assert "float4(n, 0)" in normal and normal.endswith("reads input.normal"), normal
    assert "worldPos" not in normal
    function = lines["kept    function toWorld"]
    assert "defines wv.normal, wv.position" in function


def test_depth_pass_says_why_there_is_no_pixel_shader(capsys, monkeypatch):
    code, out = _explain(capsys, monkeypatch, SEED, "--pass", "depth")
    assert code == 0
    assert "pixel shader: none (the pass writes no render target and the pixel code has no " \
        "side effects)" in out


def test_explain_errors(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["explain", SEED, "--pass", "nope"]) == 2
    assert main(["explain", "samples/glass.surf.hlsl", "-I", "samples", "--pass",
                 "gbuffer"]) == 1
    assert "does not apply to transparent" in capsys.readouterr().err
