"""`Anchors`: the offsets of a preprocessed text whose line has a comment above it
or after its code are exactly those the printer's fast test finds (checked offset by offset
against resolving each location, across includes, macro expansions and `#line`)."""

from __future__ import annotations

from shadergen.build.translate import translate
from shadergen.frontend.comments import Anchors, comments_of
from shadergen.frontend.preprocessor import preprocess
from shadergen.util.source import SourceFile

INCLUDED = """\
// helper above
float helper(float x) { return x * 2.0; }  // after helper
float plain(float x) { return x; }
"""

MAIN = """\
// licence line one
// licence line two

#define SCALE(v) ((v) * 3.0)  // after a define
#include "inc.hlsl"
/* a block
   comment */
float4 main(float4 p : POSITION) : SV_Position
{
    float a = SCALE(p.x);  // after a macro use
    // above b
    float b = helper(a);
    float c = plain(b); /* trailing block */
#line 40 "renamed.hlsl"
    // above the return, after #line
    return float4(a, b, c, 1.0);
}
"""


def _expected(location) -> bool:
    if location.macro is not None:
        return False
    found = comments_of(location.file)
    return location.line - 1 in found.own or location.line in found.trailing


def test_anchors_match_resolved_locations(tmp_path):
    (tmp_path / "inc.hlsl").write_text(INCLUDED)
    main = tmp_path / "main.hlsl"
    main.write_text(MAIN)
    pp = preprocess(SourceFile(str(main), MAIN), [tmp_path])
    anchors = Anchors(pp.source_map)
    hits = 0
    for offset in range(len(pp.text) + 2):  # past the end: the last segment still resolves
        anchored = offset in anchors
        assert anchored == _expected(pp.source_map.resolve(offset)), (offset, pp.text[offset:])
        hits += anchored
    assert hits > 0  # the sample has anchored lines in both files



def test_no_comments_no_anchors():
    text = "float4 main() : SV_Target { return 1.0; }\n"
    pp = preprocess(SourceFile("plain.hlsl", text))
    anchors = Anchors(pp.source_map)
    assert not any(offset in anchors for offset in range(len(text) + 1))


def test_scanned_comments_keep_their_lines_and_print_safely():
    text = ('float a;  // caf\u00e9 \\\n'
            '/* block\n'
            '   two */\n'
            'float b; /* inline block */ float c;\n'
            'float d; /* spans\n'
            'lines */\n'
            'string s = "// not a comment";\n')
    found = comments_of(SourceFile("scan.hlsl", text))
    assert sorted(found.trailing) == [1, 4]  # after code on its line (one line only)
    assert found.trailing[1].lines == ("// caf?",)  # ASCII only, no line continuation
    assert found.trailing[4].lines == ("/* inline block */",)
    block = found.own[3]
    assert (block.first, block.last, block.lines) == (2, 3, ("/* block", "two */"))
    assert sorted(found.own) == [3]  # the two-line comment after code is neither
    assert found.anchors == [1, 4]


def test_translated_comments_inside_and_above_functions(tmp_path):
    """The comment above a function is its declaration's; the comments of its statements
    are theirs (each found by its offset's anchored range)."""
    source = tmp_path / "commented.hlsl"
    source.write_text("""\
// above plain
float plain(float x)
{
    float y = x * 2.0;
    return y;
}

float commented(float x)
{
    // above the declaration
    float y = x + 1.0;  // after it
    return plain(y);
}

float4 main(float4 p : SV_Position) : SV_Target
{
    return float4(commented(p.x), 0.0, 0.0, 1.0);
}
""")
    glsl = translate(source, "ps", "main", [], {}).glsl
    assert "// above plain\nfloat plain(float x)" in glsl
    assert "    // above the declaration\n    float y = x + 1.0;  // after it\n" in glsl


def _kinds(text: str) -> tuple[dict[int, tuple[int, str]], dict[int, str]]:
    found = comments_of(SourceFile("edges.hlsl", text))
    return ({last: (c.first, c.text) for last, c in found.own.items()},
            {line: c.text for line, c in found.trailing.items()})


def test_scan_classifies_comments_by_the_code_beside_them():
    # at the file's start and end (no final newline), each on a line of its own
    assert _kinds("// first\nint a;\n  /* last */") == (
        {1: (1, "// first"), 3: (3, "/* last */")}, {})
    # after a string on its line: trailing; a `//` inside a string is no comment
    assert _kinds('#include "a//b.h" // why\n') == ({}, {1: "// why"})
    assert _kinds('"/" "//"\n// own\n') == ({2: (2, "// own")}, {})
    # a string continued over a line still counts its lines for what follows
    assert _kinds('x = "a\\\nb";\n// below\n') == ({3: (3, "// below")}, {})
    # two comments on one line: the first has code (a comment) after it, the second
    # code before it
    assert _kinds("/* a */ // b\n") == ({}, {1: "// b"})
    # a block comment over lines, alone: kept by its last line; `/*/` does not close one
    assert _kinds("/* one\n   two */\nint a;\n/*/ still */ int b;\n") == (
        {2: (1, "/* one\n   two */")}, {})
    # code after a comment on its line: neither kind; a multi-line one after code: neither
    assert _kinds("/* c */ int a;\nint b; /* x\n y */\n") == ({}, {})
