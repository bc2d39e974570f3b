"""Symbols and lexical scopes for semantic analysis."""

from __future__ import annotations

from dataclasses import dataclass, field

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


@dataclass(eq=False)
class Scope:
    parent: Scope | None = None
    names: dict[str, Symbol] = field(default_factory=dict)

    def lookup(self, name: str) -> Symbol | None:
        scope: Scope | None = self
        while scope is not None:
            found = scope.names.get(name)
            if found is not None:
                return found
            scope = scope.parent
        return None

    def visible_names(self) -> set[str]:
        names: set[str] = set()
        scope: Scope | None = self
        while scope is not None:
            names |= scope.names.keys()
            scope = scope.parent
        return names
