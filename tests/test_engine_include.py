"""The engine include defines the DESIGN §1 vocabulary, parses, and compiles with glslang."""

from __future__ import annotations

import pytest

from shadergen import parse
from shadergen.frontend import ast
from shadergen.semantics.surface import engine_include, pass_resources
from shadergen.tools.glslang import compile_hlsl
from shadergen.util.diagnostics import CompileError
from shadergen.util.resources import data_dir

ENGINE = data_dir("templates") / "engine.hlsli"

VOCABULARY = {"world", "worldInv", "view", "proj", "viewProj", "worldViewProj", "cameraPos",
              "time", "samplerLinear", "samplerPoint", "lightBuffer", "renderTargetSizeInv",
              "normalToGBuffer",
              "viewProjInv", "bonePalette", "lightDirection", "lightColor", "ambientColor",
              "samplerLinearClamp", "samplerPointClamp", "samplerShadow",
              # derived inputs (README "Derived inputs")
              "shadergenClipToWorld", "shadergenViewDirection", "shadergenWorldNormal",
              "shadergenReflection", "shadergenScreenPosition",
              "lightVectors", "lightColors", "lightCount", "shadergenLightCount",
              "shadergenLightDirection", "shadergenLightAttenuation", "shadergenLightColor",
              "shadergenAmbient"}
# the voxelize pass's image, constants and helpers (templates/passes/voxelize/resources.hlsli)
VOXELIZE = {"voxelData", "voxelResolution", "voxelSlot", "voxelEmissionScale", "voxelPad",
            "voxelPack", "voxelUnpack", "voxelAverage", "voxelStore"}
VOCABULARY |= VOXELIZE


def _declared(unit: ast.TranslationUnit) -> set[str]:
    names: set[str] = set()
    for decl in unit.decls:
        if isinstance(decl, ast.FunctionDecl):
            names.add(decl.name)
        elif isinstance(decl, ast.VarDecl):
            names |= {d.name for d in decl.declarators}
        elif isinstance(decl, ast.BufferDecl):
            names |= {d.name for m in decl.members for d in m.declarators}
    return names


PASS_ONLY = {"lightBuffer": "material", "lightDirection": "forward", "lightColor": "forward",
             "ambientColor": "forward", "lightVectors": "forward", "lightColors": "forward",
             "lightCount": "forward", "shadergenLightCount": "forward",
             "shadergenLightDirection": "forward", "shadergenLightAttenuation": "forward",
             "shadergenLightColor": "forward", "shadergenAmbient": "forward",
             **{name: "voxelize" for name in VOXELIZE}}
# The lightmap passes' own (README, "Photon-mapped lightmaps"): the UV-space pass's geometry
# arithmetic, and the lightmapped material/forward passes' SH textures and evaluation.
LIGHTMAP_ONLY = {
    **dict.fromkeys(["LIGHTMAP_SKIRT", "LIGHTMAP_NEAR", "LIGHTMAP_FAR", "lightmapTexelToClip",
                     "lightmapTexel", "lightmapWinding", "lightmapEdgeNormal", "lightmapOut",
                     "lightmapWedgeScale",
                     "lightmapWorldPosition"], "lightmap"),
    **dict.fromkeys(["lightmapR", "lightmapG", "lightmapB", "lightmapReconstruction",
                     "LIGHTMAP_PI", "LIGHTMAP_Y00", "LIGHTMAP_Y1", "lightmapLinear",
                     "lightmapGeomerics", "lightmapZH3", "lightmapChannel",
                     "lightmapIrradiance"], "material-lightmap"),
}


def test_engine_include_declares_the_vocabulary():
    """engine.hlsli has what every pass offers; the passes' resources.hlsli the rest."""
    assert _declared(parse(ENGINE)) == VOCABULARY - set(PASS_ONLY)
    assert _declared(engine_include()) == VOCABULARY | set(LIGHTMAP_ONLY)
    owners = pass_resources()
    assert {name: owners[name] for name in PASS_ONLY} == PASS_ONLY
    assert {name: owners[name] for name in LIGHTMAP_ONLY} == LIGHTMAP_ONLY


def test_pass_resources_sit_in_the_pass_register_range(tmp_path):
    folder = tmp_path / "passes" / "mine"
    folder.mkdir(parents=True)
    (folder / "pass.toml").write_text('[[targets]]\nname = "c"\nsemantic = "SV_Target0"\n'
                                      'type = "float4"\n')
    (folder / "ps.hlsl.j2").write_text('{% extends frame %}\n')
    (folder / "resources.hlsli").write_text("Texture2D aoTexture : register(t3);\n")
    with pytest.raises(CompileError) as error:
        engine_include((tmp_path,))
    assert "'aoTexture' needs an explicit register in the range reserved for passes" in \
        str(error.value.diagnostics[0])
    (folder / "resources.hlsli").write_text("Texture2D aoTexture : register(t65);\n")
    assert "aoTexture" in _declared(engine_include((tmp_path,)))
    assert pass_resources((tmp_path,))["aoTexture"] == "mine"


def test_engine_include_compiles_when_every_name_is_used(tmp_path):
    shader = tmp_path / "use_all.hlsl"
    shader.write_text(
        '#include "engine.hlsli"\n#include "passes/material/resources.hlsli"\n'
        "float4 main(float4 pos : SV_Position, float3 n : NORMAL) : SV_Target\n"
        "{\n"
        "    float4 p = mul(mul(mul(float4(n, 1), world), view), proj);\n"
        "    p += mul(p, viewProj) + mul(p, worldViewProj) + mul(worldInv, p);\n"
        "    float2 uv = pos.xy * renderTargetSizeInv;\n"
        "    float4 l = lightBuffer.Sample(samplerLinear, uv);\n"
        "    l += lightBuffer.Sample(samplerPoint, uv);\n"
        "    return normalToGBuffer(n + cameraPos, time) + l + p;\n"
        "}\n")
    spirv = compile_hlsl(shader, "frag", include_dirs=[ENGINE.parent])
    assert spirv.startswith(b"\x03\x02\x23\x07")  # the SPIR-V magic number


def test_every_engine_sampler_has_a_documented_state():
    from shadergen.codegen.sampler_states import ENGINE_SAMPLER_STATES
    unit = parse(ENGINE)
    samplers = {d.name for decl in unit.decls if isinstance(decl, ast.VarDecl)
                and decl.type.name.startswith("Sampler") for d in decl.declarators}
    assert samplers == set(ENGINE_SAMPLER_STATES)


def test_a_surface_may_not_bind_a_register_of_the_engine_or_the_passes(tmp_path):
    from shadergen.semantics.check import check

    surface = tmp_path / "bad.surf.hlsl"
    surface.write_text(
        "Texture2D mine : register(t64);\n"
        "cbuffer Mine : register(b1) { float4 k; };\n"
        "VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)\n"
        "{ VTX_FUNC_OUTPUT o; o.position = float4(input.position, 1) + k; return o; }\n"
        "SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)\n"
        "{ SUF_FUNC_OUTPUT o; o.diffuse = mine.Load(int3(0, 0, 0)).rgb; return o; }\n")
    messages = [d.message for d in check(surface).errors]
    assert any("'mine' is bound to t64, a register reserved for the pass" in m for m in messages)
    assert any("'Mine' is bound to b1, a register reserved for the engine" in m for m in messages)
