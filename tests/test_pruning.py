"""Dataflow pruning, one rule at a time: exactly what each pass and mesh type keeps.

Each test writes a small surface, generates a variant in memory, and looks at the
printed shaders and the reflection.  Every pruned program must also still compile,
which `test_generator.py` checks for all samples; here a few variants are compiled
too, where a removal could plausibly break the program.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from conftest import SAMPLES

from shadergen.codegen.generator import SurfaceProgram
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.codegen.program import Variant
from shadergen.semantics.check import check
from shadergen.tools.validate import validate_hlsl

PASSES = discover_passes()
SEED = (SAMPLES / "seed.surf.hlsl").read_text()

HEAD = """
RenderType { opaque; };
ShaderConstant { float glossiness : ui_slider_0_255_Glossiness; float3 tint : ui_color_Tint;
                 float cutoff : ui_slider_0_1_Cutoff; float bend : ui_slider_0_1_Bend; };
TextureResource { Texture2D diffuseTex; Texture2D maskTex; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.uv0 = input.uv0;
    output.uv1 = input.uv1;
    return output;
}
"""


def _variant(tmp_path: Path, text: str, pass_name: str, mesh: str = "static",
             **options) -> Variant:
    path = tmp_path / "t.surf.hlsl"
    path.write_text(text)
    checked = check(path)
    assert not checked.errors, [d.message for d in checked.errors]
    return SurfaceProgram(checked, str(path)).variant(PASSES[pass_name], MESH_TYPES[mesh],
                                                       **options)


def _code(text: str) -> str:
    """The shader without `#line` directives and comments, for readable assertions."""
    return "\n".join(ln for ln in text.splitlines() if not ln.startswith(("#line", "//")))


def _stage(variant: Variant, stage: str) -> str:
    return next(_code(s.text) for s in variant.stages if s.stage == stage)


def _compiles(tmp_path: Path, variant: Variant) -> None:
    for stage in variant.stages:
        path = tmp_path / stage.filename
        path.write_text(stage.text)
        result = validate_hlsl(path, "vert" if stage.stage == "vertex" else "frag")
        assert result.ok, (result.user_errors, result.internal_errors, stage.text)


def test_the_seed_gbuffer_pass_keeps_normal_and_glossiness_only(tmp_path):
    """The reference file's example, exactly."""
    variant = _variant(tmp_path, SEED, "gbuffer")
    ps, vs = _stage(variant, "pixel"), _stage(variant, "vertex")
    assert "output.normal = input.normal;" in ps and "output.glossiness = glossiness;" in ps
    for gone in ("diffuse", "diffuseTex", "samplerLinear", "uv0"):
        assert gone not in ps, gone
    assert "uv0" not in vs and "output.normal" in vs
    assert [a["name"] for a in variant.reflection["vertex_attributes"]] == ["position", "normal"]
    material = _variant(tmp_path, SEED, "material")
    assert "diffuseTex.Sample(samplerLinear, input.uv0)" in _stage(material, "pixel")
    assert [i["name"] for i in material.reflection["interpolants"]] == ["uv0"]
    _compiles(tmp_path, variant)


def test_depth_pass_keeps_position_and_drops_the_pixel_shader(tmp_path):
    variant = _variant(tmp_path, SEED, "depth", "skinned")
    assert [s.stage for s in variant.stages] == ["vertex"]
    vs = _stage(variant, "vertex")
    assert "worldInv" not in vs and "output.normal" not in vs
    assert [a["name"] for a in variant.reflection["vertex_attributes"]] == [
        "position", "boneIndices", "boneWeights"]
    assert "input.normal" not in vs  # not skinned either: nothing reads it


def test_alpha_test_is_a_side_effect_in_every_pass(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float4 albedo = diffuseTex.Sample(samplerLinear, input.uv0);
    clip(albedo.a - cutoff);
    output.diffuse = albedo.rgb * tint;
    output.normal = input.normal;
    output.glossiness = glossiness;
    return output;
}
""".replace("opaque", "alphatest")
    for pass_name in ("depth", "gbuffer"):
        variant = _variant(tmp_path, text, pass_name)
        ps = _stage(variant, "pixel")
        assert "clip(albedo.a - cutoff);" in ps
        assert "diffuseTex" in ps and "samplerLinear" in ps and "cutoff" in ps
        assert "tint" not in ps and "output.diffuse" not in ps
        assert [i["name"] for i in variant.reflection["interpolants"]] == (
            ["uv0"] if pass_name == "depth" else ["normal", "uv0"])
        _compiles(tmp_path, variant)


def test_struct_copies_and_zero_initialisation(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;
    SUF_FUNC_OUTPUT layer;
    layer.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb;
    layer.normal = input.normal;
    layer.glossiness = glossiness;
    if (input.uv1.x > 0.5f)
        output = layer;
    return output;
}
"""
    ps = _stage(_variant(tmp_path, text, "gbuffer"), "pixel")
    assert "SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;" in ps  # not every path overwrites
    assert "output = layer;" in ps and "if (input.uv1.x > 0.5f)" in ps
    assert "layer.diffuse" not in ps and "diffuseTex" not in ps
    assert "layer.normal = input.normal;" in ps


def test_a_full_overwrite_kills_the_initialiser(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output = (SUF_FUNC_OUTPUT)0;
    float g = glossiness * 2.0f;
    g = 0.5f;
    output.normal = input.normal;
    output.glossiness = g;
    return output;
}
"""
    ps = _stage(_variant(tmp_path, text, "gbuffer"), "pixel")
    assert "SUF_FUNC_OUTPUT output;" in ps
    assert "float g;" in ps and "glossiness * 2.0f" not in ps and "g = 0.5f;" in ps


def test_helper_clones_drop_dead_out_parameters_and_return_fields(tmp_path):
    text = HEAD.replace("ShaderConstant {", "struct Sampled { float3 rgb; float a; };\n"
                        "ShaderConstant {") + """
void split(float4 c, out float3 rgb, out float a)
{
    rgb = c.rgb * tint;
    a = c.a;
}
Sampled fetch(float2 uv)
{
    Sampled s;
    float4 c = diffuseTex.Sample(samplerLinear, uv);
    split(c, s.rgb, s.a);
    return s;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    Sampled s = fetch(input.uv0);
    output.diffuse = s.rgb;
    output.glossiness = s.a * glossiness;
    output.normal = input.normal;
    return output;
}
"""
    gbuffer = _variant(tmp_path, text, "gbuffer")
    ps = _stage(gbuffer, "pixel")
    assert "void split(float4 c, out float a)" in ps and "split(c, s.a);" in ps
    assert "struct Sampled\n{\n    float a;\n};" in ps and "tint" not in ps
    _compiles(tmp_path, gbuffer)
    forward = _stage(_variant(tmp_path, text, "forward"), "pixel")
    assert "void split(float4 c, out float3 rgb, out float a)" in forward
    assert "float3 rgb;" in forward


def test_dead_in_parameters_are_dropped_with_their_arguments(tmp_path):
    """An argument bound to a parameter the pruned body never reads is dead: the
    parameter goes, so the interpolant or attribute it named is not kept either."""
    text = """
RenderType { opaque; };
ShaderConstant { float glossiness : ui_slider_0_255_Glossiness; };
TextureResource { Texture2D diffuseTex; };
static float counter = 0;
float3 pickFirst(float3 a, float3 unused) { return a; }
float3 toWorld(float3 p, float3 n)
{
    float3 wn = mul(worldInv, float4(n, 0)).xyz;
    return p;
}
float3 outer(float3 p, float3 n) { return toWorld(p, n); }
float bump() { counter += 1; return counter; }
float first(float a, float b) { return a; }
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(outer(input.position, input.normal), 1), worldViewProj);
    output.normal = mul(worldInv, float4(input.normal, 0)).xyz;
    output.extra = input.normal * 2;
    output.uv0 = input.uv0;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = pickFirst(input.normal, input.extra);
    output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb;
    output.glossiness = first(glossiness, bump());
    return output;
}
"""
    gbuffer = _variant(tmp_path, text, "gbuffer")
    ps, vs = _stage(gbuffer, "pixel"), _stage(gbuffer, "vertex")
    assert "float3 pickFirst(float3 a)" in ps and "pickFirst(input.normal)" in ps
    assert "extra" not in ps and "extra" not in vs
    assert "float first(float a, float b)" in ps  # the argument has a side effect
    assert "float3 toWorld(float3 p)" in vs and "float3 outer(float3 p)" in vs
    _compiles(tmp_path, gbuffer)
    depth = _variant(tmp_path, text, "depth", "skinned")
    vs = _stage(depth, "vertex")
    assert "NORMAL" not in vs and "normal" not in vs, vs  # toWorld's n was the only reader
    _compiles(tmp_path, depth)
    glsl = _variant(tmp_path, text, "gbuffer", targets=("hlsl", "glsl"))
    assert any("pickFirst(input_.normal)" in s.text for s in glsl.stages)


def test_loops_reach_a_fixpoint_and_drop_dead_work(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float acc = 0.0f;
    float carried = 1.0f;
    float unused = 0.0f;
    float3 colour = 0;
    [loop]
    for (int i = 0; i < 4; ++i)
    {
        acc += carried;
        carried = carried * 0.5f + maskTex.SampleLevel(samplerPoint, input.uv1, i).r;
        unused += acc;
        colour += diffuseTex.SampleLevel(samplerLinear, input.uv0, i).rgb;
        if (carried > 4.0f)
            break;
    }
    output.normal = input.normal;
    output.glossiness = acc * glossiness;
    output.diffuse = colour;
    return output;
}
"""
    ps = _stage(_variant(tmp_path, text, "gbuffer"), "pixel")
    assert "carried = carried * 0.5f + maskTex.SampleLevel(samplerPoint, input.uv1, i).r;" in ps
    assert "acc += carried;" in ps and "for (int i = 0; i < 4; ++i)" in ps
    assert "if (carried > 4.0f)" in ps and "break;" in ps
    assert "unused" not in ps and "colour" not in ps and "diffuseTex" not in ps


def test_dead_loop_and_branch_disappear_with_their_conditions(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 c = 0;
    for (int i = 0; i < 3; ++i)
        c += diffuseTex.SampleLevel(samplerLinear, input.uv0 * bend, i).rgb;
    if (input.uv1.y > cutoff)
        c *= tint;
    output.diffuse = c;
    output.normal = input.normal;
    output.glossiness = glossiness;
    return output;
}
"""
    variant = _variant(tmp_path, text, "gbuffer")
    ps = _stage(variant, "pixel")
    assert "for (" not in ps and "if (" not in ps
    for gone in ("bend", "cutoff", "tint", "diffuseTex", "uv1"):
        assert gone not in ps, gone
    assert [i["name"] for i in variant.reflection["interpolants"]] == ["normal"]


def test_control_dependence_early_return_and_switch(tmp_path):
    text = HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.diffuse = tint;
    output.glossiness = glossiness;
    if (input.uv1.x > cutoff)
    {
        output.diffuse = 0;
        return output;
    }
    int mode = (int)(input.uv0.x * 4.0f);
    switch (mode)
    {
    case 0:
        output.glossiness *= 0.5f;
        break;
    case 1:
        output.diffuse *= 2.0f;
    default:
        output.glossiness += bend;
        break;
    }
    return output;
}
"""
    ps = _stage(_variant(tmp_path, text, "gbuffer"), "pixel")
    assert "if (input.uv1.x > cutoff)" in ps and "return output;" in ps  # guards a return
    assert "switch (mode)" in ps and "int mode = (int)(input.uv0.x * 4.0f);" in ps
    assert "output.glossiness *= 0.5f;" in ps and "output.glossiness += bend;" in ps
    assert "output.diffuse" not in ps and "tint" not in ps


def test_vertex_displacement_stays_in_every_pass(tmp_path):
    text = (SAMPLES / "vertex_displaced.surf.hlsl").read_text()
    for pass_name in ("depth", "gbuffer", "material"):
        vs = _stage(_variant(tmp_path, text, pass_name), "vertex")
        assert "float3 p = input.position + input.normal * h;" in vs
        assert "heightTex.SampleLevel" in vs
    depth = _stage(_variant(tmp_path, text, "depth"), "vertex")
    assert "dhdu" not in depth and "output.height" not in depth


def test_cbuffer_members_are_pruned_but_keep_their_offsets(tmp_path):
    variant = _variant(tmp_path, HEAD + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.glossiness = glossiness + bend;
    output.diffuse = tint;
    return output;
}
""", "gbuffer")
    ps = _stage(variant, "pixel")
    assert "float glossiness : packoffset(c0);" in ps
    assert "float bend : packoffset(c1.y);" in ps and "tint" not in ps and "cutoff" not in ps
    material = next(c for c in variant.reflection["constant_buffers"] if c["name"] == "Material")
    assert [(m["name"], m["offset"], m["used"]) for m in material["members"]] == [
        ("glossiness", 0, True), ("tint", 4, False), ("cutoff", 16, False), ("bend", 20, True)]
    per_frame = [c["name"] for c in variant.reflection["constant_buffers"]]
    assert "PerFrame" not in per_frame  # nothing reads it in this variant
    stable = _stage(_variant(tmp_path, HEAD + SEED[SEED.index("SUF_FUNC_OUTPUT sufFunc"):],
                             "gbuffer", stable_cbuffers=True), "pixel")
    assert "float3 tint : packoffset(c0.y);" in stable


def test_unused_helpers_statics_and_structs_are_removed(tmp_path):
    text = HEAD.replace("ShaderConstant {", "struct Unused { float x; };\n"
                        "static const float kUnused = 2.0f;\nstatic const float kUsed = 3.0f;\n"
                        "ShaderConstant {") + """
float helper(float x) { Unused u; u.x = x * kUnused; return u.x; }
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = input.normal;
    output.glossiness = glossiness * kUsed;
    output.diffuse = helper(tint.x);
    return output;
}
"""
    gbuffer = _stage(_variant(tmp_path, text, "gbuffer"), "pixel")
    assert "kUsed" in gbuffer
    for gone in ("helper", "Unused", "kUnused"):
        assert gone not in gbuffer, gone
    forward = _stage(_variant(tmp_path, text, "forward"), "pixel")
    assert "float helper(float x)" in forward and "static const float kUnused" in forward


def test_positional_initialisers_keep_every_struct_field(tmp_path):
    text = HEAD.replace("ShaderConstant {", "struct Pair { float a; float b; };\n"
                        "ShaderConstant {") + """
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    Pair p = { glossiness, 2.0f };
    output.normal = input.normal;
    output.glossiness = p.a;
    return output;
}
"""
    variant = _variant(tmp_path, text, "gbuffer")
    assert "struct Pair\n{\n    float a;\n    float b;\n};" in _stage(variant, "pixel")
    _compiles(tmp_path, variant)


def test_instanced_derives_only_the_matrices_vtxFunc_reads(tmp_path):
    variant = _variant(tmp_path, SEED, "depth", "instanced")
    vs = _stage(variant, "vertex")
    assert "static float4x4 worldViewProj;" in vs and "worldInv" not in vs
    assert "shadergenAffineInverse" not in vs
    gbuffer = _stage(_variant(tmp_path, SEED, "gbuffer", "instanced"), "vertex")
    assert "worldInv = shadergenAffineInverse(instanceWorld);" in gbuffer


@pytest.mark.parametrize("sample", sorted(p.name for p in SAMPLES.glob("*.surf.hlsl")))
def test_pruning_never_adds_anything(sample, tmp_path):
    """Per stage: the pruned program's declarations are a subset of the unpruned one's."""
    text_path = SAMPLES / sample
    checked = check(text_path, include_dirs=[SAMPLES])
    program = SurfaceProgram(checked, str(text_path))
    for spec in PASSES.values():
        if not spec.applies_to(program.render_state.type):
            continue
        for mesh in MESH_TYPES.values():
            pruned = program.variant(spec, mesh)
            whole = program.variant(spec, mesh, prune=False)
            assert len(pruned.stages) == len(whole.stages)
            for small, big in zip(pruned.stages, whole.stages, strict=True):
                assert {id(i) for i in small.selection.items} <= \
                    {id(i) for i in big.selection.items}, (spec.name, mesh.name)
                assert _lines(small.text) <= _lines(big.text), (spec.name, mesh.name)
            for key in ("vertex_attributes", "interpolants"):
                assert len(pruned.reflection[key]) <= len(whole.reflection[key])


def _lines(text: str) -> int:
    return sum(1 for ln in text.splitlines() if ln.strip() and not re.match(r"#line|//", ln))


def test_reads_before_writes_are_warnings(tmp_path):
    """What no write reaches is undefined (fxc's X4000): said at the reading statement."""
    from shadergen.build.driver import generate

    text = HEAD + """
struct Pair { float3 colour; float weight; };
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    float3 n;
    n.xy = input.uv0;
    Pair p;
    p.colour = tint;
    output.normal = n;
    output.diffuse = p.colour * p.weight;
    output.glossiness = glossiness;
    return output;
}
"""
    path = tmp_path / "w.surf.hlsl"
    path.write_text(text)
    _, diagnostics = generate(path, list(PASSES.values()), ["static"])
    warnings = sorted(d.message for d in diagnostics)
    assert warnings == [
        "'n.z' may be read before it is written in 'sufFunc' (its value is undefined on "
        "some path)",
        "'p.weight' may be read before it is written in 'sufFunc' (its value is undefined "
        "on some path)"]
    lines = {d.location.line for d in diagnostics}
    source = text.splitlines()
    assert {source[line - 1].strip() for line in lines} == {
        "output.normal = n;", "output.diffuse = p.colour * p.weight;"}
