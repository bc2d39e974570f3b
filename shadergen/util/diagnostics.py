"""One diagnostic type for every stage, rendered clang-style or as JSON.

Stages raise `CompileError` (carrying one or more diagnostics) for input they
cannot go on with; the CLI renders them and maps them to exit code 1.  Any
other exception escaping a stage is a shadergen bug (exit 3).
"""

from __future__ import annotations

import enum
import json
from collections.abc import Iterable
from dataclasses import dataclass, field

from shadergen.util.source import Location, Span


class Severity(enum.Enum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(slots=True)
class Note:
    message: str
    location: Location | None = None


@dataclass(slots=True)
class Diagnostic:
    severity: Severity
    message: str
    location: Location | None = None
    notes: list[Note] = field(default_factory=list)

    @classmethod
    def error(cls, message: str, where: Location | Span | None = None,
              notes: Iterable[Note] = ()) -> Diagnostic:
        return cls(Severity.ERROR, message, _locate(where), list(notes))

    @classmethod
    def warning(cls, message: str, where: Location | Span | None = None,
                notes: Iterable[Note] = ()) -> Diagnostic:
        return cls(Severity.WARNING, message, _locate(where), list(notes))

    def all_notes(self) -> list[Note]:
        """Explicit notes, plus 'expanded from macro' when the location came from one."""
        notes = list(self.notes)
        if self.location is not None and self.location.macro is not None:
            site = self.location.macro
            notes.append(Note(f"expanded from macro '{site.name}'", site.definition))
        return notes


def _locate(where: Location | Span | None) -> Location | None:
    if isinstance(where, Span):
        return where.begin
    return where


class CompileError(Exception):
    """Input the stage cannot accept; carries the diagnostics that say why."""

    def __init__(self, diagnostics: Diagnostic | list[Diagnostic]) -> None:
        if isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = diagnostics
        super().__init__(diagnostics[0].message if diagnostics else "error")


def _expand_tabs(text: str, column: int) -> tuple[str, int]:
    """Expand tabs to 4-column stops; return the new text and the caret's 0-based column."""
    out: list[str] = []
    caret = None
    for index, char in enumerate(text):
        if index == column - 1:
            caret = len("".join(out))
        if char == "\t":
            out.append(" " * (4 - len("".join(out)) % 4))
        elif char < " " or char == "\x7f":
            out.append(" ")
        else:
            out.append(char)
    line = "".join(out)
    if caret is None:
        caret = len(line) if column - 1 >= len(text) else 0
    return line, caret


def _render_one(severity: str, message: str, location: Location | None) -> list[str]:
    if location is None:
        return [f"shadergen: {severity}: {message}"]
    lines = [f"{location}: {severity}: {message}"]
    source = location.file.line_text(location.line)
    if source or location.column == 1:
        shown, caret = _expand_tabs(source, location.column)
        lines.append(shown)
        lines.append(" " * caret + "^")
    return lines


def render_text(diagnostics: Iterable[Diagnostic]) -> str:
    """clang style: `path:line:col: error: message`, the source line, a caret."""
    lines: list[str] = []
    for diag in diagnostics:
        lines += _render_one(diag.severity.value, diag.message, diag.location)
        for note in diag.all_notes():
            lines += _render_one("note", note.message, note.location)
    return "\n".join(lines) + ("\n" if lines else "")


def _location_json(location: Location | None) -> dict | None:
    if location is None:
        return None
    return {"file": location.path, "line": location.reported_line, "column": location.column}


def render_json(diagnostics: Iterable[Diagnostic]) -> str:
    """A JSON array with one object per diagnostic, notes nested."""
    items = [
        {
            "severity": diag.severity.value,
            "message": diag.message,
            "location": _location_json(diag.location),
            "notes": [{"message": note.message, "location": _location_json(note.location)}
                      for note in diag.all_notes()],
        }
        for diag in diagnostics
    ]
    return json.dumps(items, indent=2) + "\n"
