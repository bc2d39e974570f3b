"""The HLSL printer with `#line` directives, so compiler errors point into the user's files.

Each printed declaration and statement is preceded by a marker naming the
source line it came from; `resolve_markers` turns the markers into the fewest
`#line` directives that keep every printed line attributed correctly.  Code that
shadergen writes itself (templates) is attributed back to the generated file by
`GENERATED_MARKER` lines, which the emitter resolves once the whole file exists
and its line numbers are known.
"""

from __future__ import annotations

from shadergen.frontend import ast
from shadergen.frontend.printer import HlslPrinter

_MARK = "\x00line\x00"
GENERATED_MARKER = "\x00generated\x00"


def line_directive(line: int, path: str) -> str:
    quoted = path.replace("\\", "/").replace('"', '\\"')
    return f'#line {line} "{quoted}"'


class LineMappedPrinter(HlslPrinter):
    """Marks every declaration and statement with its source file and line."""

    def _mark(self, node: ast.Node, lines: list[str]) -> list[str]:
        where = node.span.begin if node.span is not None else None
        if where is None or not lines:
            return lines
        return [f"{_MARK}{where.reported_line}\x00{where.path}", *lines]

    def decl(self, node: ast.Node, depth: int) -> list[str]:
        return self._mark(node, super().decl(node, depth))

    def stmt(self, node: ast.Stmt, depth: int) -> list[str]:
        return self._mark(node, super().stmt(node, depth))

    def declarations(self, decls: list[ast.Node]) -> str:
        """Top-level declarations, blank-line separated, with their `#line` directives,
        ending with a marker that hands attribution back to the generated file."""
        chunks = ["\n".join(self.decl(d, 0)) for d in decls]
        return resolve_markers("\n\n".join(chunks)) + "\n" + GENERATED_MARKER


def resolve_markers(text: str) -> str:
    """Replace line markers by `#line` directives where the attribution would be wrong."""
    out: list[str] = []
    current: tuple[str, int] | None = None
    for line in text.split("\n"):
        if line.startswith(_MARK):
            number, path = line[len(_MARK):].split("\x00", 1)
            wanted = (path, int(number))
            if current != wanted:
                out.append(line_directive(wanted[1], wanted[0]))
                current = wanted
            continue
        out.append(line)
        if current is not None:
            current = (current[0], current[1] + 1)
    return "\n".join(out)


def resolve_generated(text: str, name: str) -> str:
    """Replace each GENERATED_MARKER by `#line` naming the generated file's own next line."""
    lines = text.split("\n")
    for index, line in enumerate(lines):
        if line == GENERATED_MARKER:
            lines[index] = line_directive(index + 2, name)
    return "\n".join(lines)
