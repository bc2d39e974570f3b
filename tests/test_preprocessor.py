"""Tests for the preprocessor: output text, and the exact original location of tokens."""

from __future__ import annotations

import itertools
import os
import random
import re
import time
from pathlib import Path

import pytest

from shadergen.frontend.preprocessor import (
    _FOUND_ONE_BY_ONE,
    PreprocessedSource,
    _first_name,
    _NextNames,
    preprocess,
)
from shadergen.util.diagnostics import CompileError, Diagnostic, Severity
from shadergen.util.source import Location, SourceFile

# --- helpers ---------------------------------------------------------------------------------


def run(text: str, path: str = "main.hlsl", **kwargs: object) -> PreprocessedSource:
    return preprocess(SourceFile(path, text), **kwargs)  # type: ignore[arg-type]


def where(pp: PreprocessedSource, needle: str, nth: int = 0) -> tuple[str, int, int]:
    """(reported path, reported line, column) of the nth occurrence of `needle` in the output."""
    offset = -1
    for _ in range(nth + 1):
        offset = pp.text.index(needle, offset + 1)
    loc = pp.source_map.resolve(offset)
    return loc.path, loc.reported_line, loc.column


def resolve(pp: PreprocessedSource, needle: str) -> Location:
    return pp.source_map.resolve(pp.text.index(needle))


def error(text: str, path: str = "main.hlsl", **kwargs: object) -> Diagnostic:
    with pytest.raises(CompileError) as info:
        run(text, path, **kwargs)
    diag = info.value.diagnostics[0]
    assert diag.severity is Severity.ERROR
    return diag


def at(diag: Diagnostic) -> tuple[str, int, int]:
    assert diag.location is not None
    return diag.location.path, diag.location.reported_line, diag.location.column


def write(root: Path, name: str, text: str) -> Path:
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# --- verbatim text and the map ---------------------------------------------------------------


def test_plain_text_is_copied_and_every_character_maps_back() -> None:
    src = "float4 main() : SV_Target\n{\n    return 1;\n}"
    pp = run(src)
    assert pp.text == src + "\n"
    lines = src.split("\n")
    for offset, char in enumerate(pp.text):
        loc = pp.source_map.resolve(offset)
        line = lines[loc.line - 1]
        assert (line + "\n")[loc.column - 1] == char
    assert pp.files == ["main.hlsl"]
    assert pp.diagnostics == []


def test_runs_of_plain_lines_map_line_by_line_around_a_macro_and_a_line_directive() -> None:
    body = "".join(f"int a{k} = {k};\n" for k in range(6))
    pp = run(f"#define N 9\n{body}int n = N;\n{body}#line 50 \"x.h\"\n{body}")
    assert pp.text == body + "int n = 9;\n" + body * 2
    assert where(pp, "a0") == ("main.hlsl", 2, 5)
    assert where(pp, "a5 = 5;") == ("main.hlsl", 7, 5)
    assert where(pp, "9;") == ("main.hlsl", 8, 9)
    assert where(pp, "a2", 1) == ("main.hlsl", 11, 5)
    assert where(pp, "a3", 2) == ("x.h", 53, 5)
    loc = pp.source_map.resolve(len(pp.text) + 3)  # past the end: the last line goes on
    assert (loc.line, loc.column) == (21, len("int a5 = 5;") + 5)


def test_crlf_lone_cr_and_tabs() -> None:
    pp = run("int a;\r\n\tint b;\rint\tc;\r\n")
    assert pp.text == "int a;\n\tint b;\nint\tc;\n"
    assert where(pp, "int b") == ("main.hlsl", 2, 2)
    assert where(pp, "c;") == ("main.hlsl", 3, 5)


def test_continuation_joins_lines_and_maps_to_the_next_physical_line() -> None:
    pp = run("int a = 1 + \\\n    2;\nint b;\n")
    assert pp.text == "int a = 1 +     2;\nint b;\n"
    assert where(pp, "1") == ("main.hlsl", 1, 9)
    assert where(pp, "2") == ("main.hlsl", 2, 5)
    assert where(pp, "int b") == ("main.hlsl", 3, 1)


def test_comments_are_kept_and_hide_macros_and_directives() -> None:
    src = ("#define X 42\n"
           "int a = X; // X here\n"
           "/* X\n"
           "#define X 7\n"
           "*/ int b = X; /* X */\n"
           'string s = "X /* X";\n'
           "int c = X;\n")
    pp = run(src)
    assert pp.text == ("int a = 42; // X here\n/* X\n#define X 7\n*/ int b = 42; /* X */\n"
                       'string s = "X /* X";\nint c = 42;\n')
    assert where(pp, "#define X 7") == ("main.hlsl", 4, 1)
    assert where(pp, "int b") == ("main.hlsl", 5, 4)
    assert where(pp, "/* X */") == ("main.hlsl", 5, 15)


def test_directive_may_follow_a_comment_and_carry_one() -> None:
    pp = run("/* lead */ #define A 1\n#define B 2 /* spans\n lines */ + 3\nint x = A + B;\n")
    assert pp.text == "int x = 1 + 2 + 3;\n"
    assert where(pp, "int x") == ("main.hlsl", 4, 1)


def test_unterminated_block_comment_is_an_error_at_its_start() -> None:
    diag = error("int a;\n  int b; /* open\nstill\n")
    assert diag.message == "unterminated /* comment"
    assert at(diag) == ("main.hlsl", 2, 10)


def test_every_output_line_ends_in_newline() -> None:
    pp = run("#define E\na E\n#pragma x\nb")
    assert pp.text == "a \n#pragma x\nb\n"
    assert all(line.endswith("\n") for line in pp.text.splitlines(keepends=True))


def test_nul_byte_and_bom_pass_through() -> None:
    pp = run("\ufeff#define A 1\nint\x00 x = A;\n")
    assert pp.text == "int\x00 x = 1;\n"
    assert where(pp, "x =") == ("main.hlsl", 2, 6)
    pp = run("\ufeffint a;\n")
    assert pp.text.strip() == "int a;"
    assert where(pp, "int") == ("main.hlsl", 1, 2)


# --- macros ----------------------------------------------------------------------------------


def test_object_macro_maps_to_invocation_and_resumes_after_it() -> None:
    pp = run("#define VALUE (1 + 2)\n\tint x = VALUE; int y;\n")
    assert pp.text == "\tint x = (1 + 2); int y;\n"
    for offset in range(pp.text.index("("), pp.text.index(";")):
        loc = pp.source_map.resolve(offset)
        assert (loc.line, loc.column) == (2, 10)
        assert loc.macro is not None and loc.macro.name == "VALUE"
        assert loc.macro.definition is not None
        assert (loc.macro.definition.line, loc.macro.definition.column) == (1, 9)
    assert where(pp, "; int") == ("main.hlsl", 2, 15)
    assert where(pp, "int y") == ("main.hlsl", 2, 17)
    assert resolve(pp, "int y").macro is None


def test_nested_expansion_maps_to_the_outermost_invocation() -> None:
    pp = run("#define INNER 5\n#define OUTER (INNER * 2)\n  a = OUTER;\n")
    assert pp.text == "  a = (5 * 2);\n"
    loc = resolve(pp, "5")
    assert (loc.line, loc.column, loc.macro and loc.macro.name) == (3, 7, "OUTER")


def test_function_like_invocation_spanning_lines_is_emitted_on_one_line() -> None:
    src = ("#define MUL(a, b) ((a) * (b))\n"
           "float r = MUL(x,   // first\n"
           "              y /* second */\n"
           "   ) + z;\n"
           "float w;\n")
    pp = run(src)
    assert pp.text == "float r = ((x) * (y)) + z;\nfloat w;\n"
    assert where(pp, "((x)") == ("main.hlsl", 2, 11)
    assert where(pp, "+ z") == ("main.hlsl", 4, 6)
    assert where(pp, "z;") == ("main.hlsl", 4, 8)
    assert where(pp, "float w") == ("main.hlsl", 5, 1)


def test_function_like_name_with_paren_on_a_later_line() -> None:
    pp = run("#define F(x) [x]\nint a = F\n\n  (3); int b = F;\n")
    assert pp.text == "int a = [3]; int b = F;\n"
    assert where(pp, "int b") == ("main.hlsl", 4, 8)
    assert where(pp, "F;") == ("main.hlsl", 4, 16)


def test_function_like_name_without_paren_is_left_alone() -> None:
    pp = run("#define F(x) x\nint F;\n#define G\nF\n")
    assert pp.text == "int F;\nF\n"


def test_rescan_does_not_reexpand_a_macro_inside_its_own_expansion() -> None:
    pp = run("#define foo foo + 1\n#define a b\n#define b a\n"
             "#define f(x) x f\nfoo a b f(1)(2)\n")
    assert pp.text == "foo + 1 a b 1 f(2)\n"


def test_standard_rescan_examples() -> None:
    src = ("#define x 3\n#define f(a) f(x * (a))\n#undef x\n#define x 2\n#define g f\n"
           "#define z z[0]\n#define h g(~\n#define m(a) a(w)\n#define w 0,1\n"
           "#define t(a) a\n#define p() int\n#define q(x) x\n#define r(x,y) x ## y\n"
           "f(y+1) + f(f(z)) % t(t(g)(0) + t)(1);\n"
           "g(x+(3,4)-w) | h 5) & m\n(f)^m(m);\n"
           "p() i[q()] = { q(1), r(2,3), r(4,), r(,5), r(,) };\n")
    pp = run(src)
    lines = pp.text.splitlines()
    assert lines[0] == "f(2 * (y+1)) + f(2 * (f(2 * (z[0])))) % f(2 * (0)) + t(1);"
    assert lines[1] == "f(2 * (2+(3,4)-0,1)) | f(2 * (~ 5)) & f(2 * (0,1))^m(0,1);"
    assert lines[2] == "int i[] = { 1, 23, 4, 5,  };"


def test_stringize_paste_and_variadic() -> None:
    src = ("#define S(x) #x\n#define CAT(a, b) a ## b\n#define V(fmt, ...) call(fmt, __VA_ARGS__)\n"
           "#define G(fmt, ...) call(fmt, ## __VA_ARGS__)\n#define N(args...) n(args)\n"
           'S( a  "q\\n" + b ) CAT(tex, 2D) CAT(, x) V(1, 2, 3) V(1) G(0) G(0, 9) N(4, 5)\n')
    pp = run(src)
    assert pp.text == ('"a \\"q\\\\n\\" + b" tex2D x call(1, 2, 3) call(1,) call(0) '
                       "call(0, 9) n(4, 5)\n")


def test_empty_argument_calls() -> None:
    pp = run("#define Z() zero\n#define O(a) [a]\n#define T(a, b) a|b\nZ() O() T(,) T( , 1)\n")
    assert pp.text == "zero [] | |1\n"


def test_wrong_argument_count_is_an_error_at_the_invocation() -> None:
    diag = error("#define F(a, b) a\nint x =\n   F(1);\n")
    assert "wrong number of arguments" in diag.message
    assert at(diag) == ("main.hlsl", 3, 4)
    diag = error("#define Z() 0\nZ(1)\n")
    assert at(diag) == ("main.hlsl", 2, 1)


def test_unterminated_argument_list_is_an_error_at_the_macro_name() -> None:
    diag = error("#define F(a) a\nint x;\n  y = F(1,\n 2\n")
    assert "unterminated argument list" in diag.message
    assert at(diag) == ("main.hlsl", 3, 7)


def test_line_and_file_builtins() -> None:
    pp = run("a __LINE__\n#define L __LINE__ __FILE__\n\nL\n", path="dir/x.hlsl")
    assert pp.text == 'a 1\n\n4 "dir/x.hlsl"\n'
    assert resolve(pp, "1").macro is not None


def test_command_line_defines() -> None:
    pp = run("#ifdef DEBUG\nd VALUE F(2)\n#endif\n",
             defines={"DEBUG": "1", "VALUE": "7", "F(x)": "(x*x)"})
    assert pp.text == "d 7 (2*2)\n"
    loc = resolve(pp, "7")
    assert loc.macro is not None and loc.macro.definition is None
    assert (loc.line, loc.column) == (2, 3)


def test_redefinition_warns_only_when_the_body_differs() -> None:
    pp = run("#define A 1 + 2\n#define A 1 /* c */ +   2\n#define A 3\nA\n", defines={"B": "1"})
    assert pp.text == "3\n"
    assert len(pp.diagnostics) == 1
    diag = pp.diagnostics[0]
    assert diag.severity is Severity.WARNING and "redefined" in diag.message
    assert at(diag) == ("main.hlsl", 3, 9)
    assert diag.notes[0].location is not None and diag.notes[0].location.line == 1


def test_undef() -> None:
    pp = run("#define A 1\nA\n#undef A\nA\n")
    assert pp.text == "1\nA\n"


def test_macros_are_not_expanded_in_strings() -> None:
    pp = run('#define A 1\nchar* s = "A \\" A"; A\n')
    assert pp.text == 'char* s = "A \\" A"; 1\n'


def test_strings_and_characters_end_at_their_first_unescaped_quote() -> None:
    # (the literal patterns are unrolled: runs of plain characters, then escapes) a long
    # string with escapes, a backslash before the closing quote, a character literal with
    # an escaped quote, strings side by side, in text and in a macro's body, and a quote in
    # a directive's comment: the macro is expanded outside them only
    long = "A " * 300
    source = (f'#define A 1\n#define S "{long}\\\\" A "x\\"A"\n'
              f's = "{long}\\"A\\\\"; A; c = \'\\\'\'; A; t = "A"A"A"; /* A */ S\n'
              '#if 0 // "\n#endif\nA\n')
    assert run(source).text == (f's = "{long}\\"A\\\\"; 1; c = \'\\\'\'; 1; t = "A"1"A"; '
                                f'/* A */ "{long}\\\\" 1 "x\\"A"\n1\n')


def test_a_block_comment_in_a_line_ends_at_its_first_star_slash() -> None:
    # stars inside, `/*/`, and a comment between a function-like macro's name and its `(`
    pp = run("#define A 1\n#define F(x) x\nA /*/ A ** A */ A /***/ F /* ** */ (A) /**/A\n")
    assert pp.text == "1 /*/ A ** A */ 1 /***/ 1 /**/1\n"


def test_expansion_does_not_glue_tokens_together() -> None:
    pp = run("#define NEG -1\n#define E\nint x = -NEG; int E y; z = -E-1;\n")
    assert pp.text == "int x = - -1; int  y; z = - -1;\n"


def test_define_errors() -> None:
    assert error("#define\n").message == "no macro name given in #define directive"
    assert error("#define 3x\n").message == "macro names must be identifiers"
    assert "##" in error("#define A ## b\n").message
    diag = error("#define F(x) #y\n")
    assert diag.message == "'#' is not followed by a macro parameter"
    assert at(diag) == ("main.hlsl", 1, 14)
    assert "parameter" in error("#define F(x, x) x\n").message
    assert error("#define F(x y) x\n").message == "invalid macro parameter list"
    assert error("#define defined 1\n").message == "'defined' cannot be used as a macro name"


def test_an_object_macro_used_again_is_spelled_as_its_definitions_are_now() -> None:
    # Expansions are reused while the definitions stay the same; each of these must not be.
    pp = run("#define B C\n#define C 1\nB B\n#undef C\n#define C 2\nB\n"
             "#define L __LINE__\nL\nL\n"
             "#define F(x) x+1\n#define G F\nG(2) G\nG(3)\n")
    assert pp.text == "1 1\n2\n8\n9\n2+1 F\n3+1\n"
    assert where(pp, "1", 1) == ("main.hlsl", 3, 3)


# --- conditionals ----------------------------------------------------------------------------


@pytest.mark.parametrize(("expr", "value"), [
    ("1 + 2 * 3 == 7", True), ("(1 + 2) * 3 == 9", True), ("10 / 3 == 3 && 10 % 3 == 1", True),
    ("-7 / 2 == -3 && -7 % 2 == -1", True), ("1 << 4 == 16 && 256 >> 4 == 16", True),
    ("(5 & 3) == 1 && (5 | 3) == 7 && (5 ^ 3) == 6", True), ("~0 == -1", True),
    ("!0 && !!5", True), ("+3 == 3 && -(-3) == 3", True), ("1 < 2 && 2 <= 2 && 3 > 2", True),
    ("3 >= 4", False), ("1 != 1", False), ("0 || 0", False), ("1 ? 2 : 0", True),
    ("0 ? 1 : 0", False), ("0 ? 1 : 1 ? 0 : 1", False), ("0x10 == 16 && 010 == 8", True),
    ("0XfFu == 255 && 10UL == 10 && 7ll == 7", True), ("-1 < 0u", False), ("-1 < 0", True),
    ("0xFFFFFFFFFFFFFFFF == -1", True), ("18446744073709551615u / 2 > 0", True),
    ("'A' == 65 && '\\n' == 10", True), ("UNDEFINED_NAME == 0", True), ("defined(ONE)", True),
    ("defined ONE && !defined TWO", True), ("ONE + ONE == 2", True), ("0 && 1 / 0", False),
    ("1 || 1 / 0", True), ("1 ? 1 : 1 / 0", True), ("(2 || 0) == 1", True),
    ("1 << 70 == 0", True), ("9223372036854775807 + 1 < 0", True),
])
def test_if_expressions(expr: str, value: bool) -> None:
    pp = run(f"#define ONE 1\n#if {expr}\nyes\n#else\nno\n#endif\n")
    assert pp.text == ("yes\n" if value else "no\n")


def test_ifdef_ifndef_elif_else_chain() -> None:
    src = ("#define B 2\n"
           "#ifdef A\na\n#elif B == 1\nb1\n#elif B == 2\nb2\n#elif 1/0\nnever\n#else\nc\n#endif\n"
           "#ifndef A\nna\n#endif\n#if 0\n#elif 0\n#else\nelse\n#endif\n")
    pp = run(src)
    assert pp.text == "b2\nna\nelse\n"
    assert where(pp, "b2") == ("main.hlsl", 7, 1)
    assert where(pp, "else") == ("main.hlsl", 19, 1)


def test_skipped_blocks_track_nesting_and_ignore_unknown_directives() -> None:
    src = ("#if 0\n#foo bar\n#if 1\n#error no\n#else\n#endif\n#include <missing>\n/* #endif */\n"
           "#endif\nkept\n")
    assert run(src).text == "kept\n"


def test_if_expression_errors() -> None:
    diag = error("#if 1 +\n#endif\n")
    assert diag.message == "invalid #if expression"
    diag = error("#define Z 0\n#if 2 / Z\n#endif\n")
    assert diag.message == "division by zero in #if"
    assert at(diag) == ("main.hlsl", 2, 7)
    assert error("#if 1.5\n#endif\n").message == "invalid #if expression"
    assert error("#if\n#endif\n").message == "invalid #if expression"
    assert error("#if defined(\n#endif\n").message == "invalid #if expression"
    assert error("#if 1 2\n#endif\n").message == "invalid #if expression"
    assert error("#if (1\n#endif\n").message == "invalid #if expression"
    assert error("#if 1 % 0\n#endif\n").message == "division by zero in #if"


def test_conditional_structure_errors() -> None:
    diag = error("#if 1\n#else\n#else\n#endif\n")
    assert diag.message == "#else after #else" and at(diag) == ("main.hlsl", 3, 1)
    diag = error("#if 1\n#else\n  #elif 1\n#endif\n")
    assert diag.message == "#elif after #else" and at(diag) == ("main.hlsl", 3, 3)
    assert error("#endif\n").message == "#endif without #if"
    assert error("#else\n").message == "#else without #if"
    assert error("#elif 1\n").message == "#elif without #if"
    diag = error("int a;\n#if 1\n#ifdef X\n#endif\n  #if 0\nb\n")
    assert diag.message == "unterminated #if" and at(diag) == ("main.hlsl", 5, 3)


def test_deeply_nested_if() -> None:
    depth = 1000
    src = "".join(f"#if {k} >= 0\n" for k in range(depth)) + "deep\n" + "#endif\n" * depth
    pp = run(src)
    assert pp.text == "deep\n"
    assert where(pp, "deep") == ("main.hlsl", depth + 1, 1)
    src = "#if 0\n" * depth + "x\n" + "#endif\n" * depth + "y\n"
    assert run(src).text == "y\n"


# --- other directives ------------------------------------------------------------------------


def test_error_and_warning() -> None:
    diag = error("int a;\n  #error stop  right here\n")
    assert diag.message == "stop right here"
    assert at(diag) == ("main.hlsl", 2, 3)
    pp = run("#warning  be careful\nint a;\n")
    assert pp.text == "int a;\n"
    assert [d.message for d in pp.diagnostics] == ["be careful"]
    assert pp.diagnostics[0].severity is Severity.WARNING
    assert at(pp.diagnostics[0]) == ("main.hlsl", 1, 1)


def test_pragma_is_kept_verbatim_and_null_directive_ignored() -> None:
    pp = run("#\n  #pragma pack_matrix(row_major)\n#define A 1\n#pragma A\nA\n")
    assert pp.text == "  #pragma pack_matrix(row_major)\n#pragma A\n1\n"
    assert where(pp, "pack_matrix") == ("main.hlsl", 2, 11)
    assert where(pp, "#pragma A") == ("main.hlsl", 4, 1)


def test_unknown_directive_is_an_error_at_the_hash() -> None:
    diag = error("int a;\n   # foo bar\n")
    assert diag.message == "unknown preprocessor directive '#foo'"
    assert at(diag) == ("main.hlsl", 2, 4)


def test_line_directive_renames_and_renumbers() -> None:
    pp = run("a\n#line 100 \"gen.hlsl\"\nb\nc\n#line 7\nd __LINE__ __FILE__\n")
    assert pp.text == 'a\nb\nc\nd 7 "gen.hlsl"\n'
    assert where(pp, "a") == ("main.hlsl", 1, 1)
    assert where(pp, "b") == ("gen.hlsl", 100, 1)
    assert where(pp, "c") == ("gen.hlsl", 101, 1)
    loc = resolve(pp, "d")
    assert (loc.path, loc.reported_line, loc.line, loc.column) == ("gen.hlsl", 7, 6, 1)
    assert loc.file.path == "main.hlsl"


def test_errors_after_line_use_the_presumed_location() -> None:
    diag = error('#line 50 "orig.hlsl"\nint a;\n  #error boom\n')
    assert diag.location is not None
    assert diag.location.presumed == ("orig.hlsl", 51)
    assert (diag.location.line, diag.location.column) == (3, 3)
    assert str(diag.location) == "orig.hlsl:51:3"
    diag = error("#line 10\n#define F(a) a\nF(1, 2)\n")
    assert at(diag) == ("main.hlsl", 11, 1)
    assert error("#line x\n").message.startswith("#line")


# --- includes --------------------------------------------------------------------------------


def test_nested_includes_map_into_the_included_files(tmp_path: Path) -> None:
    write(tmp_path, "inc/common.hlsl", "#define SCALE 2.0\n\tfloat common_fn();\n"
                                        '#include "deeper/leaf.hlsl"\n')
    write(tmp_path, "inc/deeper/leaf.hlsl", "// leaf\nint leaf = SCALE;\n")
    main = write(tmp_path, "main.hlsl", '#include <common.hlsl>\nfloat x = SCALE;\n')
    pp = preprocess(SourceFile.read(main), [tmp_path / "inc"])
    assert pp.text == "\tfloat common_fn();\n// leaf\nint leaf = 2.0;\nfloat x = 2.0;\n"
    common = str(tmp_path / "inc" / "common.hlsl")
    leaf = str(tmp_path / "inc" / "deeper" / "leaf.hlsl")
    assert where(pp, "float common_fn") == (common, 2, 2)
    assert where(pp, "int leaf") == (leaf, 2, 1)
    loc = resolve(pp, "2.0;")
    assert (loc.path, loc.line, loc.column) == (leaf, 2, 12)
    assert loc.macro is not None and loc.macro.definition is not None
    assert loc.macro.definition.path == common
    assert where(pp, "float x") == (str(main), 2, 1)
    assert pp.files == [os.path.realpath(p) for p in (main, common, leaf)]
    assert [f.path for f in pp.source_map.files] == [str(main), common, leaf]


def test_quoted_include_prefers_the_including_folder(tmp_path: Path) -> None:
    write(tmp_path, "a.hlsl", "local\n")
    write(tmp_path, "inc/a.hlsl", "from_dir\n")
    write(tmp_path, "inc/b.hlsl", "b\n")
    main = write(tmp_path, "main.hlsl", '#include "a.hlsl"\n#include <a.hlsl>\n#include "b.hlsl"\n')
    pp = preprocess(SourceFile.read(main), [str(tmp_path / "inc")])
    assert pp.text == "local\nfrom_dir\nb\n"


def test_include_name_from_a_macro(tmp_path: Path) -> None:
    write(tmp_path, "cfg.hlsl", "cfg\n")
    main = write(tmp_path, "main.hlsl", '#define HEADER "cfg.hlsl"\n#include HEADER\n')
    assert preprocess(SourceFile.read(main)).text == "cfg\n"


def test_include_not_found(tmp_path: Path) -> None:
    main = write(tmp_path, "main.hlsl", 'int a;\n  #include "missing.hlsl"\n')
    with pytest.raises(CompileError) as info:
        preprocess(SourceFile.read(main), [tmp_path / "inc"])
    diag = info.value.diagnostics[0]
    assert diag.message == "cannot find include file 'missing.hlsl'"
    assert at(diag) == (str(main), 2, 3)
    assert str(tmp_path / "inc") in diag.notes[0].message


def test_include_outside_the_include_dirs(tmp_path: Path) -> None:
    write(tmp_path, "secret.hlsl", "secret\n")
    main = write(tmp_path, "src/main.hlsl", '\n#include "../secret.hlsl"\n')
    with pytest.raises(CompileError) as info:
        preprocess(SourceFile.read(main))
    diag = info.value.diagnostics[0]
    assert diag.message == "include '../secret.hlsl' resolves outside the include directories"
    assert at(diag) == (str(main), 2, 1)
    assert os.path.realpath(tmp_path / "src") in diag.notes[0].message
    # An include dir makes the same file reachable: `..` is judged after resolution.
    pp = preprocess(SourceFile.read(main), [tmp_path])
    assert pp.text == "\nsecret\n"


def test_include_through_a_symlink_pointing_outside(tmp_path: Path) -> None:
    write(tmp_path, "outside/x.hlsl", "x\n")
    (tmp_path / "src").mkdir()
    try:
        os.symlink(tmp_path / "outside" / "x.hlsl", tmp_path / "src" / "link.hlsl")
    except OSError:
        pytest.skip("no symlinks here")
    main = write(tmp_path, "src/main.hlsl", '#include "link.hlsl"\n')
    with pytest.raises(CompileError) as info:
        preprocess(SourceFile.read(main))
    assert "resolves outside" in info.value.diagnostics[0].message


def test_include_cycle(tmp_path: Path) -> None:
    write(tmp_path, "a.hlsl", '#include "b.hlsl"\n')
    write(tmp_path, "b.hlsl", 'int b;\n#include "a.hlsl"\n')
    main = write(tmp_path, "main.hlsl", '#include "a.hlsl"\n')
    with pytest.raises(CompileError) as info:
        preprocess(SourceFile.read(main))
    diag = info.value.diagnostics[0]
    assert diag.message == "include cycle: a.hlsl -> b.hlsl -> a.hlsl"
    assert at(diag) == (str(tmp_path / "b.hlsl"), 2, 1)


def test_include_guard_and_pragma_once_break_cycles_and_repeats(tmp_path: Path) -> None:
    write(tmp_path, "guarded.hlsl", "// header\n#ifndef GUARDED_H\n#define GUARDED_H\nint g;\n"
                                     '#include "once.hlsl"\n#endif // GUARDED_H\n')
    write(tmp_path, "once.hlsl", '#pragma once\nint o;\n#include "guarded.hlsl"\n'
                                  '#include "once.hlsl"\n')
    main = write(tmp_path, "main.hlsl", '#include "guarded.hlsl"\n#include "once.hlsl"\n'
                                         '#include "guarded.hlsl"\nint m;\n')
    pp = preprocess(SourceFile.read(main))
    assert pp.text == "// header\nint g;\nint o;\nint m;\n"
    assert len(pp.files) == len(set(pp.files)) == 3
    assert where(pp, "int o") == (str(tmp_path / "once.hlsl"), 2, 1)


def test_include_guard_with_else_branch_is_not_a_guard(tmp_path: Path) -> None:
    write(tmp_path, "a.hlsl", '#ifndef A_H\n#define A_H\n#include "a.hlsl"\n#else\nx\n#endif\n')
    main = write(tmp_path, "main.hlsl", '#include "a.hlsl"\n')
    with pytest.raises(CompileError) as info:
        preprocess(SourceFile.read(main))
    assert info.value.diagnostics[0].message.startswith("include cycle")


# --- robustness and speed --------------------------------------------------------------------


def test_large_file_is_fast() -> None:
    line = "    float4 color = tex.Sample(samp, input.uv) * 0.5f; // shade it\n"
    src = "#define UNUSED 1\n" + line * (5_000_000 // len(line))
    start = time.perf_counter()
    pp = run(src)
    elapsed = time.perf_counter() - start
    assert len(pp.text) == len(src) - len("#define UNUSED 1\n")
    assert where(pp, "tex", 1000) == ("main.hlsl", 1002, 20)
    assert elapsed < 2.0


@pytest.mark.parametrize("seed", range(4))
def test_random_input_raises_only_compile_errors(seed: int) -> None:
    rng = random.Random(seed)
    pieces = ["#define F(a, ...) a ## __VA_ARGS__ #a\n", "#if ", "#else\n", "#endif\n", "F(",
              ")", ",", "/*", "*/", "//", '"', "'", "\\\n", "\n", "\r", "#", "##", "defined",
              "__LINE__", "#include", "#line", " 1", "x", "\x00", "\ufeff", "(", "\t", "0x"]
    for _ in range(150):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 40)))
        if rng.random() < 0.3:
            text = bytes(rng.randrange(256) for _ in range(60)).decode("latin-1")
        try:
            pp = run(text)
        except CompileError as exc:
            assert exc.diagnostics
            continue
        for offset in range(0, len(pp.text), 7):
            pp.source_map.resolve(offset)


def test_command_line_define_forms_and_redefinition_note() -> None:
    pp = run("A B C\n#define A 2\n", defines={"A": "1", "B=3": "", "C": ""})
    assert pp.text == "1 3 \n"
    assert [d.message for d in pp.diagnostics] == ["'A' macro redefined"]
    assert pp.diagnostics[0].notes[0].location is None
    with pytest.raises(CompileError) as info:
        run("", defines={"1A": "1"})
    assert info.value.diagnostics[0].location is None


def test_line_directive_is_per_file_and_file_builtin_in_includes(tmp_path: Path) -> None:
    write(tmp_path, "inc.hlsl", '#line 40 "virt.hlsl"\nint i = __LINE__; string f = __FILE__;\n')
    main = write(tmp_path, "main.hlsl",
                 '#include "inc.hlsl"\nstring g = __FILE__; int l = __LINE__;\n')
    pp = preprocess(SourceFile.read(main))
    assert pp.text == ('int i = 40; string f = "virt.hlsl";\n'
                       f'string g = "{main}"; int l = 2;\n')
    assert where(pp, "int i") == ("virt.hlsl", 40, 1)
    assert where(pp, "string g") == (str(main), 2, 1)
    segment = pp.source_map.segments[0]
    assert (segment.line, segment.presumed) == (2, ("virt.hlsl", 40))


def test_pragma_after_line_directive_maps_with_presumed_location() -> None:
    pp = run('#line 9 "p.hlsl"\n#pragma warning(disable: 1)\n')
    assert pp.text == "#pragma warning(disable: 1)\n"
    assert where(pp, "warning") == ("p.hlsl", 9, 9)


def test_the_first_macro_name_of_a_stretch_is_found_whole_by_either_search() -> None:
    # A few names are found by str.find each, their next places kept as the search moves
    # on; more by one regex: both give the first place where one stands as a whole
    # identifier (not inside a longer one), within the bounds.
    rng = random.Random(3)
    pool = ["A", "AB", "B_1", "xA", "A2", "LONG_NAME", "N", "é"]
    for size in (1, 2, _FOUND_ONE_BY_ONE, _FOUND_ONE_BY_ONE + 1, len(pool)):
        for names in itertools.islice(itertools.combinations(pool, size), 12):
            alternatives = "|".join(map(re.escape, sorted(names, key=len)[::-1]))
            wanted = re.compile(rf"(?<![A-Za-z0-9_])(?:{alternatives})(?![A-Za-z0-9_])")
            for _ in range(20):
                text = "".join(rng.choice(pool + [" ", "+", "(", "1", "_", "\n"])
                               for _ in range(rng.randint(0, 60)))
                end = rng.randint(0, len(text))
                following = _NextNames()
                for pos in sorted(rng.randint(0, end) for _ in range(6)):  # moving on
                    found = wanted.search(text, pos, end)
                    expected = found.start() if found else -1
                    assert _first_name(frozenset(names), text, pos, end) == expected
                    assert following.first(names, names, text, pos, end) == expected


def test_a_reused_result_is_the_same_while_the_file_system_answers_the_same(tmp_path) -> None:
    # `reuse`: the same file, folders and defines give the earlier result again, unless a
    # file it read changed, a file it looked for appeared, or the defines differ.
    first, second = tmp_path / "first", tmp_path / "second"
    first.mkdir()
    second.mkdir()
    (second / "common.h").write_text("#define VALUE 2\n")
    main = SourceFile(str(tmp_path / "main.hlsl"),
                      '#include "common.h"\nfloat f() { return VALUE + EXTRA; }\n')

    def text(**defines: str) -> str:
        done = preprocess(main, [first, second], defines, reuse=True)
        assert done.text == preprocess(main, [first, second], defines).text  # as a fresh run
        return done.text.splitlines()[-1]

    assert text() == "float f() { return 2 + EXTRA; }"
    reused = preprocess(main, [first, second], reuse=True)
    assert reused.text is preprocess(main, [first, second], reuse=True).text
    reused.files.append("changed")  # a caller's lists are its own
    assert "changed" not in preprocess(main, [first, second], reuse=True).files
    assert text(EXTRA="7") == "float f() { return 2 + 7; }"
    (second / "common.h").write_text("#define VALUE 3\n")
    assert text() == "float f() { return 3 + EXTRA; }"
    (first / "common.h").write_text("#define VALUE 4\n")  # now found first
    assert text() == "float f() { return 4 + EXTRA; }"
    assert text(EXTRA="7") == "float f() { return 4 + 7; }"


def test_a_text_included_twice_expands_its_macros_both_times(tmp_path: Path) -> None:
    # the few-macros search keeps where each name comes next in a stretch; the second
    # visit of the same text (or another file with the same text) starts before that
    write(tmp_path, "tap.h", "acc += W;\nacc *= 2.0;\n")
    write(tmp_path, "twin.h", "acc += W;\nacc *= 2.0;\n")
    main = write(tmp_path, "main.hlsl", "#define W W_HI\nfloat acc = 0;\n#include \"tap.h\"\n"
                 "#include \"tap.h\"\n#if 0\n#endif\n#include \"twin.h\"\n")
    text = preprocess(SourceFile.read(main), [tmp_path]).text
    assert text.count("acc += W_HI;") == 3 and "acc += W;" not in text


def test_a_one_letter_macro_inside_many_longer_names_is_found_whole() -> None:
    line = "float4 cN = ShadowMap.SampleCmpLevelZero(ShadowSampler, uv, SceneDepth) * Sx;\n"
    text = "#define S 0.5\n" + line * 50 + "float y = S;\n" + line
    out = run(text).text
    assert out.count("float y = 0.5;") == 1 and out.count("ShadowSampler") == 51
