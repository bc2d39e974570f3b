"""Unity's surface-shader examples, ported (tests/surfaces/unity/ and tests/surfaces/unity_*):
each checks clean, and builds in every pass for HLSL and GLSL with glslang's approval; what
each example is about survives pruning where it should and only there.

The three in tests/surfaces/ (triplanar, reflection, slices) also go through the golden,
cross-check and render tests; these seven are kept out of those (the suite's time budget)
and tested here with one mesh type (rim_lambert, with derived inputs and keywords, is
rendered and cross-checked in tests/test_derived_inputs.py and tests/test_keywords.py).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import pytest
from conftest import ROOT

from shadergen.build.driver import generate
from shadergen.codegen.passes import discover_passes
from shadergen.codegen.stages import BY_NAME
from shadergen.semantics.check import check
from shadergen.tools.validate import validate_glsl, validate_hlsl

PORTS = sorted((ROOT / "tests" / "surfaces" / "unity").glob("*.surf.hlsl"))


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    """Every port's variants (every pass, static mesh), written and validated once."""
    folder = tmp_path_factory.mktemp("unity")
    passes = list(discover_passes().values())
    out, files, seen = {}, [], set()
    for path in PORTS:
        variants, diagnostics = generate(path, passes, ["static"], [],
                                         targets=("hlsl", "glsl"))
        assert not diagnostics, (path.name, [d.message for d in diagnostics])
        out[path.stem.split(".")[0]] = {v.pass_name: v for v in variants}
        for variant in variants:
            for stage in variant.stages:
                if (stage.program_hash, stage.language) in seen:
                    continue  # the same program as another variant's: compiled once
                seen.add((stage.program_hash, stage.language))
                file = folder / f"{variant.surface}.{stage.filename}"
                file.write_text(stage.text)
                files.append((file, stage.stage, stage.language))

    def run(entry):
        file, stage, language = entry
        kind = BY_NAME[stage].glslang
        return file, (validate_hlsl if language == "hlsl" else validate_glsl)(file, kind)

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(run, files))
    failures = [(f.name, r.user_errors, r.internal_errors) for f, r in results if not r.ok]
    assert not failures
    return out


def test_every_port_checks_without_a_diagnostic():
    assert len(PORTS) == 7
    for path in PORTS:
        checked = check(path)
        assert not checked.diagnostics, (path.name, [d.message for d in checked.diagnostics])


def _code(variant, stage: str, language: str = "hlsl") -> str:
    return next(s.text for s in variant.stages if s.stage == stage and s.language == language)


def _interpolants(variant) -> set[str]:
    return {i["name"] for i in variant.reflection["interpolants"]}


def _attributes(variant) -> set[str]:
    return {a["name"] for a in variant.reflection["vertex_attributes"]}


def test_rim_lighting_needs_the_world_position_only_where_emission_counts(generated):
    rim = generated["rim"]
    assert "worldPos" in _interpolants(rim["forward"]) and "worldPos" in _interpolants(
        rim["material"])
    assert "worldPos" not in _interpolants(rim["gbuffer"])  # normal and gloss only
    power = next(p for p in rim["forward"].reflection["material_parameters"]
                 if p["name"] == "rimPower")
    assert (power["widget"], power["min"], power["max"], power["extra"]) == (
        "slider", 0.5, 8.0, {"power": 2.0})


def test_detail_texture_with_a_float_toggle(generated):
    detail = generated["detail"]["material"]
    toggle = next(p for p in detail.reflection["material_parameters"]
                  if p["name"] == "useDetail")
    assert toggle["widget"] == "checkbox" and toggle["type"] == "float" and toggle["used"]
    assert {"mainTex", "detailTex"} <= {t["name"] for t in detail.reflection["textures"]}


def test_normal_extrusion_moves_the_vertices_in_every_pass(generated):
    for pass_name, variant in generated["extrusion"].items():
        vs = _code(variant, "vertex")
        assert "input.normal * amount" in vs, pass_name
        assert "normal" in _attributes(variant), pass_name


def test_custom_vertex_data_reaches_the_surface(generated):
    data = generated["custom_vertex_data"]
    assert "customColor" in _interpolants(data["material"])
    assert "color" in _attributes(data["material"])
    assert "customColor" not in _interpolants(data["gbuffer"])  # the diffuse is not consumed
    assert "color" not in _attributes(data["gbuffer"])


def test_toon_ramp_reads_its_ramp_with_the_clamping_sampler(generated):
    forward = generated["toon_ramp"]["forward"]
    samplers = {s["name"]: s for s in forward.reflection["samplers"]}
    assert samplers["samplerLinearClamp"]["register"] == "s2"
    assert samplers["samplerLinearClamp"]["state"] == {"filter": "linear", "address": "clamp",
                                                       "comparison": None}
    assert "rampTex.Sample(samplerLinearClamp" in _code(forward, "pixel")
    assert "rampTex" not in _code(generated["toon_ramp"]["material"], "pixel")


def test_screen_space_detail_reads_the_pixel_position(generated):
    material = generated["screen_detail"]["material"]
    assert "input.position.xy * renderTargetSizeInv" in _code(material, "pixel")
    assert "gl_FragCoord" in _code(material, "pixel", "glsl")



def test_rim_lambert_lights_once_per_light_with_derived_inputs_only(generated):
    forward = generated["rim_lambert"]["forward"]
    ps = _code(forward, "pixel")
    assert "for (int index = 0; index < shadergenLightCount(); ++index)" in ps
    assert "light.attenuation = shadergenLightAttenuation(index, fragment.worldPos);" in ps
    assert "worldPos" in _interpolants(forward) and "color" not in _interpolants(forward)
    assert {c["name"] for c in forward.reflection["constant_buffers"]} >= {"ForwardLights"}
