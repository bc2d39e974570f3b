"""Regular expressions for the lexemes several front-end scanners skip over (the
preprocessor, the reach pass, the comment scan), and their rule for line ends, written
once.

A string is unrolled (a run of plain characters, then each escape and the run after it):
an alternation of one character or an escape, repeated, grows the regex engine's
backtracking stack by one entry per character (by reallocation and copying), and a long
string (a root signature's) cost ~20x as much.
"""

from __future__ import annotations

STRING = r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"'
CHARACTER = r"'[^'\\\n]*(?:\\.[^'\\\n]*)*'"


def lf_lines(text: str) -> str:
    """`text` with CRLF and a lone CR as LF: all three end a line (as in fxc and glslang)."""
    if "\r" in text:
        return text.replace("\r\n", "\n").replace("\r", "\n")
    return text
