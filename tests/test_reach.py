"""`frontend/reach.py`: what `translate` parses of a file is what the entry can reach."""

from __future__ import annotations

import re

from shadergen.build.translate import translate
from shadergen.frontend.reach import blank_unreached
from shadergen.semantics.check import check

SOURCE = """\
#pragma warning(disable: 3078)
cbuffer Params : register(b0) { float4 tint; };
layout(push_constant) cbuffer Pushed { float4 pushed; };
static const float weights[3] = { 1.0f, 2.0f, 3.0f };
static float scale = helperForAGlobal(2.0f);
struct S { float4 v; };
struct Inner { float w; };
struct Outer { Inner inner; };        // kept through onlyA's parameter, Inner through it
struct Unused { float u; };
struct WithVariable { float a; } variable;   // declares a variable: file scope, kept

float helperForAGlobal(float x) { return x; }
float shared(float x) { return x * 2.0f; }
float shared(float2 x) { return x.x; }   // an overload: kept with its name
float onlyA(Outer o) { return shared(o.inner.w); }
float4 unused(float4 v) { return v * weights[0]; }
/* a comment { with a brace */
[numthreads(8, 1, 1)]
void entryA(uint3 id : SV_DispatchThreadID) { Outer o = (Outer)0; float y = onlyA(o); }
float4 entryB() : SV_Target { return unused(tint); }
technique11 T { pass P { SetPixelShader(CompileShader(ps_5_0, fromTechnique())); } }
float4 fromTechnique() : SV_Target { return 1; }
"""


def _kept(text: str) -> set[str]:
    """The functions whose definitions are still there (`<type> <name>(` opening a line)."""
    return set(re.findall(r"^(?:float4?|void|P|C) (\w+)\(", text, re.MULTILINE))


def test_only_what_the_entry_reaches_is_kept_and_every_offset_stays():
    text = blank_unreached(SOURCE, ["entryA"])
    assert len(text) == len(SOURCE)
    assert [m.start() for m in re.finditer("\n", text)] == \
        [m.start() for m in re.finditer("\n", SOURCE)]
    assert _kept(text) == {"shared", "onlyA", "entryA", "fromTechnique"}
    for kept in ("cbuffer Params", "cbuffer Pushed", "struct Inner", "struct Outer",
                 "struct WithVariable", "#pragma warning", "technique11 T",
                 "[numthreads(8, 1, 1)]"):
        assert kept in text
    for gone in ("unused", "entryB", "struct S", "struct Unused", "weights", "scale",
                 "helperForAGlobal"):  # static globals only unreached code names
        assert gone not in text
    text = blank_unreached(SOURCE, ["entryB"])
    assert _kept(text) == {"unused", "entryB", "fromTechnique"}
    assert "weights[3] = {" in text and "scale" not in text
    assert _kept(blank_unreached(SOURCE, ["entryB", "scale"])) == {
        "helperForAGlobal", "unused", "entryB", "fromTechnique"}


def test_hull_shaders_stay_for_a_domain_shader_and_attribute_strings_are_names():
    source = """\
struct P { float4 p : POS; };
struct C { float e[3] : SV_TessFactor; float i : SV_InsideTessFactor; };
C constants(InputPatch<P, 3> patch) { C c = (C)0; return c; }
[domain("tri")] [partitioning("integer")] [outputtopology("triangle_cw")]
[outputcontrolpoints(3)] [patchconstantfunc("constants")]
P hull(InputPatch<P, 3> patch, uint i : SV_OutputControlPointID) { return patch[i]; }
[domain("tri")]
float4 domain(C c, float3 uvw : SV_DomainLocation) : SV_Position { return uvw.xyzz; }
float4 other() : SV_Target { return 0; }
"""
    assert _kept(blank_unreached(source, ["domain"])) == {"constants", "hull", "domain"}
    assert _kept(blank_unreached(source, ["other"], hulls=False)) == {"other"}


def test_the_walk_follows_definitions_only_through_cycles_chains_and_file_scope():
    # the walk steps from definition to definition (the edges kept per text): a chain and
    # a cycle are followed to the end, a root or name defined nowhere leads nowhere, a
    # local or member named like a function keeps it (names are not scoped), and each
    # root set gets its own walk over the same kept scan
    source = """\
float viaFileScope(float x) { return x; }
technique11 T { pass P { SetPixelShader(CompileShader(ps_5_0, viaFileScope(0))); } }
float c(float x) { return a(x); }
float b(float x) { return c(x) + missing(x); }
float a(float x) { return x > 0 ? b(x - 1) : x; }
float lone(float x) { float a = x; return a; }
float shadow(float x) { float lone = x; return lone; }
float tail(float x) { return x; }
float head(float x) { return tail(x); }
"""
    assert _kept(blank_unreached(source, ["a"])) == {"viaFileScope", "a", "b", "c"}
    assert _kept(blank_unreached(source, ["nowhere"])) == {"viaFileScope"}
    assert _kept(blank_unreached(source, ["shadow"])) == {"viaFileScope", "shadow", "lone",
                                                         "a", "b", "c"}
    assert _kept(blank_unreached(source, ["head", "nowhere"])) == {"viaFileScope", "head",
                                                                  "tail"}
    assert _kept(blank_unreached(source, ["tail"])) == {"viaFileScope", "tail"}


def test_a_body_read_late_gives_the_names_it_would_have_given_at_once():
    # a function body's names are read when a walk first reaches it, from the kept scan:
    # code between comments and strings, a string's words, after a `#pragma` line; the
    # same names whichever entry reaches the body first
    source = """\
float viaString() { return 1; }
float viaCode() { return 2; }
float afterPragma() { return 3; }
struct Holder { float h; };
float outer() {
    /* viaNothing { */ float a = viaCode(); // viaNothing()
    string s = "viaString";
#pragma once
    Holder held = (Holder)0; return afterPragma() + a + 1.5e3f;
}
float viaNothing() { return 4; }
float other() { return outer(); }
"""
    both = {"viaString", "viaCode", "afterPragma", "outer"}
    for roots in (["outer"], ["other"], ["outer"]):  # the scan kept between calls
        text = blank_unreached(source, roots)
        assert _kept(text) == both | set(roots)
        assert "struct Holder" in text and "viaNothing() {" not in text


def test_every_string_of_a_run_in_brackets_names_what_it_says() -> None:
    # a run of strings inside brackets (a root signature's pieces, an attribute's words) is
    # read for names at once: each string's words, the last string's included, count (at
    # file scope, each string is read on its own)
    source = """\
float first() { return 1; }
float second() { return 2; }
float third() { return 3; }
float unnamed() { return 4; }
[attribute("first" "x\\"second"
           "third")]
float4 entry() : SV_Target { return 0; }
string s = "struct" "unnamed" ;
float4 other() : SV_Target { return 0; }
"""
    assert _kept(blank_unreached(source, ["entry"])) == {"first", "second", "third",
                                                        "unnamed", "entry"}


def test_a_block_comment_ends_at_its_first_star_slash() -> None:
    # (the comment pattern is unrolled) stars inside, a `*/` right after the opener's star,
    # braces and names inside: none of them counts, and what follows the end is code again
    source = """\
float hidden() { return 1; }
float shown() { return 2; }
/*/ { hidden() ** / * } */ /**/ /***/
float4 entry() : SV_Target { /* } hidden() **/ return shown(); /* { */ }
"""
    assert _kept(blank_unreached(source, ["entry"])) == {"shown", "entry"}
    unreached = "float f() { /* } */ return 1; }"
    text = blank_unreached(unreached + " /* open", ["g"])
    assert text == " " * len(unreached) + " /* open"  # never closed: code, left as it is


def test_unbalanced_text_is_left_for_the_parser():
    for source in ("float f() { return 1; \nfloat g() { }", "float f() { } }", "float f(( {}"):
        assert blank_unreached(source, ["g"]) == source


def test_an_error_in_a_function_the_entry_cannot_reach_does_not_stop_translate(tmp_path):
    path = tmp_path / "two.hlsl"
    path.write_text("float4 broken() : SV_Target { return undeclaredThing; }\n"
                    "float4 fine() : SV_Target { return 1; }\n")
    assert "fine" in translate(path, "ps", "fine").text
    assert any("undeclaredThing" in d.message for d in check(path).errors)  # check sees all


def test_an_error_in_a_global_the_entry_cannot_reach_does_not_stop_translate(tmp_path):
    path = tmp_path / "global.hlsl"
    path.write_text("static const float bad = undeclaredThing;\n"
                    "float4 fine() : SV_Target { return 1; }\n")
    assert "fine" in translate(path, "ps", "fine").text
    assert any("undeclaredThing" in d.message for d in check(path).errors)


def test_names_with_letters_beyond_ascii_and_numbers_with_letters() -> None:
    # `gé` is one name (not `g`); `1.f` and `0x1e5` are numbers, whose letters name nothing.
    text = ("float g(float x) { return x; }\nfloat gé(float x) { return x; }\n"
            "float f(float x) { return x; }\nfloat e5(float x) { return x; }\n"
            "float4 main() : SV_Target { return gé(1.f) + 0x1e5; }\n")
    assert _kept(blank_unreached(text, ["main"])) == {"gé", "main"}
    assert _kept(blank_unreached(text.replace("é", "e"), ["main"])) == {"ge", "main"}


def test_a_cbuffer_without_a_semicolon_ends_its_declaration() -> None:
    # `cbuffer B { ... }` needs no `;`: the functions after it are definitions of their own
    # (they were read as part of the cbuffer's declaration, and all kept); a struct's block
    # goes on to its variables, a technique's names are reached.
    text = ("cbuffer B : register(b0) { float4 tint; }\n"
            "float unused(float x) { return x; }\n"
            "float used(float x) { return x * tint.x; }\n"
            "tbuffer T { float4 other; }\n"
            "float alsoUnused() { return other.x; }\n"
            "technique11 Tech { pass P { SetPixelShader(CompileShader(ps_5_0, named())); } }\n"
            "float4 named() : SV_Target { return 0; }\n"
            "struct S { float v; } s;\n"
            "float throughS() { return s.v; }\n"
            "float4 main() : SV_Target { return used(1); }\n")
    blanked = blank_unreached(text, ["main"])
    assert _kept(blanked) == {"used", "named", "main"}
    assert "cbuffer B" in blanked and "tbuffer T" in blanked and "struct S" in blanked


def test_globals_that_take_no_register_go_with_what_reaches_them() -> None:
    # Static, groupshared and numeric globals are kept only when reached; resources (their
    # registers are assigned in declaration order), several declarators, templates and
    # anything unsure stay.
    text = ("static const float2 ring[2] = { { 1, 0 }, { -1, 0 } };\n"
            "static const int unusedCount = 3;\n"
            "groupshared float cache[64];\n"
            "groupshared uint unusedShared[64];\n"
            "float4 unusedUniform : register(c2);\n"
            "row_major float4x4 unusedMatrix;\n"
            "Texture2D unusedTexture;\n"
            "SamplerState unusedSampler : register(s3);\n"
            "float keptA = 1, keptB = f(2, 3);\n"
            "vector<float, 4> keptVector;\n"
            "static const float /* a comment */ unusedCommented = 1;\n"
            "static const float3 axis = float3(ring[0], unusedCount2);\n"
            "float4 main() : SV_Target { cache[0] = 1; return ring[1].xyxy + axis.x; }\n")
    blanked = blank_unreached(text, ["main"])
    assert len(blanked) == len(text)
    for kept in ("ring[2]", "cache[64]", "Texture2D unusedTexture",
                 "SamplerState unusedSampler", "keptA = 1, keptB", "keptVector",
                 "axis"):
        assert kept in blanked
    for gone in ("unusedCount ", "unusedShared", "unusedUniform", "unusedMatrix",
                 "unusedCommented"):
        assert gone not in blanked


def test_no_global_is_dropped_after_an_annotation() -> None:
    # An annotation's `;` ends no declaration: `float test[2] = ...;` in it is no global.
    text = ("static const uint unusedFirst = 1;\n"
            "string s < string b = \"x\"; float test[2] = { 1, 2 }; > ;\n"
            "static const uint unusedAfter = 1;\n"
            "float main(float f) : SV_Target { return f; }\n")
    blanked = blank_unreached(text, ["main"])
    assert "unusedFirst" not in blanked
    assert "float test[2] = { 1, 2 };" in blanked and "unusedAfter" in blanked


def test_blanking_keeps_every_offset_in_ascii_and_beyond() -> None:
    text = ("float gé(float x)\n{\n\treturn x; // é\n}\nfloat g(float x)\n{\r\n\treturn x;\n}\n"
            "float4 main() : SV_Target { return 0; }\n")
    blanked = blank_unreached(text, ["main"])
    assert len(blanked) == len(text)
    assert [i for i, c in enumerate(blanked) if c == "\n"] == \
        [i for i, c in enumerate(text) if c == "\n"]
    assert blanked.split("\n")[-2] == "float4 main() : SV_Target { return 0; }"
    assert set(blanked[:blanked.index("float4 main")]) == {" ", "\n"}
