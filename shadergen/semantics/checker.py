"""Semantic analysis: a symbol for every name, a type for every expression.

`analyze(unit)` walks the tree once, in declaration order (HLSL declares
before use), and returns a `SemanticModel`: the type of each expression and
the symbol of each name, keyed by node identity, plus diagnostics.  Implicit
conversions (splat, truncation, int <-> float, vector <-> matrix) are made
explicit as `ast.Convert` nodes so that later stages never guess.
"""

from __future__ import annotations

import contextlib
import difflib
import functools
import re
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from shadergen.frontend import ast
from shadergen.frontend.literals import int_value
from shadergen.frontend.type_names import SURFACE_TYPE_NAMES
from shadergen.semantics import types as T
from shadergen.semantics.intrinsics import Overload, is_intrinsic, resolve_intrinsic, resolve_method
from shadergen.semantics.registers import register_problem
from shadergen.semantics.surface import (
    ENTRY_POINTS,
    INPUT_STRUCTS,
    SurfaceStructs,
    unknown_field_message,
)
from shadergen.semantics.symbols import FunctionSymbol, Scopes, Symbol
from shadergen.util.diagnostics import Diagnostic, Note

_XYZW, _RGBA = frozenset("xyzw"), frozenset("rgba")  # a swizzle uses one of the two
_MATRIX_ZERO = re.compile(r"_m([0-3])([0-3])")
_MATRIX_ONE = re.compile(r"_([1-4])([1-4])")


# Words no HLSL compiler takes as a name (statements, storage classes, literals).  HLSL's
# contextual words (`point`, `line`, `sample`, `linear`, `precise`, ...) may be names.
_KEYWORDS = frozenset({
    "break", "case", "cbuffer", "const", "continue", "default", "discard", "do", "else",
    "extern", "false", "for", "groupshared", "if", "in", "inout", "out", "return", "static",
    "struct", "switch", "tbuffer", "true", "typedef", "uniform", "void", "volatile", "while",
})


@dataclass
class SemanticModel:
    types: dict[int, T.Type] = field(default_factory=dict)
    symbols: dict[int, Symbol | FunctionSymbol] = field(default_factory=dict)
    structs: dict[str, T.StructType] = field(default_factory=dict)
    functions: dict[str, list[FunctionSymbol]] = field(default_factory=dict)
    overloads: dict[int, Overload] = field(default_factory=dict)  # intrinsic/method calls
    diagnostics: list[Diagnostic] = field(default_factory=list)
    # per declaration (a top-level one, or a member of a block), by identity: the global
    # variables it reads (their Declarator nodes), the functions it calls (Call nodes) and
    # the type names it spells (TypeSpec nodes; the numeric ones only where nothing checks
    # them), duplicates and all, in no useful order, so that selection finds what a
    # declaration uses without walking its tree again
    uses: dict[int, list[ast.Node]] = field(default_factory=dict)

    def type_of(self, expr: ast.Expr) -> T.Type | None:
        return self.types.get(id(expr))

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity.value == "error"]

    def dump(self, unit: ast.TranslationUnit) -> str:
        """`line:col  expression  : type` for every typed expression, for golden files."""
        from shadergen.frontend.printer import print_hlsl

        lines = []
        for node in ast.walk(unit):
            if isinstance(node, ast.Expr) and id(node) in self.types:
                text = print_hlsl(node)
                text = text if len(text) <= 60 else text[:57] + "..."
                where = f"{node.span.line}:{node.span.column}" if node.span else "?"
                kind = f"  [{node.kind}]" if isinstance(node, ast.Convert) else ""
                lines.append(f"{where:>8}  {text}  : {self.types[id(node)]}{kind}")
        return "\n".join(lines) + "\n"


BAD = T.ERROR


def analyze(unit: ast.TranslationUnit, predeclared: Iterable[ast.TranslationUnit] = (),
            surface: SurfaceStructs | None = None) -> SemanticModel:
    """Type-check `unit`; `predeclared` units (the engine include) declare names first.

    With `surface`, the six surface structs are known types whose fields come
    from (and whose uses are recorded in) `surface`.
    """
    checker = _Checker(surface)
    for prelude in predeclared:
        checker.declarations(prelude)
    checker.declarations(unit)
    checker.check_recursion()
    return checker.model


class _Checker:
    def __init__(self, surface: SurfaceStructs | None) -> None:
        self.model = SemanticModel()
        self.surface = surface
        self.writing: int | None = None
        self.globals: dict[str, Symbol] = {}  # the names declared outside any function
        self.scopes = Scopes(self.globals)
        self.typedefs: dict[str, T.Type] = {}
        self.function: FunctionSymbol | None = None
        # The call graph, between overloads (not names): `f(float4)` calling `f(float, float)`
        # is no recursion.  Keys are (struct or "", name, parameter types), which a prototype
        # and its definition share.
        self.calls: dict[_CallKey, list[tuple[_CallKey, ast.Node]]] = {}
        self.call_keys: dict[int, _CallKey] = {}  # id(FunctionSymbol) -> its key
        self.methods: dict[str, list[FunctionSymbol]] = {}
        self.owner: T.StructType | None = None  # the struct whose member function is checked
        self.expired: dict[str, Symbol] = {}
        # A for loop's variables used after it (legacy HLSL scope) are declared before the
        # loop instead, in the block that holds it: each expired variable's loop and that
        # block (None when the loop is not a statement of a block), the blocks being checked,
        # and the loops whose declaration moves out (by identity).
        self.loop_of: dict[int, tuple[ast.For, ast.Block | None]] = {}
        self.blocks: list[ast.Block] = []
        self.hoisted: dict[int, ast.For] = {}
        self.loops = 0  # loops around the statement being checked
        self.breakable: list[str] = []  # enclosing loops and switches, innermost last
        self.uses: list[ast.Node] = []  # the declaration being checked's `model.uses`

    # ------------------------------------------------------------ reporting

    def error(self, message: str, node: ast.Node | None, notes: Iterable[Note] = ()) -> None:
        self.model.diagnostics.append(Diagnostic.error(message, node.span if node else None, notes))

    def warning(self, message: str, node: ast.Node | None) -> None:
        self.model.diagnostics.append(Diagnostic.warning(message, node.span if node else None))

    # ------------------------------------------------------------ types

    def resolve_type(self, spec: ast.TypeSpec) -> T.Type:
        name = spec.name
        numeric = T.numeric_type_by_name(name)
        if numeric is not None and not spec.args:
            return numeric  # names no declaration: no use (`model.uses`)
        self.uses.append(spec)
        if spec.args:  # a template argument is a use even where it is not resolved
            self.note_unchecked(spec.args)
        if numeric is not None:
            return numeric
        if name in self.typedefs:
            return self.typedefs[name]
        if name in self.model.structs:
            return self.model.structs[name]
        if self.surface is not None and name in SURFACE_TYPE_NAMES:
            return T.StructType(name)
        if name == "void":
            return T.VOID
        if name == "string":
            return T.STRING
        if name == "vector":
            scalar = self._template_scalar(spec, T.FLOAT)
            size = spec.args[1] if len(spec.args) > 1 and isinstance(spec.args[1], int) else 4
            return T.vector_type(scalar, size)
        if name == "matrix":
            scalar = self._template_scalar(spec, T.FLOAT)
            rows = spec.args[1] if len(spec.args) > 2 else 4
            cols = spec.args[2] if len(spec.args) > 2 else 4
            return T.matrix_type(scalar, int(rows), int(cols))
        if name in T.SAMPLER_KINDS:
            return T.SamplerType(T.SAMPLER_KINDS[name])
        if name == "ConstantBuffer" and spec.args and isinstance(spec.args[0], ast.TypeSpec):
            # SM 5.1 `ConstantBuffer<S> cb;` reads as a uniform S: `cb.field` is S's field.
            return self.resolve_type(spec.args[0])
        if name in T.TEXTURE_KINDS or name in T.BUFFER_KINDS or name in T.STREAM_KINDS:
            element = None
            samples = None
            if spec.args and isinstance(spec.args[0], ast.TypeSpec):
                element = self.resolve_type(spec.args[0])
            if len(spec.args) > 1 and isinstance(spec.args[1], int):
                samples = spec.args[1]
            return T.ResourceType(name, element, samples)
        self.error(f"unknown type '{name}'", spec)
        return BAD

    def _template_scalar(self, spec: ast.TypeSpec, default: T.ScalarType) -> T.ScalarType:
        if spec.args and isinstance(spec.args[0], ast.TypeSpec):
            inner = self.resolve_type(spec.args[0])
            if isinstance(inner, T.ScalarType):
                return inner
        return default

    def declarator_type(self, spec: ast.TypeSpec, declarator: ast.Declarator) -> T.Type:
        """`declared_type` of a declarator, whose annotations and FX sampler state are uses."""
        if declarator.annotations or declarator.sampler_state:
            self.note_unchecked(declarator.annotations)
            self.note_unchecked(declarator.sampler_state)
        if declarator.array_dims:
            found = self.declared_type(spec, declarator.array_dims)
        else:
            found = self.resolve_type(spec)
        if isinstance(found, T.VoidType) or isinstance(found, T.ArrayType) and \
                isinstance(found.element, T.VoidType):
            self.error(f"'{declarator.name}' cannot be of type 'void' (only a function "
                       "returns void)", declarator)
            return BAD
        return found

    def note_unchecked(self, nodes: Iterable[Any] | None) -> None:
        """The type names under what is not checked (attributes, annotations, FX sampler
        states, unresolved template arguments) are uses all the same (`model.uses`)."""
        for node in nodes or ():
            if isinstance(node, ast.Node):
                self.uses += [n for n in ast.walk(node) if n.__class__ is ast.TypeSpec]

    def statement_attributes(self, attributes: list[ast.Attribute]) -> None:
        """A statement's attributes (`[unroll(4)]`, `[branch]`): each argument an expression
        of the enclosing scope, as glslang reads them (`[unroll(steps)]` with no `steps` is
        an error there; the GLSL translation drops the attribute, the HLSL keeps it)."""
        for attribute in attributes:
            for arg in attribute.args or ():
                self.expr(arg)

    def declared_type(self, spec: ast.TypeSpec, dims: list[ast.Expr | None]) -> T.Type:
        result = self.resolve_type(spec)
        for dim in reversed(dims):
            result = T.ArrayType(result, self._constant_int(dim))
        return result

    def _constant_int(self, expr: ast.Expr | None) -> int | None:
        """An array size: None for `[]`; one that is not a positive constant is an error."""
        if expr is None:
            return None
        if self.expr(expr) is BAD:
            return None
        value = self.fold(expr)
        if value is None:
            self.error("array size must be a constant integer expression", expr)
        elif value <= 0:
            self.error(f"array size must be a positive integer, not {value}", expr)
            return None
        return value

    def fold(self, expr: ast.Expr | ast.InitList | None) -> int | None:
        """The value of an integer constant expression (literals, const names, operators)."""
        if isinstance(expr, ast.Convert):
            return self.fold(expr.operand)
        if isinstance(expr, ast.Literal) and expr.kind in ("int", "float"):
            try:
                return int(float(expr.text.rstrip("fFhHlLuU"))) if expr.kind == "float" \
                    else int_value(expr.text)
            except ValueError:
                return None
        if isinstance(expr, ast.Identifier):
            symbol = self.model.symbols.get(id(expr))
            if isinstance(symbol, Symbol) and symbol.const and \
                    isinstance(symbol.node, ast.Declarator):
                return self.fold(symbol.node.init)
            return None
        if isinstance(expr, ast.Unary) and expr.op in ("-", "+", "~"):
            value = self.fold(expr.operand)
            if value is None:
                return None
            return {"-": -value, "+": value, "~": ~value}[expr.op]
        if isinstance(expr, ast.Binary):
            left, right = self.fold(expr.left), self.fold(expr.right)
            if left is None or right is None:
                return None
            return _fold_binary(expr.op, left, right)
        return None

    # ------------------------------------------------------------ declarations

    def declarations(self, unit: ast.TranslationUnit) -> None:
        uses = self.model.uses
        for decl in unit.decls:
            self.uses = uses[id(decl)] = []
            if isinstance(decl, ast.StructDecl):
                self.struct(decl)
            elif isinstance(decl, ast.TypedefDecl):
                for declarator in decl.declarators:
                    self.check_name(declarator.name, declarator)
                    self.typedefs[declarator.name] = self.declarator_type(decl.type, declarator)
                    self.note_unchecked([declarator.init])
            elif isinstance(decl, ast.VarDecl):
                self.global_var(decl, "global")
            elif isinstance(decl, ast.BufferDecl | ast.ShaderConstantBlock |
                            ast.TextureResourceBlock):
                self.note_unchecked(getattr(decl, "attributes", None))
                if isinstance(decl, ast.BufferDecl) and decl.register is not None:
                    self.check_register(decl.register)
                for member in decl.members:
                    self.uses = uses[id(member)] = []
                    self.global_var(member, "uniform")
            elif isinstance(decl, ast.FunctionDecl):
                self.function_decl(decl)

    def struct(self, decl: ast.StructDecl) -> None:
        fields: list[tuple[str, T.Type]] = []
        names: set[str] = set()
        for member in decl.fields:
            if member.attributes:
                self.note_unchecked(member.attributes)
            for declarator in member.declarators:
                self.check_name(declarator.name, declarator)
                if declarator.name in names:
                    self.error(f"duplicate field '{declarator.name}' in struct '{decl.name}'",
                               declarator)
                names.add(declarator.name)
                field_type = self.declarator_type(member.type, declarator)
                fields.append((declarator.name, field_type))
                if declarator.init is not None:
                    declarator.init = self.initializer(declarator.init, field_type)
                    self.warning(f"the default value of struct member '{declarator.name}' is "
                                 "ignored (as glslang ignores it)", declarator)
        self.check_name(decl.name, decl)
        struct_type = T.StructType(decl.name, tuple(fields))
        if decl.name in self.model.structs:  # (a method call would bind to the first one)
            self.error(f"redefinition of struct '{decl.name}'", decl)
        self.model.structs[decl.name] = struct_type
        # every member function is in scope in every other's body (as in C++), so all are
        # declared before any body is checked
        for method in decl.methods:
            self.function_decl(method, owner=struct_type, check_body=False)
        for method in decl.methods:
            self.function_decl(method, owner=struct_type, declare=False)

    def global_var(self, decl: ast.VarDecl, kind: str) -> None:
        static = "static" in decl.modifiers or "groupshared" in decl.modifiers
        if decl.attributes:
            self.note_unchecked(decl.attributes)
        for declarator in decl.declarators:
            for qualifier in declarator.qualifiers:
                if isinstance(qualifier, ast.Register):
                    self.check_register(qualifier)
            var_type = _sized_by_init(self.declarator_type(decl.type, declarator),
                                      declarator.init)
            self.check_sized(var_type, declarator)
            const = "const" in decl.modifiers
            reason = None
            if const:
                reason = "const"
            elif not static:
                reason = "uniform"
            symbol = Symbol(declarator.name, kind if not static else "global", var_type,
                            declarator, const, reason)
            if declarator.init is not None:
                declarator.init = self.initializer(declarator.init, var_type)
            self.declare(symbol, declarator)

    def declare(self, symbol: Symbol, node: ast.Node) -> None:
        self.check_name(symbol.name, node)
        previous = self.scopes.declare(symbol)
        if previous is not None:
            self.error(f"redefinition of '{symbol.name}'", node,
                       [Note("previous definition is here", previous.node.span.begin
                             if previous.node is not None and previous.node.span else None)])
        self.model.symbols[id(node)] = symbol

    def check_sized(self, var_type: T.Type, declarator: ast.Declarator) -> None:
        """A variable's array needs a size, written or taken from its initializer (an
        unbounded array of resources is the translator's to refuse or bind)."""
        element = var_type
        while isinstance(element, T.ArrayType):
            if element.size is None and not isinstance(_innermost(element), _HANDLES):
                self.error(f"the array '{declarator.name}' has no size", declarator)
                return
            element = element.element

    def check_register(self, register: ast.Register) -> None:
        problem = register_problem(register.parts)
        if problem is not None:
            self.error(problem, register)

    def check_name(self, name: str, node: ast.Node) -> None:
        """A declared name that is one of HLSL's reserved words is an error: the parser
        takes a keyword it cannot place as a name (for HLSL's contextual words)."""
        if name in _KEYWORDS:
            self.error(f"'{name}' is a keyword and cannot be used as a name", node)

    def function_decl(self, decl: ast.FunctionDecl, owner: T.StructType | None = None,
                      declare: bool = True, check_body: bool = True) -> None:
        """A function, or with `owner` a member function (the fields and `this` are in
        scope unless it is static); `declare` adds its symbol, `check_body` checks its body."""
        if not declare:
            function = self.model.symbols[id(decl)]
            assert isinstance(function, FunctionSymbol)
            self._function_body(decl, function, owner)
            return
        if decl.attributes:
            self.note_unchecked(decl.attributes)
        params: list[T.Type] = []
        outs: list[int] = []
        defaults = 0
        for index, param in enumerate(decl.params):  # one pass over the parameters
            if param.attributes:
                self.note_unchecked(param.attributes)
            params.append(self.declared_type(param.type, param.array_dims))
            if "out" in param.modifiers or "inout" in param.modifiers:
                outs.append(index)
            if param.default is not None:
                defaults += 1
        self.check_name(decl.name, decl)
        function = FunctionSymbol(decl.name, decl, params, self.resolve_type(decl.return_type),
                                  frozenset(outs), defaults)
        if owner is None:
            overloads = self.model.functions.setdefault(decl.name, [])
        else:
            overloads = self.methods.setdefault(owner.name, [])
        if overloads:
            for earlier in overloads:
                if earlier.params == params and earlier.decl.body is None:
                    # a definition after its prototype keeps the prototype's default arguments
                    function.defaults = max(function.defaults, earlier.defaults)
            overloads[:] = [f for f in overloads
                            if f.params != params or f.decl.body is not None]
        overloads.append(function)
        self.model.symbols[id(decl)] = function
        for param, param_type in zip(decl.params, params, strict=True):
            if param.default is not None:  # in the scope the function is declared in
                param.default = self.initializer(param.default, param_type)
        key = (owner.name if owner is not None else "", decl.name, tuple(map(str, params)))
        self.call_keys[id(function)] = key
        if check_body:
            self._function_body(decl, function, owner)

    def _function_body(self, decl: ast.FunctionDecl, function: FunctionSymbol,
                       owner: T.StructType | None) -> None:
        if decl.body is None:
            return
        params = function.params
        key = self.call_keys[id(function)]
        outer = (self.function, self.scopes, self.owner, self.loops, self.breakable)
        self.function, self.owner, self.loops, self.breakable = function, owner, 0, []
        self.calls.setdefault(key, [])
        # the globals declared so far, and no local of a function this one is declared in:
        # at file scope the globals' own scopes, entered and left again (a copy of the
        # globals per function made a file of many globals and functions quadratic)
        if outer[0] is not None:
            self.scopes = Scopes(self.scopes.outermost())
        entered = 1
        if owner is not None and "static" not in decl.modifiers:
            entered += 1
            self.scopes.enter()
            for field_name, field_type in owner.fields:
                self.scopes.declare(Symbol(field_name, "field", field_type))
            self.scopes.declare(Symbol("this", "this", owner))
        self.scopes.enter()
        for param, param_type in zip(decl.params, params, strict=True):
            entry_input = self.surface is not None and owner is None and \
                decl.name in ENTRY_POINTS and isinstance(param_type, T.StructType) and \
                param_type.name in INPUT_STRUCTS
            reason = "input" if entry_input else None
            if "const" in param.modifiers:
                reason = "const"
            self.declare(Symbol(param.name, "param", param_type, param,
                                "const" in param.modifiers, reason), param)
        self.expired, self.loop_of = {}, {}
        self.block(decl.body, new_scope=False)
        if function.result != T.VOID and not _always_returns(decl.body):
            self.error(f"function '{decl.name}' does not return a value on every path", decl,
                       [Note("the body ends here", decl.body.span.finish if decl.body.span
                             else None)])
        for _ in range(entered):
            self.scopes.leave()
        self.function, self.scopes, self.owner, self.loops, self.breakable = outer

    # ------------------------------------------------------------ statements

    def block(self, block: ast.Block, new_scope: bool = True) -> None:
        if new_scope:
            self.scopes.enter()
        self.blocks.append(block)
        checks = _STATEMENT_CHECKS
        for stmt in block.stmts:  # `stmt` inline: one call per statement, not two
            check = checks.get(stmt.__class__)
            if check is not None:
                check(self, stmt)
        self.blocks.pop()
        if self.hoisted:
            self.hoist_loop_declarations(block)
        if new_scope:
            self.scopes.leave()

    def stmt(self, stmt: ast.Stmt) -> None:
        check = _STATEMENT_CHECKS.get(stmt.__class__)
        if check is not None:  # an empty statement, a discard or a pragma checks nothing
            check(self, stmt)

    def decl_stmt(self, stmt: ast.DeclStmt) -> None:
        self.local_decl(stmt.decl)

    def expr_stmt(self, stmt: ast.ExprStmt) -> None:
        self.expr(stmt.expr)

    def break_stmt(self, stmt: ast.Break) -> None:
        if not self.breakable:
            self.error("'break' outside a loop or switch", stmt)

    def continue_stmt(self, stmt: ast.Continue) -> None:
        if self.loops == 0:
            self.error("'continue' outside a loop", stmt)

    def if_stmt(self, stmt: ast.If) -> None:
        if stmt.attributes:
            self.statement_attributes(stmt.attributes)
        stmt.cond = self.condition(stmt.cond)
        self.scoped(stmt.then)
        if stmt.else_ is not None:
            self.scoped(stmt.else_)

    def while_stmt(self, stmt: ast.While) -> None:
        if stmt.attributes:
            self.statement_attributes(stmt.attributes)
        stmt.cond = self.condition(stmt.cond)
        self.loop_body(stmt.body)

    def do_while(self, stmt: ast.DoWhile) -> None:
        if stmt.attributes:
            self.statement_attributes(stmt.attributes)
        self.loop_body(stmt.body)
        stmt.cond = self.condition(stmt.cond)

    def switch(self, stmt: ast.Switch) -> None:
        if stmt.attributes:
            self.statement_attributes(stmt.attributes)
        selector = self.expr(stmt.expr)
        if selector is not BAD and not _is_integer(selector):
            self.error(f"switch selector must be an integer, not '{selector}'", stmt.expr)
        self.breakable.append("switch")
        seen: set[int | None] = set()  # the case values so far; None for `default`
        for case in stmt.cases:
            for label in case.labels:
                value = None
                if label is not None:
                    self.expr(label)
                    value = self.fold(label)
                    if value is None:
                        continue
                if value in seen:
                    self.error("'default' is already a label of this switch" if label is None
                               else f"duplicate case value {value}", label or case)
                seen.add(value)
            self.scopes.enter()
            for inner in case.body:
                self.stmt(inner)
            self.scopes.leave()
        self.breakable.pop()

    def scoped(self, stmt: ast.Stmt) -> None:
        self.scopes.enter()
        self.stmt(stmt)
        self.scopes.leave()

    def loop_body(self, stmt: ast.Stmt) -> None:
        self.loops += 1
        self.breakable.append("loop")
        self.scoped(stmt)
        self.breakable.pop()
        self.loops -= 1

    def for_stmt(self, stmt: ast.For) -> None:
        if stmt.attributes:
            self.statement_attributes(stmt.attributes)
        self.scopes.enter()
        if isinstance(stmt.init, ast.VarDecl):
            self.local_decl(stmt.init)
        elif stmt.init is not None:
            self.expr(stmt.init)
        if stmt.cond is not None:
            stmt.cond = self.condition(stmt.cond)
        if stmt.step is not None:
            self.expr(stmt.step)
        self.loop_body(stmt.body)
        left = self.scopes.leave()
        if left:
            parent = self.blocks[-1] if self.blocks else None
            if parent is not None and not any(s is stmt for s in parent.stmts):
                parent = None
            for symbol in left.values():
                self.loop_of[id(symbol)] = (stmt, parent)
            self.expired.update(left)

    def local_decl(self, decl: ast.VarDecl) -> None:
        if decl.attributes:
            self.note_unchecked(decl.attributes)
        for declarator in decl.declarators:
            for qualifier in declarator.qualifiers:
                if isinstance(qualifier, ast.Register):
                    self.check_register(qualifier)
            var_type = _sized_by_init(self.declarator_type(decl.type, declarator),
                                      declarator.init)
            self.check_sized(var_type, declarator)
            const = "const" in decl.modifiers
            if declarator.init is not None:
                declarator.init = self.initializer(declarator.init, var_type)
            self.declare(Symbol(declarator.name, "local", var_type, declarator, const,
                                "const" if const else None), declarator)

    def initializer(self, init: ast.Expr | ast.InitList, target: T.Type) -> ast.Expr | ast.InitList:
        if isinstance(init, ast.InitList):
            given: int | None = 0  # the list's components (fxc fills them in order)
            for index, item in enumerate(init.items):
                if isinstance(item, ast.InitList):
                    element = target.element if isinstance(target, T.ArrayType) else target
                    init.items[index] = self.initializer(item, element)
                    given = None
                elif given is not None:
                    count = T.component_count(self.expr(item))
                    given = None if count is None else given + count
                else:
                    self.expr(item)
            wanted = T.value_components(target)
            if given is not None and wanted is not None and given > wanted:
                self.error(f"too many values in the initializer list: {given} components "
                           f"for a '{target}' of {wanted}", init)
            return init
        return self.convert(init, target, init)

    def return_stmt(self, stmt: ast.Return) -> None:
        expected = self.function.result if self.function else T.VOID
        if stmt.value is None:
            if expected != T.VOID:
                self.error(f"'{self.function.name}' must return a '{expected}'", stmt)
            return
        if expected == T.VOID:
            self.expr(stmt.value)
            self.error("a void function cannot return a value", stmt.value)
            return
        stmt.value = self.convert(stmt.value, expected, stmt.value)

    def condition(self, expr: ast.Expr) -> ast.Expr:
        """A condition is tested as bool: a numeric one gets an explicit conversion."""
        cond = self.expr(expr)
        if cond is BAD:
            return expr
        if not T.is_numeric(cond):
            self.error(f"condition must be a scalar, not '{cond}'", expr)
            return expr
        return self.coerce(expr, cond, T.with_scalar(cond, T.BOOL), expr)

    # ------------------------------------------------------------ conversions

    def convert(self, expr: ast.Expr, target: T.Type, where: ast.Node) -> ast.Expr:
        """Type `expr`, check it converts to `target`, and wrap it in a Convert if it changes."""
        source = self.expr(expr)
        if source is target:  # most of the time (the types helpers keep one of each)
            return expr
        return self.coerce(expr, source, target, where)

    def coerce(self, expr: ast.Expr, source: T.Type, target: T.Type, where: ast.Node) -> ast.Expr:
        if source is target or source is BAD or target is BAD:
            return expr
        if source.__class__ in _NUMERIC_CLASSES and target.__class__ in _NUMERIC_CLASSES:
            kind = _numeric_conversion(source, target)  # most conversions: one cached call
        else:
            kind = _conversion(source, target)
        if kind is None:
            return expr
        if not kind:
            self.error(f"cannot convert from '{source}' to '{target}'", where)
            return expr
        if kind == "truncate":
            self.warning(f"implicit truncation of vector type from '{source}' to '{target}'",
                         where)
        converted = ast.Convert(kind, target, expr, span=expr.span)
        self.model.types[id(converted)] = target
        return converted

    # ------------------------------------------------------------ expressions

    def expr(self, expr: ast.Expr) -> T.Type:
        kind = expr.__class__
        if kind is ast.Identifier:  # half of all expressions: checked here, without a call
            symbol = self.scopes.visible.get(expr.name) or self.unresolved(expr)
            if symbol is None:
                result = BAD
            else:
                self.model.symbols[id(expr)] = symbol
                if symbol.kind in _DECLARED_OUTSIDE_FUNCTIONS:
                    self.uses.append(symbol.node)
                result = symbol.type
        elif kind is ast.Literal:
            result = _literal_type(expr)
            if len(expr.text) >= 10 and expr.kind == "int":  # (a shorter one fits)
                self.check_int_literal(expr)
        else:
            check = _EXPRESSION_CHECKS.get(kind)
            if check is None:
                raise TypeError(f"unexpected expression {kind.__name__}")
            result = check(self, expr)
        self.model.types[id(expr)] = result
        return result

    def check_int_literal(self, e: ast.Literal) -> None:
        """An integer literal must fit in 32 bits (HLSL's int and uint; glslang and fxc
        refuse a longer one)."""
        with contextlib.suppress(ValueError):  # (a bad digit is reported where it is read)
            if int_value(e.text) > 0xFFFF_FFFF:
                self.error(f"the integer literal '{e.text}' does not fit in 32 bits", e)

    def unary(self, e: ast.Unary) -> T.Type:
        operand = self.expr(e.operand)
        if e.op in ("++", "--"):
            self.check_assignable(e.operand)
        self.value_check(operand, e.operand)
        if operand is BAD:
            return BAD
        if e.op == "!":
            result = T.with_scalar(operand, T.BOOL)
            e.operand = self.coerce(e.operand, operand, result, e.operand)
            return result
        if e.op == "~" and not _is_integer(operand):
            self.error(f"operator '~' needs an integer operand, not '{operand}'", e)
        elif not T.is_numeric(operand):
            self.error(f"invalid operand to '{e.op}': '{operand}'", e)
            return BAD
        return operand

    def postfix(self, e: ast.Postfix) -> T.Type:
        operand = self.expr(e.operand)
        self.check_assignable(e.operand)
        self.value_check(operand, e.operand)
        if operand is not BAD and not T.is_numeric(operand):
            self.error(f"invalid operand to '{e.op}': '{operand}'", e)
            return BAD
        return operand

    def conditional(self, e: ast.Conditional) -> T.Type:
        e.cond = self.condition(e.cond)
        then, else_ = self.expr(e.then), self.expr(e.else_)
        if then is BAD or else_ is BAD:
            return BAD
        selector = self.model.type_of(e.cond)
        if isinstance(selector, T.VectorType) and selector.size > 1 and all(
                isinstance(b, T.ScalarType) or isinstance(b, T.VectorType) and b.size == 1
                for b in (then, else_)):
            # a vector condition selects per component: scalar branches are splatted to it
            result = T.vector_type(T.common_scalar(T.scalar_of(then), T.scalar_of(else_)),
                                  selector.size)
            e.then = self.coerce(e.then, then, result, e.then)
            e.else_ = self.coerce(e.else_, else_, result, e.else_)
            return result
        if then == else_:
            return then
        if T.is_numeric(then) and T.is_numeric(else_):
            shape = T.binary_result_shape(then, else_)
            if shape is not None:
                result = T.make_shape(T.common_scalar(T.scalar_of(then), T.scalar_of(else_)),
                                      shape)
                e.then = self.coerce(e.then, then, result, e.then)
                e.else_ = self.coerce(e.else_, else_, result, e.else_)
                return result
        self.error(f"the branches of '?:' have incompatible types '{then}' and '{else_}'", e)
        return BAD

    def comma(self, e: ast.Comma) -> T.Type:
        result: T.Type = T.VOID
        for item in e.exprs:
            result = self.expr(item)
        return result

    def converted(self, e: ast.Convert) -> T.Type:
        """A Convert from an earlier analysis of a shared tree: its type is already decided."""
        self.expr(e.operand)
        return e.type

    def unresolved(self, e: ast.Identifier) -> Symbol | None:
        """The symbol of a name not in scope: a variable of a for loop that ended (with a
        warning), else None after reporting it (`expr` checks the names in scope)."""
        if e.name in self.expired:
            return self.expired_use(e)
        if e.name in self.model.functions or is_intrinsic(e.name):
            self.error(f"function '{e.name}' used as a value", e)
            return None
        candidates = set(self.scopes.visible) | set(self.model.functions)
        close = difflib.get_close_matches(e.name, sorted(candidates), n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        self.error(f"use of undeclared identifier '{e.name}'{hint}", e)
        return None

    def expired_use(self, e: ast.Identifier) -> Symbol | None:
        """A use of a for loop's variable after the loop: legacy HLSL scope, which neither
        GLSL nor glslang's or DXC's HLSL have, kept (with a warning) by declaring the variable
        before the loop, where the block holding the loop is still open around the use."""
        symbol = self.expired[e.name]
        loop, parent = self.loop_of[id(symbol)]
        if parent is None:
            self.error(f"'{e.name}' is used after the for loop that declares it, which is not "
                       "a statement of a block (legacy HLSL scope is kept only within the "
                       "block holding the loop)", e)
            return None
        if not any(b is parent for b in self.blocks):
            self.error(f"'{e.name}' is used outside the block of the for loop that declares "
                       "it (legacy HLSL scope is kept only within that block)", e)
            return None
        self.warning(f"'{e.name}' is used outside the for loop that declares it "
                     "(legacy HLSL scope)", e)
        self.hoisted[id(loop)] = loop
        return symbol

    def hoist_loop_declarations(self, block: ast.Block) -> None:
        """Each loop of `hoisted` among `block`'s statements as its declaration, then the
        loop with no initializer: `int i = 0; for (; ...)` runs as `for (int i = 0; ...)`
        does.  A later declaration of the same name in `block` would now clash with it."""
        stmts: list[ast.Stmt] = []
        moved: set[str] = set()
        for stmt in block.stmts:
            loop = self.hoisted.pop(id(stmt), None)
            if loop is not None:
                stmts.append(ast.DeclStmt(loop.init, loop.init.span))
                moved.update(d.name for d in loop.init.declarators)
                loop.init = None
            elif moved and isinstance(stmt, ast.DeclStmt):
                for declarator in stmt.decl.declarators:
                    if declarator.name in moved:
                        self.error(f"redefinition of '{declarator.name}', a for loop's "
                                   "variable that is used after the loop (legacy HLSL "
                                   "scope)", declarator)
            stmts.append(stmt)
        block.stmts[:] = stmts

    def value_check(self, t: T.Type, node: ast.Expr) -> None:
        """Textures and samplers are handles, not values: no arithmetic on them."""
        if isinstance(t, _HANDLES):
            what = "sampler" if isinstance(t, T.SamplerType) else "texture or buffer"
            self.error(f"{what} '{_describe(node)}' cannot be used as a value", node)

    def binary(self, e: ast.Binary) -> T.Type:
        left, right = self.expr(e.left), self.expr(e.right)
        key = (e.op, left, right)
        typed = _BINARY_TYPES.get(key)
        if typed is None:
            typed = self.binary_types(e, left, right)
            if typed is None:
                return BAD
            if len(_BINARY_TYPES) < _BINARY_TYPES_KEPT:
                _BINARY_TYPES[key] = typed
        operand_type, result = typed
        if left is not operand_type:
            e.left = self.coerce(e.left, left, operand_type, e.left)
        if right is not operand_type:
            e.right = self.coerce(e.right, right, operand_type, e.right)
        return result

    def binary_types(self, e: ast.Binary, left: T.Type, right: T.Type
                     ) -> tuple[T.Type, T.Type] | None:
        """(the type both operands convert to, the result's type) of `left op right`, or
        None after reporting why there is none: a function of the three alone (`e` only
        locates the errors), which `binary` keeps for the next time they meet."""
        self.value_check(left, e.left)
        self.value_check(right, e.right)
        if left is BAD or right is BAD or not T.is_numeric(left) or not T.is_numeric(right):
            if left is not BAD and right is not BAD and not isinstance(
                    left, T.ResourceType | T.SamplerType) and not isinstance(
                    right, T.ResourceType | T.SamplerType):
                self.error(f"invalid operands to '{e.op}': '{left}' and '{right}'", e)
            return None
        shape = T.binary_result_shape(left, right)
        if shape is None:
            self.error(f"invalid operands to '{e.op}': '{left}' and '{right}'", e)
            return None
        scalar = T.common_scalar(T.scalar_of(left), T.scalar_of(right))
        if e.op in ("&&", "||"):
            scalar = T.BOOL
        elif scalar == T.BOOL and e.op in _PROMOTING:  # true + true is 2: bools count as ints
            scalar = T.INT
        elif e.op in ("&", "|", "^", "<<", ">>") and not (
                _is_integer(left) and _is_integer(right)):
            self.error(f"operator '{e.op}' needs integer operands, not '{left}' and "
                       f"'{right}'", e)
            return None
        operand_type = T.make_shape(scalar, shape)
        if e.op in ("<", ">", "<=", ">=", "==", "!="):
            return operand_type, T.make_shape(T.BOOL, shape)
        return operand_type, operand_type

    def assignment(self, e: ast.Assign) -> T.Type:
        value: T.Type | None = None
        if e.op == "=" and self.surface is not None and isinstance(e.target, ast.Member):
            base = self.expr(e.target.object)
            if self.surface.is_surface_struct(base) and \
                    e.target.name not in self.surface.fields(base.name):
                value = self.expr(e.value)
                self.surface.write_new(base.name, e.target.name, value)
        self.writing = id(e.target)
        target = self.expr(e.target)
        self.writing = None
        self.check_assignable(e.target)
        if e.op == "=":
            if value is None:
                e.value = self.convert(e.value, target, e.value)
            else:
                e.value = self.coerce(e.value, value, target, e.value)
        else:
            value = self.expr(e.value)
            self.value_check(value, e.value)
            if target is not BAD and value is not BAD:
                if not T.is_numeric(target):
                    self.error(f"invalid operands to '{e.op}': '{target}' and '{value}'", e)
                    return BAD
                if e.op in ("&=", "|=", "^=", "<<=", ">>=") and not (
                        _is_integer(target) and _is_integer(value)):
                    self.error(f"operator '{e.op}' needs integer operands, not '{target}' "
                               f"and '{value}'", e)
                    return BAD
                e.value = self.coerce(e.value, value, target, e.value)
        return target

    def check_assignable(self, target: ast.Expr) -> None:
        if isinstance(target, ast.Member) and _repeats_component(target, self.model):
            self.error(f"write mask '.{target.name}' names a component twice", target)
        root = target
        while root.__class__ is ast.Member or root.__class__ is ast.Index:  # no subclasses
            root = root.object
        if isinstance(root, ast.Literal):
            self.error("cannot assign to a literal", target)
            return
        if not isinstance(root, ast.Identifier):  # `f(x) = 1`, `++!x`, `(c ? a : b) = 1`
            self.error("cannot assign to the result of an expression", target)
            return
        symbol = self.model.symbols.get(id(root))
        if symbol.__class__ is not Symbol or symbol.readonly_reason is None:
            return  # a function, or a variable that may be written (most targets)
        if isinstance(symbol.type, T.ResourceType) and symbol.type.kind.startswith("RW") \
                and isinstance(target, ast.Index):
            return
        if symbol.readonly_reason == "input":
            self.error(f"cannot assign to '{_describe(target)}': '{root.name}' is the function's "
                       "input", target)
        elif symbol.readonly_reason == "const":
            self.error(f"cannot assign to '{_describe(target)}': '{root.name}' is const", target,
                       [Note("declared here", symbol.node.span.begin if symbol.node and
                             symbol.node.span else None)])
        elif symbol.readonly_reason == "uniform" and not isinstance(
                symbol.type, T.ResourceType):
            self.error(f"cannot assign to '{_describe(target)}': '{root.name}' is a uniform "
                       "(shader constant)", target)
        elif symbol.readonly_reason == "uniform" and not symbol.type.kind.startswith(
                ("RW", "Append", "Consume")):
            self.error(f"cannot assign to '{_describe(target)}': '{root.name}' is a "
                       f"read-only {symbol.type.kind}", target)

    def call(self, e: ast.Call) -> T.Type:
        args = [self.expr(a) for a in e.args]
        if any(a is BAD for a in args):
            return BAD
        if "::" in e.name:  # `Struct::method(...)`: a static member function
            owner, _, method = e.name.partition("::")
            statics = [m for m in self.methods.get(owner, [])
                       if m.name == method and "static" in m.decl.modifiers]
            if statics:
                return self.user_call(e, f"{owner}.{method}", statics, e.args, args)
        overloads = self.model.functions.get(e.name)
        if self.owner is not None:
            siblings = [m for m in self.methods.get(self.owner.name, []) if m.name == e.name]
            if siblings:
                return self.user_call(e, f"{self.owner.name}.{e.name}", siblings, e.args, args)
        if e.name == "printf" and not overloads:
            return self.printf(e, args)
        resolution = resolve_intrinsic(e.name, args)
        if overloads:
            # User functions add overloads beside an intrinsic of the same name.
            if resolution is not None and resolution.overload is not None and \
                    self.best_user_overload(overloads, args) is None:
                return self.apply_resolution(e, e.name, resolution, e.args, args)
            return self.user_call(e, e.name, overloads, e.args, args)
        if resolution is None:
            candidates = sorted(set(self.model.functions) | set(self.scopes.visible))
            close = difflib.get_close_matches(e.name, candidates, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            self.error(f"call to undeclared function '{e.name}'{hint}", e)
            return BAD
        return self.apply_resolution(e, e.name, resolution, e.args, args)

    def printf(self, e: ast.Call, args: list[T.Type]) -> T.Type:
        """HLSL's debug print, `printf(format, values...)` (DXC and glslang take it for
        SPIR-V's debug printf): any number of values, so no intrinsic overload; the format a
        string literal, as the debug printf instruction needs, each value a numeric scalar
        or vector."""
        if not e.args or not (isinstance(e.args[0], ast.Literal) and e.args[0].kind == "string"):
            self.error("printf's first argument must be a string literal (the format)",
                       e.args[0] if e.args else e)
            return BAD
        for node, t in zip(e.args[1:], args[1:], strict=True):
            scalar = T.scalar_of(t)
            if not isinstance(t, (T.ScalarType, T.VectorType)) or scalar is None or \
                    scalar.kind == "bool":
                self.error(f"printf cannot print a value of type '{t}' (only numeric scalars "
                           "and vectors)", node)
                return BAD
        return T.VOID

    def apply_resolution(self, e: ast.Expr, name: str, resolution, arg_nodes: list[ast.Expr],
                         args: list[T.Type]) -> T.Type:
        if resolution.overload is None:
            notes = [Note(f"candidate: {c.signature()}") for c in resolution.candidates[:8]]
            shown = ", ".join(str(a) for a in args)
            if resolution.error == "ambiguous":
                self.error(f"call to '{name}({shown})' is ambiguous", e, notes)
            elif resolution.error == "arity":
                self.error(f"wrong number of arguments to '{name}': {len(args)} given", e, notes)
            else:
                self.error(f"no overload of '{name}' takes ({shown})", e, notes)
            return BAD
        overload = resolution.overload
        self.model.overloads[id(e)] = overload
        self.pass_arguments(arg_nodes, args, overload.params, overload.out_params)
        return overload.result

    def pass_arguments(self, arg_nodes: list[ast.Expr], args: list[T.Type],
                       params: Sequence[T.Type], outs: frozenset[int]) -> None:
        """Each argument converted to its parameter's type (a Convert where it changes);
        an `out` argument must be something that can be written."""
        for index, param in enumerate(params[:len(args)]):
            if index in outs:
                self.check_assignable(arg_nodes[index])
            elif args[index] is not param:
                arg_nodes[index] = self.coerce(arg_nodes[index], args[index], param,
                                               arg_nodes[index])

    @staticmethod
    def viable_overloads(overloads: list[FunctionSymbol],
                         args: list[T.Type]) -> list[tuple[int, FunctionSymbol]]:
        viable: list[tuple[int, FunctionSymbol]] = []
        for function in overloads:
            required = len(function.params) - function.defaults
            if not required <= len(args) <= len(function.params):
                continue
            costs = [_param_cost(a, p) for a, p in zip(args, function.params, strict=False)]
            if any(c is None for c in costs):
                continue
            viable.append((sum(costs), function))
        viable.sort(key=lambda item: item[0])
        return viable

    def best_user_overload(self, overloads: list[FunctionSymbol],
                           args: list[T.Type]) -> FunctionSymbol | None:
        viable = self.viable_overloads(overloads, args)
        if not viable or (len(viable) > 1 and viable[0][0] == viable[1][0]):
            return None
        return viable[0][1]

    def user_call(self, e: ast.Expr, name: str, overloads: list[FunctionSymbol],
                  arg_nodes: list[ast.Expr], args: list[T.Type]) -> T.Type:
        viable = self.viable_overloads(overloads, args)
        notes = [Note(f"candidate: {f.signature()}", f.decl.span.begin if f.decl.span else None)
                 for f in overloads]
        if not viable:
            shown = ", ".join(str(a) for a in args)
            counts = {len(f.params) for f in overloads}
            if all(not (len(f.params) - f.defaults <= len(args) <= len(f.params))
                   for f in overloads):
                self.error(f"wrong number of arguments to '{name}': {len(args)} given, "
                           f"expected {' or '.join(str(c) for c in sorted(counts))}", e, notes)
            else:
                self.error(f"no overload of '{name}' takes ({shown})", e, notes)
            return BAD
        if len(viable) > 1 and viable[0][0] == viable[1][0]:
            self.error(f"call to '{name}' is ambiguous", e, notes)
            return BAD
        function = viable[0][1]
        if self.function is not None:
            self.calls.setdefault(self.call_keys[id(self.function)], []).append(
                (self.call_keys[id(function)], e))
        self.model.symbols[id(e)] = function
        if e.__class__ is not ast.MethodCall:  # a method comes with its object's type,
            self.uses.append(e)                # as the walk selection mirrors counts it
        self.pass_arguments(arg_nodes, args, function.params, function.out_params)
        return function.result

    def construct(self, e: ast.Construct) -> T.Type:
        target = self.resolve_type(e.type)
        args = [self.expr(a) for a in e.args]
        for arg, node in zip(args, e.args, strict=True):
            self.value_check(arg, node)
        if target is BAD or any(a is BAD for a in args):
            return BAD
        wanted = T.component_count(target)
        if wanted is None:
            self.error(f"'{target}' cannot be constructed with '(...)'", e)
            return BAD
        given = [T.component_count(a) for a in args]
        if any(g is None for g in given):
            self.error(f"cannot build '{target}' from ({', '.join(map(str, args))})", e)
            return BAD
        if sum(given) != wanted and not (len(args) == 1 and given[0] == 1):
            self.error(f"'{target}' needs {wanted} components, {sum(given)} given", e)
            return BAD
        scalar = T.scalar_of(target)
        for index, arg in enumerate(args):
            e.args[index] = self.coerce(e.args[index], arg, T.with_scalar(arg, scalar),
                                        e.args[index])
        return target

    def cast(self, e: ast.Cast) -> T.Type:
        target = self.declared_type(e.type, e.array_dims)
        source = self.expr(e.operand)
        if target is BAD or source is BAD:
            return target
        if isinstance(target, T.StructType):
            if isinstance(source, T.StructType) and source.name == target.name:
                return target
            if T.component_count(source) == 1:
                return target  # `(S)0` zero-initialises every field
            self.error(f"cannot cast '{source}' to struct '{target}'", e)
            return target
        if T.is_numeric(target) and T.is_numeric(source):
            count = T.component_count(source)
            if count > 1 and T.component_count(target) > count:  # only a scalar widens
                self.error(f"cannot cast from '{source}' to '{target}': a cast takes "
                           "components away, it never adds them", e)
            return target
        if isinstance(target, T.ArrayType) and T.component_count(source) == 1:
            return target
        if source != target:
            self.error(f"cannot cast from '{source}' to '{target}'", e)
        return target

    def member(self, e: ast.Member) -> T.Type:
        base = self.expr(e.object)
        if base is BAD:
            return BAD
        if self.surface is not None and self.surface.is_surface_struct(base):
            found = self.surface.lookup(base.name, e.name, e, write=self.writing == id(e))
            if found is None:
                if base.name != "SUF_FUNC_INPUT":
                    self.error(unknown_field_message(base.name, e.name, self.surface), e)
                return BAD
            return found
        if isinstance(base, T.StructType):
            found = base.field(e.name)
            if found is not None:
                return found
            available = ", ".join(name for name, _ in base.fields) or "none"
            self.error(f"'{base.name}' has no field '{e.name}' (fields: {available})", e)
            return BAD
        if isinstance(base, _SWIZZLED):
            return self.swizzle(e, base)
        if isinstance(base, T.MatrixType):
            return self.matrix_swizzle(e, base)
        if isinstance(base, T.ResourceType) and base.kind in T.TEXTURE_KINDS and \
                e.name in ("mips", "sample"):
            # tex.mips[level][coords], texMS.sample[index][coords]
            return T.ArrayType(base, None)
        self.error(f"'{base}' has no member '{e.name}'", e)
        return BAD

    def swizzle(self, e: ast.Member, base: T.ScalarType | T.VectorType) -> T.Type:
        size = base.size if isinstance(base, T.VectorType) else 1
        scalar = T.scalar_of(base)
        name = e.name
        used = set(name)
        if used <= _XYZW:
            letters = "xyzw"
        elif used <= _RGBA:
            letters = "rgba"
        else:
            if used <= _XYZW | _RGBA:
                self.error(f"invalid swizzle '.{name}': 'xyzw' and 'rgba' cannot be mixed", e)
            else:
                self.error(f"invalid swizzle '.{name}' on '{base}'", e)
            return BAD
        if len(name) > 4:
            self.error(f"invalid swizzle '.{name}': at most 4 components", e)
            return BAD
        if max(map(letters.index, name)) >= size:
            self.error(f"invalid swizzle '.{name}': '{base}' has {size} component"
                       f"{'s' if size > 1 else ''}", e)
            return BAD
        return T.vector(scalar, len(name))

    def matrix_swizzle(self, e: ast.Member, base: T.MatrixType) -> T.Type:
        name = e.name
        zero = _MATRIX_ZERO.findall(name)
        one = _MATRIX_ONE.findall(name)
        if zero and "".join(f"_m{r}{c}" for r, c in zero) == name:
            cells = [(int(r), int(c)) for r, c in zero]
        elif one and "".join(f"_{r}{c}" for r, c in one) == name:
            cells = [(int(r) - 1, int(c) - 1) for r, c in one]
        else:
            self.error(f"invalid matrix swizzle '.{name}' (use ._m00 or ._11 forms)", e)
            return BAD
        if any(r >= base.rows or c >= base.cols for r, c in cells) or len(cells) > 4:
            self.error(f"invalid matrix swizzle '.{name}' on '{base}'", e)
            return BAD
        return T.vector(base.scalar, len(cells))

    def index(self, e: ast.Index) -> T.Type:
        base = self.expr(e.object)
        index = self.expr(e.index)
        if base is BAD or index is BAD:
            return BAD
        if isinstance(base, T.ArrayType):
            self.check_bounds(e, base.size, base)
            return base.element
        if isinstance(base, T.VectorType):
            self.check_bounds(e, base.size, base)
            return base.scalar
        if isinstance(base, T.MatrixType):
            self.check_bounds(e, base.rows, base)
            return T.vector_type(base.scalar, base.cols)
        if isinstance(base, T.ResourceType):
            return base.element or T.vector_type(T.FLOAT, 4)
        self.error(f"'{base}' cannot be indexed", e)
        return BAD

    def check_bounds(self, e: ast.Index, size: int | None, base: T.Type) -> None:
        """A constant index outside `[0, size)` is an error, as in fxc and DXC."""
        if size is None:
            return
        value = self.fold(e.index)
        if value is not None and not 0 <= value < size:
            self.error(f"index {value} is out of bounds for '{base}'", e.index)

    def method_call(self, e: ast.MethodCall) -> T.Type:
        base = self.expr(e.object)
        args = [self.expr(a) for a in e.args]
        if base is BAD or any(a is BAD for a in args):
            return BAD
        if isinstance(base, T.StructType) and base.name in self.methods:
            overloads = [m for m in self.methods[base.name] if m.name == e.method]
            if overloads:
                return self.user_call(e, f"{base.name}.{e.method}", overloads, e.args, args)
        resolution = resolve_method(base, e.method, args)
        if resolution is None:
            self.error(f"'{base}' has no method '{e.method}'", e)
            return BAD
        offset = _OFFSET_ARGUMENT.get(e.method)
        if offset is not None and isinstance(base, T.ResourceType):
            self.check_texel_offset(e, offset + ("MS" in base.kind))
        return self.apply_resolution(e, f"{base}.{e.method}", resolution, e.args, args)

    def check_texel_offset(self, e: ast.MethodCall, at: int) -> None:
        """A constant texel offset of a sample or load lies in [-8, 7], as D3D's immediate
        offsets do (fxc refuses others; GLSL's textureOffset range is the same)."""
        if len(e.args) <= at:
            return
        offset = e.args[at]
        parts = offset.args if isinstance(offset, ast.Construct) else [offset]
        for part in parts:
            value = self.fold(part)
            if value is not None and not -8 <= value <= 7:
                self.error(f"the texel offset {value} of '{e.method}' is outside [-8, 7]",
                           part)

    # ------------------------------------------------------------ whole-program checks

    def check_recursion(self) -> None:
        """HLSL has no recursion: report each call cycle once, at a call that closes it."""
        reported: set[frozenset[_CallKey]] = set()
        for start in self.calls:
            stack: list[tuple[_CallKey, list[tuple[_CallKey, ast.Node]]]] = [(start, [])]
            seen: set[_CallKey] = set()
            while stack:
                name, path = stack.pop()
                for callee, node in self.calls.get(name, []):
                    chain = [*path, (callee, node)]
                    if callee == start:
                        cycle = frozenset([start, *(c for c, _ in chain)])
                        if cycle not in reported:
                            reported.add(cycle)
                            names = " -> ".join(_call_name(k)
                                                for k in [start, *(c for c, _ in chain)])
                            self.error(f"recursion is not allowed in HLSL: {names}", node)
                    elif callee not in seen:
                        seen.add(callee)
                        stack.append((callee, chain))


_CallKey = tuple[str, str, tuple[str, ...]]
# The texture methods whose argument at this index is an immediate texel offset (one more
# for a multisampled texture's Load, after the sample index); a gather's offsets have
# the wider programmable range.
_OFFSET_ARGUMENT = {"Sample": 2, "SampleLevel": 3, "SampleBias": 3, "SampleGrad": 4,
                    "SampleCmp": 3, "SampleCmpLevelZero": 3, "Load": 1}


def _call_name(key: _CallKey) -> str:
    owner, name, _ = key
    return f"{owner}.{name}" if owner else name


# the check of each expression class, as a function of (checker, expression): one dict
# lookup per expression, the checker's innermost dispatch
# (identifiers and literals, the commonest, are checked in `_Checker.expr` itself)
_EXPRESSION_CHECKS: dict[type, Callable[[_Checker, Any], T.Type]] = {
    ast.Binary: _Checker.binary, ast.Unary: _Checker.unary, ast.Postfix: _Checker.postfix,
    ast.Assign: _Checker.assignment, ast.Conditional: _Checker.conditional,
    ast.Comma: _Checker.comma, ast.Call: _Checker.call, ast.Construct: _Checker.construct,
    ast.Cast: _Checker.cast, ast.Member: _Checker.member, ast.Index: _Checker.index,
    ast.MethodCall: _Checker.method_call, ast.Convert: _Checker.converted,
}

# the check of each statement class, as for expressions (none has subclasses)
_STATEMENT_CHECKS: dict[type, Callable[[_Checker, Any], None]] = {
    ast.Block: _Checker.block, ast.StructDecl: _Checker.struct, ast.DeclStmt: _Checker.decl_stmt,
    ast.ExprStmt: _Checker.expr_stmt, ast.Break: _Checker.break_stmt,
    ast.Continue: _Checker.continue_stmt, ast.Return: _Checker.return_stmt,
    ast.If: _Checker.if_stmt, ast.For: _Checker.for_stmt, ast.While: _Checker.while_stmt,
    ast.DoWhile: _Checker.do_while, ast.Switch: _Checker.switch,
}


def _repeats_component(member: ast.Member, model: SemanticModel) -> bool:
    """A swizzle used as a write mask may not repeat a component (`v.xx = ...`)."""
    base = model.type_of(member.object)
    if isinstance(base, T.MatrixType):
        cells = _MATRIX_ZERO.findall(member.name) or _MATRIX_ONE.findall(member.name)
        return len(set(cells)) != len(cells)
    if isinstance(base, _SWIZZLED):
        return len(set(member.name)) != len(member.name)
    return False


def _sized_by_init(var_type: T.Type, init: ast.Expr | ast.InitList | None) -> T.Type:
    """`float a[] = { 1, 2, 3 }` is a `float[3]`."""
    if isinstance(var_type, T.ArrayType) and var_type.size is None and \
            isinstance(init, ast.InitList):
        return T.ArrayType(var_type.element, len(init.items))
    return var_type


def _fold_binary(op: str, a: int, b: int) -> int | None:
    if op in ("/", "%") and b == 0:
        return None
    table = {"+": a + b, "-": a - b, "*": a * b, "&": a & b, "|": a | b, "^": a ^ b}
    if op in table:
        return table[op]
    if op == "/":
        return int(a / b)
    if op == "%":
        return a - int(a / b) * b
    if op in ("<<", ">>") and 0 <= b < 64:
        return a << b if op == "<<" else a >> b
    return None


# isinstance tests of the hot paths by tuple (a `A | B` union is built at every test, and
# tested more slowly): textures, buffers and samplers; what a swizzle applies to
_HANDLES = (T.ResourceType, T.SamplerType)
_SWIZZLED = (T.ScalarType, T.VectorType)

# the kinds of variable symbol declared outside any function (locals and parameters are
# never another declaration's: `model.uses` leaves them out)
_DECLARED_OUTSIDE_FUNCTIONS = frozenset({"global", "uniform"})

# (operator, left type, right type) -> `_Checker.binary_types` of them, for the operand
# types met without an error; types are frozen values, so the entry holds for every
# expression and translation (bounded: the types of a program are few, its operators 19;
# past the bound new pairs are typed each time, as before there was a cache)
_BINARY_TYPES: dict[tuple[str, T.Type, T.Type], tuple[T.Type, T.Type]] = {}
_BINARY_TYPES_KEPT = 4096

# arithmetic and shifts on bools compute in int, as HLSL's usual conversions say
_PROMOTING = frozenset({"+", "-", "*", "/", "%", "<<", ">>"})


def _is_integer(t: T.Type) -> bool:
    scalar = T.scalar_of(t)
    return scalar is not None and scalar.kind in ("int", "uint", "bool")


def _param_cost(arg: T.Type, param: T.Type) -> int | None:
    if arg == param:
        return 0
    if isinstance(arg, T.ArrayType) and isinstance(param, T.ArrayType):
        if arg.size is not None and param.size is not None and arg.size != param.size:
            return None
        return _param_cost(arg.element, param.element)
    if isinstance(arg, T.StructType) and isinstance(param, T.StructType):
        return 0 if arg.name == param.name else None
    if isinstance(param, _HANDLES):
        return 0 if type(arg) is type(param) and arg.kind == param.kind else None
    return T.conversion_cost(arg, param)


def _conversion(source: T.Type, target: T.Type) -> str | None:
    """The conversion `coerce` makes from `source` to `target`: None where it changes
    nothing, "" where HLSL has none (an error), else its kind (`_conversion_kind`)."""
    if source == target:
        return None
    if isinstance(source, T.StructType) and isinstance(target, T.StructType) and \
            source.name == target.name:
        return None
    if isinstance(target, _HANDLES) and isinstance(source, _HANDLES) and \
            type(source) is type(target) and source.kind == target.kind:
        return None
    if T.conversion_cost(source, target) is None:
        return ""
    return _conversion_kind(source, target)


# `_conversion` of two numeric types, once per pair in a process: a pure function of two
# frozen types whose hashes are cheap (a struct's hashes its fields: those are not cached)
_numeric_conversion = functools.lru_cache(maxsize=4096)(_conversion)
_NUMERIC_CLASSES = frozenset({T.ScalarType, T.VectorType, T.MatrixType})


def _conversion_kind(source: T.Type, target: T.Type) -> str:
    if isinstance(source, T.ScalarType) and not isinstance(target, T.ScalarType):
        return "splat"
    count_s, count_t = T.component_count(source), T.component_count(target)
    if count_s is not None and count_t is not None and count_t < count_s:
        return "truncate"
    if isinstance(source, T.MatrixType) != isinstance(target, T.MatrixType):
        return "reshape"
    return "convert"


def _literal_type(e: ast.Literal) -> T.Type:
    if e.kind == "bool":
        return T.BOOL
    if e.kind == "string":
        return T.STRING
    text = e.text.lower()
    if e.kind == "int":
        return T.UINT if "u" in text else T.INT
    if text.endswith("h"):
        return T.HALF
    if text.endswith("l"):
        return T.DOUBLE
    return T.FLOAT


def _describe(node: ast.Expr) -> str:
    from shadergen.frontend.printer import print_hlsl

    return print_hlsl(node)


def _always_returns(stmt: ast.Stmt | None) -> bool:
    """Does every path through `stmt` end in return or discard (or an endless loop)?"""
    if stmt is None:
        return False
    if isinstance(stmt, ast.Return | ast.Discard):
        return True
    if isinstance(stmt, ast.Block):
        return any(_always_returns(s) for s in reversed(stmt.stmts))  # most end in one
    if isinstance(stmt, ast.If):
        return _always_returns(stmt.then) and _always_returns(stmt.else_)
    if isinstance(stmt, ast.Switch):
        has_default = any(None in case.labels for case in stmt.cases)
        return has_default and all(any(_always_returns(s) for s in case.body)
                                   for case in stmt.cases)
    if isinstance(stmt, ast.DoWhile) and _always_returns(stmt.body):
        return True  # the body runs at least once
    if isinstance(stmt, ast.For | ast.While | ast.DoWhile):
        return _always_true(stmt.cond) and not _breaks(stmt.body)
    return False


def _always_true(cond: ast.Expr | None) -> bool:
    """A loop condition that never ends the loop: none, `true`, or a non-zero literal."""
    while isinstance(cond, ast.Convert):
        cond = cond.operand
    if cond is None:
        return True
    if not isinstance(cond, ast.Literal):
        return False
    if cond.kind == "bool":
        return cond.text == "true"
    try:
        return float(cond.text.rstrip("fFhHlLuU")) != 0 if cond.kind == "float" else \
            int_value(cond.text) != 0
    except ValueError:
        return False


def _breaks(stmt: ast.Stmt) -> bool:
    """Does a `break` leave this loop body (not counting nested loops and switches)?"""
    if isinstance(stmt, ast.Break):
        return True
    if isinstance(stmt, ast.For | ast.While | ast.DoWhile | ast.Switch):
        return False
    return any(_breaks(child) for child in stmt.children() if isinstance(child, ast.Stmt))


def _innermost(t: T.Type) -> T.Type:
    """The element type under every array level."""
    while isinstance(t, T.ArrayType):
        t = t.element
    return t
