"""Constructs of public D3D11/D3D12 code (issue 19), each on a small shader of our own,
and the corpus benchmark on a two-file manifest.  The shaders in tests/hlsl/corpus/
(d3d12_root_signature_ps, overloads_not_recursion_cs, fx_state_blocks_ps) also go through
the printer → glslang SPIR-V round trip with the rest of that corpus."""

from __future__ import annotations

import argparse
import json
import shutil

from conftest import CORPUS

from shadergen import parse
from shadergen.frontend import ast
from shadergen.frontend.preprocessor import preprocess
from shadergen.frontend.printer import print_hlsl
from shadergen.semantics.check import check
from shadergen.util.source import SourceFile


def _errors(source: str) -> list[str]:
    return [d.message for d in check(source).errors]


def test_adjacent_string_literals_are_one_string():
    unit = parse('#define RS "RootFlags(0), " \\\n    "CBV(b0)"\n'
                 "[RootSignature(RS)] float4 main() : SV_Target { return 1; }\n")
    (literal,) = unit.decls[0].attributes[0].args
    assert literal.text == '"RootFlags(0), CBV(b0)"'
    assert '[RootSignature("RootFlags(0), CBV(b0)")]' in print_hlsl(unit)


def test_overloads_calling_each_other_are_not_recursion():
    source = ("float M(float a, float b) { return max(a, b); }\n"
              "float M(float2 v) { return M(v.x, v.y); }\n")
    assert _errors(source) == []


def test_recursion_through_overloads_is_still_found():
    source = ("float M(float a);\n"
              "float M(float2 v) { return M(v.x); }\n"
              "float M(float a) { return M(float2(a, a)); }\n")
    errors = _errors(source)
    assert len(errors) == 1 and errors[0].startswith("recursion is not allowed in HLSL: M -> M")


def test_struct_inside_cbuffer_is_hoisted_before_it():
    unit = parse("cbuffer C { struct L { float4 d; } light; struct M { float x; }; float t; };")
    assert [type(d).__name__ for d in unit.decls] == ["StructDecl", "StructDecl", "BufferDecl"]
    assert [m.declarators[0].name for m in unit.decls[2].members] == ["light", "t"]
    assert check("cbuffer C { struct L { float4 d; } light; };\n"
                 "float4 f() { return light.d; }\n").errors == []


def test_anonymous_typedef_struct_names_a_type():
    source = ("typedef struct { float a; } A;\ntypedef struct T { float b; } B, C;\n"
              "float f() { A x; C y; x.a = 1; y.b = 2; return (A)x.a + y.b; }\n")
    assert _errors(source.replace("(A)x.a", "x.a")) == []
    unit = parse(source.replace("(A)x.a", "x.a"))
    assert [d.name for d in unit.decls if isinstance(d, ast.StructDecl)] == ["A", "T"]


def test_fx_sampler_state_is_kept_and_printed():
    source = "SamplerState s { Filter = MIN_MAG_MIP_LINEAR; AddressU = Wrap; } : register(s0);"
    unit = parse(source)
    state = unit.decls[0].declarators[0].sampler_state
    assert [(e.name, e.value.name) for e in state] == [("Filter", "MIN_MAG_MIP_LINEAR"),
                                                       ("AddressU", "Wrap")]
    printed = print_hlsl(unit)
    assert "SamplerState s { Filter = MIN_MAG_MIP_LINEAR; AddressU = Wrap; } : register(s0);" \
        in printed
    assert parse(printed) == unit
    assert _errors(source) == []  # the state names are FX values, not program names


def test_integer_literal_swizzle():
    assert _errors("float2 f() { return 3.xx; }\nfloat g() { return 1.0f + 2.f; }") == []
    unit = parse("float2 f() { return 3.xx; }")
    member = unit.decls[0].body.stmts[0].value
    assert isinstance(member, ast.Member) and member.name == "xx"
    assert member.object.kind == "int"


def test_paste_expands_macro_arguments_first():
    pp = preprocess(SourceFile("m.hlsl", "#define B(x) b##x\n#define SLOT 3\n"
                               "#define CAT(a, b) a ## b\n#define V v\nB(SLOT) CAT(V, 2)\n"), (),
                    {})
    assert pp.text.strip() == "b3 v2"


def test_backslash_include_paths(tmp_path):
    (tmp_path / "common").mkdir()
    (tmp_path / "common" / "defs.hlsli").write_text("#define ONE 1\n")
    (tmp_path / "shaders").mkdir()
    main = tmp_path / "shaders" / "a.hlsl"
    main.write_text('#include "..\\common\\defs.hlsli"\nint x = ONE;\n')
    unit = parse(main, include_dirs=[tmp_path])
    assert unit.decls[0].declarators[0].init.text == "1"


def test_constant_buffer_template_reads_as_its_struct():
    source = ("struct P { float4 tint; };\nConstantBuffer<P> params : register(b0);\n"
              "float4 f() { return params.tint; }\n")
    assert _errors(source) == []
    assert _errors(source.replace("params.tint", "params.nope")) != []


def test_stray_semicolons_between_declarations():
    unit = parse("float f() { return 1; };\n;\nfloat g;\n")
    assert [type(d).__name__ for d in unit.decls] == ["FunctionDecl", "VarDecl"]


def test_corpus_benchmark_on_a_small_manifest(tmp_path):
    """The benchmark's table over two of our own corpus files, one made to fail to check."""
    from shadergen.bench import corpus

    src = tmp_path / "src" / "own+repo"
    src.mkdir(parents=True)
    good = "overloads_not_recursion_cs.hlsl"
    shutil.copy(CORPUS / good, src / good)
    (src / "bad_cs.hlsl").write_text(
        (CORPUS / good).read_text().replace("float2 two = 2.xx;", "float2 two = undefined;"))
    entries = [{"repo": "own/repo", "commit": "0", "licence": "MIT", "path": f"own+repo/{name}",
                "stage": "comp", "entry": "main", "include_dirs": ["own+repo"], "defines": {},
                "glslang_accepts": True} for name in (good, "bad_cs.hlsl")]
    entries.append({**entries[0], "path": "own+repo/missing.hlsl", "glslang_accepts": False})
    manifest = tmp_path / "manifest.json"
    manifest.write_text(json.dumps({"root": "src", "entries": entries}))
    result = corpus.BENCHMARK.run(argparse.Namespace(manifest=manifest, repo=None, jobs=1))
    total = result.rows[-1]
    assert (total["files"], total["check clean"], total["internal errors"]) == (2, 1, 0)
    assert total["same SPIR-V"] == 1  # the bad file's printed text is rejected by glslang too
    assert any("undeclared" in note for note in result.notes)


def test_front_end_benchmark_compares_with_glslang_on_one_file():
    """A tiny run: every stage has a row, glslang is the 1x reference, and print includes
    parsing (so it cannot be cheaper than parse alone by more than noise)."""
    from shadergen.bench import front_end

    options = argparse.Namespace(lines=300, repeat=1, corpus=CORPUS)
    result = front_end.BENCHMARK.run(options)
    stages = [row["stage"] for row in result.rows]
    assert stages[0].startswith("glslangValidator") and result.rows[0]["x glslang"] == 1
    assert any(s.startswith("shadergen print") for s in stages)
    assert all(row["lines"] >= 300 for row in result.rows)
    # a difference of two timings may dip below zero by noise in one short repeat
    assert all(row["cpu s"] >= 0 for row in result.rows if "difference" not in row["stage"])


def test_wave_intrinsics_and_a_comment_inside_an_expression():
    source = ("RWStructuredBuffer<float> o;\n[numthreads(64, 1, 1)] void main(uint3 id : "
              "SV_DispatchThreadID) {\n  float v = o[id.x];\n"
              "  bool keep = v > 0   // lanes with work\n      && !isnan(v);  /* real */\n"
              "  float total = WaveActiveSum(keep ? v : 0.0) + WaveReadLaneAt(v, 0);\n"
              "  uint4 ballot = WaveActiveBallot(keep);\n"
              "  if (WaveIsFirstLane()) o[0] = total + WaveActiveCountBits(keep)\n"
              "      + WaveGetLaneIndex() + ballot.x;\n}\n")
    assert _errors(source) == []
    unit = check(source).unit
    keep = unit.decls[1].body.stmts[1].decl.declarators[0].init
    assert isinstance(keep, ast.Binary) and keep.op == "&&"
    assert _errors(source.replace("WaveActiveBallot(keep)", "WaveActiveBallot(keep, 1)")) != []


def test_corpus_benchmark_bad_manifest_is_a_message_not_a_traceback(tmp_path, capsys):
    from shadergen.cli.main import main

    bad = tmp_path / "manifest.json"
    for text in (None, "{not json", '{"entries": [{"path": "x"}]}'):
        if text is not None:
            bad.write_text(text)
        try:
            code = main(["bench", "corpus", "--manifest", str(bad)])
        except SystemExit as stop:
            code = stop.code
        err = capsys.readouterr().err
        assert code == 1 and "corpus manifest" in err and "Traceback" not in err


def test_binary_literals_are_held_as_hex():
    unit = parse("static const uint a = 0b0101u; static const int b = 0B11;")
    texts = [d.declarators[0].init.text for d in unit.decls]
    assert texts == ["0x5u", "0x3"]
    assert _errors("static const uint a = 0b0101u; uint f() { return a + 0b1; }") == []


def test_anonymous_structs_are_named_after_their_first_variable():
    unit = parse("struct { float4 t; } m, n[2]; struct { float unused; };\n"
                 "float4 f() { struct { float x; } v; v.x = 1; return m.t + n[1].t + v.x; }")
    struct, variables, function = unit.decls
    assert struct.name == "__anonymous_m" and variables.type.name == "__anonymous_m"
    assert [d.name for d in variables.declarators] == ["m", "n"]
    local = function.body.stmts[0]
    assert isinstance(local, ast.StructDecl) and local.name == "__anonymous_v"
    assert _errors(print_hlsl(unit)) == []
