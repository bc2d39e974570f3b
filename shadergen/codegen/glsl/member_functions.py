"""HLSL member functions as GLSL functions (GLSL structs have none).

A member function `float S::f(float a)` becomes `float S_f(inout S this_, float a)`,
printed after the struct: its body reads the fields as `this_.<field>` (HLSL's `this`
is `this_`), a call of a sibling passes `this_` on, and `obj.f(a)` is `S_f(obj, a)`.
`this_` is `inout`, since a member function may change the object (GLSL copies it in
and back; nothing else can alias a local), so the object must be a variable.  A static
member function (`Test::f(a)`) takes no object.  `PlainGlslPrinter` derives from this.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from shadergen.codegen.glsl.printer import GlslError, GlslPrinter
from shadergen.frontend import ast
from shadergen.frontend.c_printer import ASSIGN
from shadergen.semantics.symbols import FunctionSymbol, Symbol

THIS = "this_"


class MemberFunctions(GlslPrinter):
    """Member function declarations, calls, and field reads inside them."""

    owners: dict[int, ast.StructDecl]  # member function (its declaration's id) -> struct

    def register_structs(self, structs: list[ast.StructDecl]) -> None:
        """The structs whose member functions the program may call (before printing)."""
        for struct in structs:
            for method in struct.methods:
                self.owners[id(method)] = struct

    def member_functions(self, struct: ast.StructDecl, depth: int) -> list[str]:
        """Each member function of `struct` as a GLSL function; with several, their
        prototypes first (each may call any other; GLSL declares before use)."""
        functions = [self._as_function(struct, method) for method in struct.methods]
        lines: list[str] = []
        if len(functions) > 1:
            for function in functions:
                lines += self.function(dataclasses.replace(function, body=None), depth)
        for method, function in zip(struct.methods, functions, strict=True):
            if lines:
                lines.append("")
            lines += self.commented(method, depth, self.function, function, depth)
        return lines

    def commented(self, node: ast.Node, depth: int, produce: Callable[..., list[str]],
                  *args: Any) -> list[str]:
        return produce(*args)  # the source's comments: PlainGlslPrinter keeps them

    def _as_function(self, struct: ast.StructDecl, method: ast.FunctionDecl
                     ) -> ast.FunctionDecl:
        params = method.params
        if not _static(method):
            this = ast.Param(["inout"], ast.TypeSpec(struct.name), THIS, span=method.span)
            params = [this, *params]
        function = dataclasses.replace(method, name=f"{struct.name}_{method.name}",
                                       params=params, modifiers=[])
        self.owners[id(function)] = struct
        return function

    def member_expr(self, node: ast.Expr) -> str | None:
        """A field or `this` read inside a member function, or a member function call;
        None for anything else.  Without member functions (`owners`, registered before
        printing) there are none of these: fields and `this` are only names in their bodies."""
        kind = type(node)
        if not self.owners or (kind is not ast.Identifier and kind is not ast.Call
                               and kind is not ast.MethodCall):
            return None
        symbol = self._model.symbols.get(id(node)) if self._model is not None else None
        if isinstance(node, ast.Identifier) and isinstance(symbol, Symbol):
            if symbol.kind == "field":
                return f"{THIS}.{self.name(node.name)}"
            if symbol.kind == "this":
                return THIS
            return None
        if not isinstance(node, ast.Call | ast.MethodCall) or not isinstance(
                symbol, FunctionSymbol) or id(symbol.decl) not in self.owners:
            return None
        struct = self.owners[id(symbol.decl)]
        name = f"{struct.name}_{symbol.decl.name}"
        args = self._user_args(symbol.decl, node.args)
        if _static(symbol.decl):
            return f"{name}({args})"
        if isinstance(node, ast.Call):  # a sibling, called on the same object
            return f"{name}({', '.join(a for a in (THIS, args) if a)})"
        self._assignable(node.object)
        this = self.expr(node.object, ASSIGN)
        return f"{name}({', '.join(a for a in (this, args) if a)})"

    def _assignable(self, node: ast.Expr) -> None:
        """The object of a member function call is passed `inout`: a variable."""
        root = node
        while isinstance(root, ast.Member | ast.Index):
            root = root.object
        symbol = self._model.symbols.get(id(root)) if isinstance(
            root, ast.Identifier) and self._model is not None else None
        if not isinstance(symbol, Symbol) or symbol.readonly_reason in ("uniform", "const") \
                or self._member(root) is not None:
            raise GlslError("a member function called on something that is not a variable",
                            node)


def _static(method: ast.FunctionDecl) -> bool:
    return "static" in method.modifiers
