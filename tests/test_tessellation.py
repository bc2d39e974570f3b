"""Surfaces with `tessFunc`: hull and domain stages in every pass, pruned across all stages.

The sample (samples/tessellated.surf.hlsl) is in the generator's golden, glslang and
crosscheck tests like every sample; here: what a tessellated variant is made of, what
its control points carry, its check-time rules, `explain`, and the light pre-pass
drawing it -- its shadow map follows the displaced surface.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from conftest import ROOT

from shadergen.build.driver import BuildOptions, build, generate
from shadergen.cli.main import main
from shadergen.codegen.passes import discover_passes
from shadergen.semantics.check import check

SAMPLE = ROOT / "samples" / "tessellated.surf.hlsl"

# tessFunc reads `color` (a per-vertex detail weight) and vtxFunc does not: the hull stage
# must read it and must not pass it on.
SPLIT = """
Tessellation { partitioning = integer; };
TESS_FUNC_OUTPUT tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)
{
    TESS_FUNC_OUTPUT output;
    output.edge = 1.0f + 4.0f * float3(v0.color.r, v1.color.r, v2.color.r);
    output.inside = 3.0f;
    return output;
}
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position + input.normal * 0.1f, 1), worldViewProj);
    output.uv0 = input.uv0;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = float3(input.uv0, 1);
    output.normal = normalize(float3(input.uv0, 1));
    output.glossiness = 1;
    return output;
}
"""


def _struct(text: str, name: str) -> list[str]:
    """Field names of `struct name { ... }` in generated HLSL."""
    body = re.search(rf"struct {name}\s*\{{(.*?)\}};", text, re.S)
    assert body is not None, name
    return re.findall(r"\b(\w+)\s*(?::\s*\w+)?;", body[1])


def _variant(path, pass_name: str, mesh: str = "static"):
    spec = discover_passes()[pass_name]
    variants, diagnostics = generate(path, [spec], [mesh], [ROOT / "samples"],
                                     targets=("hlsl", "glsl"))
    assert not [d for d in diagnostics if d.severity.value == "error"], diagnostics
    return variants[0]


def test_passes_get_hull_and_domain_files(tmp_path):
    """What `build` writes and the reflection says; glslang's verdict on every stage of
    every pass x mesh type of the sample, HLSL and GLSL, is test_generator.py's."""
    options = BuildOptions(out=tmp_path / "out", include_dirs=[ROOT / "samples"],
                           passes=["gbuffer", "depth"], meshes=["static", "instanced"],
                           targets=("hlsl", "glsl"), jobs=1, use_cache=False, validate=False)
    result = build([SAMPLE], options)
    assert not result.has_errors and not result.internal_errors, result.diagnostics
    folder = tmp_path / "out" / "tessellated"
    for pass_name in ("gbuffer", "depth"):
        for mesh in ("static", "instanced"):
            reflection = json.loads((folder / f"{pass_name}.{mesh}.json").read_text())
            stages = reflection["stages"]
            assert list(stages) == ["vertex", "hull", "domain", "geometry", "pixel"]
            assert stages["geometry"] is None
            assert (stages["pixel"] is None) == (pass_name == "depth")
            hull, domain = stages["hull"], stages["domain"]
            assert hull["profile"] == "hs_5_0" and domain["profile"] == "ds_5_0"
            assert (hull["domain"], hull["partitioning"], hull["control_points"],
                    hull["max_factor"], hull["factor_steps"]) == ("tri", "fractional_odd", 3,
                                                                  64.0, 256)
            assert domain["phong"] == 0.25
            for key in ("hull", "domain"):  # the file named (maybe another variant's) exists
                assert (tmp_path / "out" / stages[key]["file"]).is_file()
                assert (tmp_path / "out" / reflection["glsl"][key]["file"]).is_file()
    reflection = json.loads((folder / "gbuffer.static.json").read_text())
    hs = (tmp_path / "out" / reflection["stages"]["hull"]["file"]).read_text()
    assert '[partitioning("fractional_odd")]' in hs
    assert "constants.edge[0] = shadergenFactor(factors.edge.x);" in hs
    assert "clamp(floor(factor * 256.0f + 0.5f) / 256.0f, 1.0f, 64.0f)" in hs
    ds = (tmp_path / "out" / reflection["glsl"]["domain"]["file"]).read_text()
    assert "layout(triangles, fractional_odd_spacing, ccw) in;" in ds
    assert "vtxFunc(vertex)" in ds and "shadergenOntoPlane" in ds  # phong = 0.25


def test_a_surface_without_tessfunc_has_no_tessellation_stages():
    variant = _variant(ROOT / "samples" / "vertex_displaced.surf.hlsl", "gbuffer")
    stages = variant.reflection["stages"]
    assert list(stages) == ["vertex", "hull", "domain", "geometry", "pixel"]
    assert stages["hull"] is stages["domain"] is stages["geometry"] is None
    assert {s.stage for s in variant.stages} == {"vertex", "pixel"}


def test_the_control_points_carry_only_what_the_next_stage_reads(tmp_path):
    path = tmp_path / "split.surf.hlsl"
    path.write_text(SPLIT)
    variant = _variant(path, "gbuffer")
    text = {s.stage: s.text for s in variant.programs("hlsl").values()}
    # vertex → hull: what tessFunc (color) or vtxFunc (position, normal; uv0 only for the
    # pixel shader's interpolant) reads
    assert _struct(text["vertex"], "SHADERGEN_CONTROL_POINT") == \
        ["position", "normal", "uv0", "color"]
    assert _struct(text["hull"], "TESS_FUNC_INPUT") == ["color"]
    # hull → domain: what the domain stage reads, and nothing else
    assert _struct(text["hull"], "SHADERGEN_DOMAIN_POINT") == ["position", "normal", "uv0"]
    assert _struct(text["domain"], "SHADERGEN_DOMAIN_POINT") == ["position", "normal", "uv0"]
    assert _struct(text["domain"], "VTX_FUNC_INPUT") == ["position", "normal", "uv0"]
    assert [a["name"] for a in variant.reflection["vertex_attributes"]] == \
        ["position", "normal", "uv0", "color"]
    # the depth pass reads no interpolant: uv0 is not read anywhere and not carried
    depth = _variant(path, "depth").programs("hlsl")
    assert _struct(depth["vertex"].text, "SHADERGEN_CONTROL_POINT") == \
        ["position", "normal", "color"]
    assert _struct(depth["hull"].text, "SHADERGEN_DOMAIN_POINT") == ["position", "normal"]
    assert "pixel" not in depth


def test_instanced_variants_carry_the_instance_only_to_the_stages_that_read_it(tmp_path):
    variant = _variant(SAMPLE, "gbuffer", "instanced")
    text = {s.stage: s.text for s in variant.programs("hlsl").values()}
    # tessFunc reads world, the domain stage's vtxFunc worldInv and worldViewProj
    assert "static float4x4 world;" in text["hull"] and "worldInv" not in text["hull"]
    assert "static float4x4 worldViewProj;" in text["domain"]
    assert "static float4x4" not in text["vertex"]
    assert "instanceWorld0" in _struct(text["hull"], "SHADERGEN_DOMAIN_POINT")
    split = tmp_path / "split.surf.hlsl"
    split.write_text(SPLIT)  # its tessFunc reads no matrix: the hull computes none
    hull = _variant(split, "gbuffer", "instanced").programs("hlsl")["hull"].text
    assert "shadergenLoadInstance(" not in hull and "static float4x4" not in hull


def test_explain_covers_every_stage(tmp_path, capsys):
    path = tmp_path / "split.surf.hlsl"
    path.write_text(SPLIT)
    assert main(["explain", str(path), "--pass", "gbuffer", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    stages = {s["stage"]: s for s in data["stages"]}
    assert list(stages) == ["vertex", "hull", "domain", "pixel"]
    hull = {(i["kind"], i["name"]): i for i in stages["hull"]["items"]}
    assert not hull[("control point", "color")]["kept"]  # read by tessFunc, not passed on
    assert hull[("corner field", "color")]["kept"]
    assert "the tessellator needs tessFunc(...).edge" in hull[("corner field", "color")]["why"]
    assert hull[("control point", "uv0")]["kept"]
    domain = {(i["kind"], i["name"]): i for i in stages["domain"]["items"]}
    assert domain[("domain input", "normal")]["kept"]
    vertex = {i["name"]: i for i in stages["vertex"]["items"]}
    assert vertex["color"]["kept"] and vertex["uv0"]["kept"]


def _errors(tmp_path, text: str) -> list[str]:
    path = tmp_path / "bad.surf.hlsl"
    path.write_text(text)
    checked = check(path)
    return [f"{d.location.line}:{d.location.column}: {d.message}" if d.location else d.message
            for d in checked.errors]


@pytest.mark.parametrize("change, expected", [
    ("TESS_FUNC_OUTPUT tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)",
     None),
    ("TESS_FUNC_OUTPUT tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1)",
     "3:1: surface entry 'tessFunc' must be declared as 'TESS_FUNC_OUTPUT tessFunc("
     "TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)'"),
    ("float4 tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)",
     "3:1: surface entry 'tessFunc' must be declared"),
])
def test_the_tessfunc_signature(tmp_path, change, expected):
    source = SPLIT.replace(
        "TESS_FUNC_OUTPUT tessFunc(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)",
        change)
    errors = _errors(tmp_path, source)
    if expected is None:
        assert not errors
    else:
        assert any(e.startswith(expected) for e in errors), errors


def test_pixel_only_operations_reached_from_tessfunc(tmp_path):
    source = SPLIT.replace("Tessellation { partitioning = integer; };", """Texture2D lodTex;
float weight(float2 uv) { return lodTex.Sample(samplerLinear, uv).r; }""").replace(
        "output.inside = 3.0f;", "output.inside = weight(v0.uv0) + ddx(v1.uv0.x);")
    errors = _errors(tmp_path, source)
    assert "3:34: '.Sample()' needs a pixel shader (derivatives or a pixel to kill) but " \
        "tessFunc reaches it (through tessFunc \u2192 weight); in a hull shader use " \
        "SampleLevel or SampleGrad" in errors, errors
    assert any(e.startswith("8:38: 'ddx()' needs a pixel shader") for e in errors), errors


@pytest.mark.parametrize("change, expected", [
    (("output.inside = 3.0f;", "output.inside = 3;"),
     "7:21: tessellation factor 'inside' gets a 'int' value; factors are float"),
    (("output.inside = 3.0f;", "uint n = 3; output.inside = n;"),
     "7:33: tessellation factor 'inside' gets a 'uint' value"),
    (("output.inside = 3.0f;", ""),
     "3:1: tessFunc never writes the tessellation factor 'inside' of its TESS_FUNC_OUTPUT"),
    (("output.edge = 1.0f", "output.edge.xy = 1.0f"), None),  # a partial write is a write
    (("partitioning = integer;", "partitioning = odd;"),
     "2:16: unknown partitioning 'odd'; known: integer, fractional_odd, fractional_even, pow2"),
    (("partitioning = integer;", "phong = 1.5;"), "2:16: phong is a strength in [0, 1]"),
    (("partitioning = integer;", "smooth = 1;"), "2:16: unknown Tessellation setting 'smooth'"),
    (("output.edge", "output.edges"),
     "6:5: 'TESS_FUNC_OUTPUT' has no field 'edges' (did you mean 'edge'?)"),
])
def test_factor_and_block_rules(tmp_path, change, expected):
    errors = _errors(tmp_path, SPLIT.replace(*change))
    if expected is None:
        assert not errors, errors
    else:
        assert any(e.startswith(expected) for e in errors), errors


def test_a_tessellation_block_needs_tessfunc(tmp_path):
    source = SPLIT.split("TESS_FUNC_OUTPUT tessFunc")[0] + SPLIT.split("return output;\n}\n", 1)[1]
    errors = _errors(tmp_path, source)
    assert errors == ["2:1: a Tessellation block needs a 'tessFunc': 'TESS_FUNC_OUTPUT tessFunc("
                      "TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)'"], errors


def test_check_reports_tessfunc_errors_with_exit_1(tmp_path, capsys):
    path = tmp_path / "bad.surf.hlsl"
    path.write_text(SPLIT.replace("output.inside = 3.0f;", "output.inside = 3;"))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert "bad.surf.hlsl:7:21: error: tessellation factor 'inside'" in err
    assert "^" in err  # the source line with a caret


def _shadow_depth(displacement: float, detail: float) -> tuple[np.ndarray, float]:
    """The shadow pass's depth of the floor of samples/scenes/displaced.toml from a light
    straight above, and the window depth per world unit of height (orthographic: linear;
    the projection's z in [0, 1] lands in GL's window depth as (z + 1) / 2)."""
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lpp.renderer import LightPrePass

    scene = load_render_scene(ROOT / "samples" / "scenes" / "displaced.toml")
    floor = scene.objects[0]
    floor.constants.update(displacement=displacement, detail=detail)
    scene.lights[0].direction = np.array([0.0, -1.0, 0.0])
    depth, view_proj = LightPrePass(scene, (32, 32)).shadow_map([floor], 96)
    per_unit = (np.array([0.0, 1.0, 0.0, 1.0]) @ view_proj)[2] / 2 - view_proj[3, 2] / 2
    return depth, float(-per_unit)


def test_the_shadow_map_follows_the_displaced_surface():
    """The depth pass from the light runs the same hull and domain stages, so the shadow
    map sees the floor where vtxFunc displaced it: at the checker's two heights over most
    of the floor.  Without tessellation (factors clamped to 1: the plane's own 8x8 grid,
    whose vertices lie on the checker's cell corners) it sees the floor lifted evenly to
    the corners' average instead."""
    flat, per_unit = _shadow_depth(0.0, 32.0)
    covered = flat < 1.0
    assert covered.mean() > 0.2

    def heights(displacement: float, detail: float) -> np.ndarray:
        depth, _ = _shadow_depth(displacement, detail)
        assert np.array_equal(depth < 1.0, covered)  # straight down: the same footprint
        return (flat - depth)[covered] / per_unit

    def share_near(values: np.ndarray, *levels: float) -> float:
        return float(np.mean(np.min([np.abs(values - h) for h in levels], axis=0) < 0.01))

    scale = 4.0 * 0.25  # the object's scale times its displacement, in world units
    low, high = 0.25 * scale, 0.85 * scale  # the checker's dark and light texels
    tessellated = heights(0.25, 32.0)
    coarse = heights(0.25, 0.0)
    assert share_near(tessellated, low, high) > 0.6, share_near(tessellated, low, high)
    assert 0.35 < share_near(tessellated, high) < 0.65  # every other cell raised
    assert share_near(coarse, low, high) < 0.1
    assert share_near(coarse, 0.55 * scale) > 0.75


EXAMPLES = ROOT / "examples" / "templates"


def _example_variant(surface, pass_name: str):
    spec = discover_passes([EXAMPLES])[pass_name]
    variants, diagnostics = generate(surface, [spec], ["static"], [ROOT / "samples"],
                                     template_dirs=[EXAMPLES], targets=("hlsl", "glsl"))
    assert not [d for d in diagnostics if d.severity.value == "error"], diagnostics
    return variants[0]


@pytest.mark.parametrize("surface", ["seed.surf.hlsl", "tessellated.surf.hlsl"])
def test_geometry_stage_variants_render_and_match_spirv_cross(surface):
    """The example pass `shrink` (a geometry stage of the pass's own), on a plain and on a
    tessellated surface: drawn, its triangles shrunk, and equal to glslang + SPIRV-Cross."""
    from shadergen.render.core.draw import render
    from shadergen.render.core.program import variant_sources
    from shadergen.render.core.scene_inputs import make_inputs
    from shadergen.render.crosscheck import crosscheck_variant

    shrunk = _example_variant(ROOT / "samples" / surface, "shrink")
    geometry = shrunk.reflection["stages"]["geometry"]
    assert (geometry["profile"], geometry["input_topology"], geometry["output_topology"],
            geometry["max_vertices"]) == ("gs_5_0", "triangle", "triangle_strip", 3)
    rows, renderer, _ = crosscheck_variant(shrunk, size=(32, 32))
    assert renderer and rows
    for row in rows:
        assert row.max_difference <= 1e-5 and row.covered > 50, row
    whole = _example_variant(ROOT / "samples" / surface, "unlit")
    inputs = make_inputs(shrunk.reflection, 2, (32, 32))
    covered = [int(np.count_nonzero(render(variant_sources(v.files, v.stem), v.reflection,
                                           inputs).targets["color"][..., 3]))
               for v in (shrunk, whole)]
    assert 0.2 * covered[1] < covered[0] < 0.8 * covered[1], covered  # ~0.75² of the area


def test_ground_truths_see_the_tessellated_triangles():
    """What the SSAO truth traces (render/ssao/measure.py `drawn_triangles`) is captured
    after the domain stage: the displaced, tessellated floor, not its 128 flat triangles."""
    from shadergen.render.core.scene_file import load_render_scene
    from shadergen.render.lpp.renderer import LightPrePass
    from shadergen.render.ssao.measure import drawn_triangles

    scene = load_render_scene(ROOT / "samples" / "scenes" / "displaced.toml")
    floor = scene.objects[0]
    floor.constants.update(detail=8.0)
    renderer = LightPrePass(scene, (32, 24))
    triangles = drawn_triangles(renderer, [floor])
    assert len(triangles) > 20 * 128
    heights = triangles[..., 1].ravel()
    plateaus = np.min([np.abs(heights - h) for h in (0.25, 0.85)], axis=0) < 1e-3
    assert plateaus.mean() > 0.5 and heights.min() > 0.2 and heights.max() < 0.9


def test_crosscheck_takes_user_passes(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["crosscheck", "--template-dir", str(EXAMPLES), "--pass", "shrink", "--mesh",
                 "static", "--size", "24", "samples/tessellated.surf.hlsl", "-I",
                 "samples"]) == 0
    out = capsys.readouterr().out
    assert "tessellated/shrink.static" in out and "1 render targets, 0 over tolerance" in out


def test_derived_inputs_are_written_by_the_domain_stage(tmp_path):
    """A tessellated surface reading derived inputs (README "Derived inputs"): the domain
    stage, which runs vtxFunc, writes their interpolants; the world normal's source, the
    normal, is carried to it; the variant renders as glslang + SPIRV-Cross's does."""
    from shadergen.render.crosscheck import crosscheck_variant

    path = tmp_path / "derived.surf.hlsl"
    path.write_text(SPLIT.replace("output.diffuse = float3(input.uv0, 1);",
                                  "output.diffuse = input.worldNormal * 0.5f + input.color.rgb"
                                  " + frac(input.worldPos);"))
    variant = _variant(path, "material")  # static: an instanced worldNormal fails in GLSL
    text = {s.stage: s.text for s in variant.programs("hlsl").values()}
    assert "shadergenWorldNormal(vertex.normal)" in text["domain"]
    assert "shadergenClipToWorld(result.position)" in text["domain"]
    assert "vertex.color" in text["domain"] and "worldInv" in text["domain"]
    assert "vtxFunc" not in text["vertex"] and "shadergenWorldNormal" not in text["vertex"]
    assert "color" in _struct(text["hull"], "SHADERGEN_DOMAIN_POINT")
    rows, _, _ = crosscheck_variant(variant, size=(32, 32))
    assert rows and all(r.max_difference <= 1e-5 and r.covered > 50 for r in rows), rows
