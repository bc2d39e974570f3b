"""Stage assembly: each stage holds what its entry functions reach, and nothing else."""

from __future__ import annotations

from shadergen.analysis.selection import ProgramIndex, side_effects
from shadergen.codegen.generator import SurfaceProgram
from shadergen.codegen.hlsl.line_printer import (
    GENERATED_MARKER,
    LineMappedPrinter,
    resolve_generated,
)
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.semantics.check import check

SURFACE = """
RenderType { opaque; };
ShaderConstant { float bend : ui_slider_0_1_Bend; float3 tint : ui_color_Tint; };
TextureResource { Texture2D albedoTex; Texture2D unusedTex; };
struct Wave { float height; };
static const float kScale = 2.0f;
static const float kUnused = 3.0f;
Wave wave(float x) { Wave w; w.height = sin(x) * kScale; return w; }
float shade(float3 c) { return dot(c, 1); }
float shade(float c) { return c; }
float3 never() { return 0; }
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position + wave(input.uv0.x).height * bend, 1),
                          worldViewProj);
    output.uv0 = input.uv0;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = albedoTex.Sample(samplerLinear, input.uv0).rgb * tint * shade(1.0f);
    output.normal = float3(0, 0, 1);
    return output;
}
"""


def _program(tmp_path, text=SURFACE):
    path = tmp_path / "s.surf.hlsl"
    path.write_text(text)
    checked = check(path)
    assert not checked.errors, [d.message for d in checked.errors]
    return SurfaceProgram(checked, str(path))


def _names(selection):
    return {n for item in selection.items for n in item.names}


def test_each_stage_reaches_only_its_own_declarations(tmp_path):
    program = _program(tmp_path)
    variant = program.variant(discover_passes()["forward"], MESH_TYPES["static"])
    vs, ps = (s.selection for s in variant.stages)
    assert {"vtxFunc", "wave", "Wave", "kScale", "bend", "worldViewProj"} <= _names(vs)
    assert not {"sufFunc", "albedoTex", "shade", "never", "kUnused", "samplerLinear"} & _names(vs)
    assert {"sufFunc", "albedoTex", "shade", "samplerLinear", "lightFuncForward",
            "lightVectors"} <= _names(ps)
    assert not {"vtxFunc", "wave", "Wave", "kScale", "never", "kUnused", "unusedTex"} & _names(ps)
    # overloads of a called function come along: which one is picked is the compiler's business
    assert sum(1 for i in ps.items if i.names == ("shade",)) == 2


def test_registers_are_the_same_in_every_variant(tmp_path):
    program = _program(tmp_path)
    passes = discover_passes()
    registers = set()
    for spec in ("gbuffer", "material", "forward"):
        for mesh in MESH_TYPES.values():
            reflection = program.variant(passes[spec], mesh).reflection
            registers |= {(t["name"], t["register"]) for t in reflection["textures"]}
    assert ("albedoTex", "t0") in registers and ("lightBuffer", "t64") in registers
    assert len({name for name, _ in registers}) == len(registers)


def test_instanced_vertex_stage_replaces_the_per_object_cbuffer(tmp_path):
    program = _program(tmp_path)
    variant = program.variant(discover_passes()["gbuffer"], MESH_TYPES["instanced"])
    vs = variant.stages[0]
    assert "PerObject" not in vs.text and "static float4x4 worldViewProj;" in vs.text
    assert [a["rate"] for a in variant.reflection["vertex_attributes"]][-3:] == ["instance"] * 3


def test_side_effects_decide_the_depth_pixel_shader(tmp_path):
    opaque = _program(tmp_path)
    depth = discover_passes()["depth"]
    assert opaque.variant(depth, MESH_TYPES["static"]).omitted_pixel_reason is not None
    clipped = _program(tmp_path, SURFACE.replace("output.normal = float3(0, 0, 1);",
                                                 "output.normal = float3(0, 0, 1);\n"
                                                 "    clip(output.diffuse.r - 0.5f);"))
    variant = clipped.variant(depth, MESH_TYPES["static"])
    assert variant.omitted_pixel_reason is None
    assert [type(n).__name__ for n in side_effects(variant.stages[1].selection)] == ["Call"]


def _attribution(text: str) -> dict[str, int]:
    """Each printed line's source line, as a compiler reading the `#line` directives sees it."""
    out, current = {}, 0
    for line in text.split("\n"):
        if line.startswith("#line "):
            current = int(line.split()[1])
            continue
        out[line.strip()] = current
        current += 1
    return out


def test_line_directives_attribute_every_statement_to_its_source_line(tmp_path):
    program = _program(tmp_path)
    decls = [i.decl for i in program.index.items
             if i.origin == "user" and i.names in (("wave",), ("shade",), ("vtxFunc",))]
    text = LineMappedPrinter().declarations(decls)
    assert text.split("\n")[0] == f'#line 8 "{tmp_path / "s.surf.hlsl"}"'
    assert text.split("\n")[-1] == GENERATED_MARKER
    seen = _attribution(text)
    assert seen["w.height = sin(x) * kScale;"] == 8  # a one-line function: all on line 8
    assert seen["return c;"] == 10
    assert seen["output.uv0 = input.uv0;"] == 17
    assert seen["VTX_FUNC_OUTPUT output;"] == 14
    # a multi-line function whose printed lines follow the source needs no directive per line
    directives = text.split("VTX_FUNC_OUTPUT vtxFunc")[1].count("#line")
    assert directives == 1  # only after the call that spans two source lines
    resolved = resolve_generated("a\n" + text + "\nb", "gen.hlsl").split("\n")
    assert resolved[-2] == f'#line {len(resolved)} "gen.hlsl"' and resolved[-1] == "b"


USES = """
typedef uint Count;
typedef float Weight;
typedef float Default;
typedef float Spelled;
cbuffer Params { float a; float b <Weight w = 1;>; };
struct Item { float x = (Default)1; float y; };
StructuredBuffer<Item> items;
RWStructuredBuffer<float> results;
float twice(float v) { return v * 2; }
float twice(float2 v) { return v.x * 2; }
[numthreads((Count)4, 1, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    [unroll] for (int i = 0; i < 2; i++) { results[id.x] += twice(items[i].x) * a; }
    Spelled s = 1;
    results[id.x] += s;
}
"""


def test_recorded_uses_are_what_a_walk_of_the_tree_finds(tmp_path):
    """The checker's record of each declaration's uses (no walk) gives the items the walk
    in source order does, including type names in attributes, annotations and a field's
    default, which nothing checks."""
    path = tmp_path / "uses.hlsl"
    path.write_text(USES)
    checked = check(path)
    assert not checked.errors, [d.message for d in checked.errors]
    index = ProgramIndex()
    index.add_unit(checked.unit, "user", checked.model)
    for item in index.items:
        walked = sorted(target.names for target, _ in index.references(item))
        assert sorted(target.names for target in index.uses_of(item)) == walked, item.names
    main = index.named("main")[0]
    assert {n for target in index.uses_of(main) for n in target.names} == {
        "Count", "Spelled", "items", "results", "twice", "a", "b"}
    assert {n for target in index.uses_of(index.named("a")[0]) for n in target.names} == {
        "Weight"}
    assert [t.names for t in index.uses_of(index.named("Item")[0])] == [("Default",)]


def test_recorded_uses_follow_a_unit_added_later(tmp_path):
    """A unit added after an item's uses were worked out can declare a type it names (a
    pass's default lighting is added on demand): the uses are then worked out again."""
    checked = []
    for name, text in (("a.hlsl", "struct S { float x; };\nfloat f(S s) { return s.x; }\n"),
                       ("b.hlsl", "struct S { float y; };\n")):
        (tmp_path / name).write_text(text)
        checked.append(check(tmp_path / name))
    index = ProgramIndex()
    index.add_unit(checked[0].unit, "user", checked[0].model)
    function = index.named("f")[0]
    assert [t.origin for t in index.uses_of(function)] == ["user"]
    index.add_unit(checked[1].unit, "lighting", checked[1].model)
    walked = [target for target, _ in index.references(function)]
    assert index.uses_of(function) == walked and walked[0].origin == "lighting"


def test_a_type_named_like_a_numeric_one_is_found_by_the_walk():
    """The checker records no use of a numeric type name (`float4` names no declaration),
    but a struct or typedef may take one (the checker still reads the name as the numeric
    type): selection then finds uses by the walk, which counts the name as the item's."""
    plain = check("struct S { float a; }; float4 g(float2 p : P) : SV_Target"
                  " { S s; s.a = p.x; return s.a; }")
    named = check("struct half2 { float a; }; typedef float3 int4; float4 g(float2 p : P)"
                  " : SV_Target { half2 h = p; int4 k = 1; return float4(h, k.xy); }")
    for checked, expected, numeric_named in ((plain, {"S"}, False),
                                             (named, {"half2", "int4"}, True)):
        assert not checked.errors, [d.message for d in checked.errors]
        index = ProgramIndex()
        index.add_unit(checked.unit, "user", checked.model)
        assert index.numeric_named is numeric_named
        function = index.named("g")[0]
        assert {n for target in index.uses_of(function) for n in target.names} == expected
        assert index.uses_of(function) == [target for target, _ in index.references(function)]
