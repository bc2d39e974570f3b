"""Symbols and lexical scopes for semantic analysis."""

from __future__ import annotations

from dataclasses import dataclass

from shadergen.frontend import ast
from shadergen.semantics.types import Type


@dataclass(eq=False)
class Symbol:
    """A declared name: what it is, its type, and whether it may be written."""

    name: str
    kind: str  # global, uniform, param, local, function, field, this
    type: Type
    node: ast.Node | None = None
    const: bool = False
    readonly_reason: str | None = None  # why assignment is refused ("uniform", "input", ...)


@dataclass(eq=False)
class FunctionSymbol:
    name: str
    decl: ast.FunctionDecl
    params: list[Type]
    result: Type
    out_params: frozenset[int] = frozenset()
    defaults: int = 0  # how many trailing parameters have default values

    def signature(self) -> str:
        return f"{self.result} {self.name}({', '.join(str(p) for p in self.params)})"


class Scopes:
    """The names visible where the checker is, as one dict holding each name's innermost
    declaration: an identifier is one lookup, not a walk up a chain of scopes.  Entering
    a scope starts an empty record of what it declares; leaving it puts back what those
    declarations hid.  The outermost scope's declarations are `visible` itself."""

    def __init__(self, visible: dict[str, Symbol] | None = None) -> None:
        self.visible: dict[str, Symbol] = {} if visible is None else visible
        self.innermost: dict[str, Symbol] = self.visible  # declared in the innermost scope
        self._hidden: dict[str, Symbol | None] = {}  # what those hide (None: nothing)
        self._outer: list[tuple[dict[str, Symbol], dict[str, Symbol | None]]] = []

    def enter(self) -> None:
        self._outer.append((self.innermost, self._hidden))
        self.innermost, self._hidden = {}, {}

    def leave(self) -> dict[str, Symbol]:
        """Back to the enclosing scope; returns what the one left declared."""
        visible = self.visible
        for name, hidden in self._hidden.items():
            if hidden is None:
                del visible[name]
            else:
                visible[name] = hidden
        left = self.innermost
        self.innermost, self._hidden = self._outer.pop()
        return left

    def outermost(self) -> dict[str, Symbol]:
        """A copy of what the outermost scope declares (every inner scope's declarations
        undone, innermost first): what a function declared inside a function sees."""
        found = dict(self.visible)
        for hidden in [self._hidden, *(hidden for _, hidden in reversed(self._outer))]:
            for name, was in hidden.items():
                if was is None:
                    del found[name]
                else:
                    found[name] = was
        return found

    def declare(self, symbol: Symbol) -> Symbol | None:
        """Adds `symbol` to the innermost scope; returns what that scope already declared
        under its name (a redefinition), or None."""
        name = symbol.name
        previous = self.innermost.get(name)
        if previous is None and self.innermost is not self.visible:
            self._hidden[name] = self.visible.get(name)
        self.innermost[name] = symbol
        self.visible[name] = symbol
        return previous
