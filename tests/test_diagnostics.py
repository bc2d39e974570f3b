"""Diagnostics render clang-style (with tabs and CRLF handled) and as JSON."""

from __future__ import annotations

import json

from shadergen.util.diagnostics import Diagnostic, Note, render_json, render_text
from shadergen.util.source import Location, SourceFile


def _at(text: str, line: int, column: int) -> Location:
    return Location(SourceFile("shader.hlsl", text), line, column)


def test_clang_style_with_caret():
    loc = _at("float4 x = 1\nfloat y;\n", 1, 12)
    text = render_text([Diagnostic.error("expected ';' after expression", loc)])
    assert text.splitlines() == [
        "shader.hlsl:1:12: error: expected ';' after expression",
        "float4 x = 1",
        "           ^",
    ]


def test_tabs_expand_and_caret_follows():
    loc = _at("\tfloat\tx = @;\n", 1, 12)
    lines = render_text([Diagnostic.error("unexpected character '@'", loc)]).splitlines()
    assert lines[1] == "    float   x = @;"
    assert lines[2].index("^") == lines[1].index("@")


def test_crlf_line_has_no_carriage_return():
    loc = _at("a;\r\nbad line\r\n", 2, 5)
    lines = render_text([Diagnostic.error("oops", loc)]).splitlines()
    assert lines[1] == "bad line"
    assert lines[2] == "    ^"


def test_notes_follow_their_error():
    file = SourceFile("a.hlsl", "x\ny\n")
    diag = Diagnostic.error("first", Location(file, 2, 1),
                            [Note("declared here", Location(file, 1, 1))])
    lines = render_text([diag]).splitlines()
    assert lines[0] == "a.hlsl:2:1: error: first"
    assert lines[3] == "a.hlsl:1:1: note: declared here"


def test_presumed_location_from_line_directive():
    file = SourceFile("gen.hlsl", "x\ny\n")
    loc = Location(file, 2, 1, presumed=("original.surf.hlsl", 40))
    assert render_text([Diagnostic.error("bad", loc)]).splitlines()[:2] == [
        "original.surf.hlsl:40:1: error: bad", "y"]


def test_json_form():
    loc = _at("abc\n", 1, 2)
    data = json.loads(render_json([Diagnostic.warning("w", loc, [Note("n")])]))
    assert data == [{"severity": "warning", "message": "w",
                     "location": {"file": "shader.hlsl", "line": 1, "column": 2},
                     "notes": [{"message": "n", "location": None}]}]
