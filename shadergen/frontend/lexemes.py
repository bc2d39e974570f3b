"""Regular expressions for the lexemes several front-end scanners skip over (the
preprocessor, the reach pass, the comment scan), written once.

A string is unrolled (a run of plain characters, then each escape and the run after it):
an alternation of one character or an escape, repeated, grows the regex engine's
backtracking stack by one entry per character (by reallocation and copying), and a long
string (a root signature's) cost ~20x as much.
"""

from __future__ import annotations

STRING = r'"[^"\\\n]*(?:\\.[^"\\\n]*)*"'
CHARACTER = r"'[^'\\\n]*(?:\\.[^'\\\n]*)*'"
