"""The C-like core shared by the HLSL and GLSL printers: statements, expressions, precedence.

Both languages share C's statement forms and expression grammar; what differs
(HLSL's semantics, registers, attributes and annotations; GLSL's names, types
and intrinsic spellings) is a hook a subclass overrides.  Parentheses are
printed where C precedence needs them, and only there.  The precedence levels
are public so that a subclass printing its own forms parenthesises the same way.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar

from shadergen.frontend import ast
from shadergen.frontend.ast_builder import BINARY_PRECEDENCE

INDENT = "    "

# Expression precedence levels used for parenthesisation (higher binds tighter).
COMMA, ASSIGN, CONDITIONAL = 0, 1, 2
BINARY_BASE = 2  # a binary operator's level is BINARY_BASE + BINARY_PRECEDENCE[op]
UNARY = 20
POSTFIX = 21
PRIMARY = 22


# The level of each expression node type with a fixed one (Binary's depends on its
# operator, Convert's on its operand).
_LEVELS: dict[type, int] = {
    ast.Comma: COMMA, ast.Assign: ASSIGN, ast.Conditional: CONDITIONAL, ast.Unary: UNARY,
    ast.Cast: UNARY, ast.Literal: PRIMARY, ast.Identifier: PRIMARY,
    **dict.fromkeys((ast.Postfix, ast.Member, ast.Index, ast.MethodCall, ast.Call,
                     ast.Construct), POSTFIX)}


def level(expr: ast.Expr) -> int:
    """How tightly `expr` binds, on the scale above (looked up by node type: this runs
    for every printed subexpression)."""
    kind = type(expr)
    if kind is ast.Binary:
        return BINARY_BASE + BINARY_PRECEDENCE[expr.op]
    if kind is ast.Convert:
        return level(expr.operand)
    return _LEVELS.get(kind, POSTFIX)


class CPrinter:
    """Prints declarations, statements and expressions in C's shape; hooks for each language.

    Each expression node type is printed by one method, named in `EXPR_RULES`, and each
    statement type by one named in `STMT_RULES`: a subclass's table adds to and replaces
    its bases' (`__init_subclass__` merges them), and a rule falls back to the one it
    refines by calling it by name.  Every subexpression and statement is then one table
    lookup away from its rule, however many layers the printer has."""

    STMT_RULES: ClassVar[dict[type, str]] = {
        ast.Block: "block", ast.DeclStmt: "_c_decl_stmt", ast.ExprStmt: "_c_expr_stmt",
        ast.EmptyStmt: "_c_keyword", ast.Break: "_c_keyword", ast.Continue: "_c_keyword",
        ast.Discard: "_c_keyword", ast.Pragma: "_c_pragma", ast.StructDecl: "decl",
        ast.Return: "_c_return", ast.If: "if_stmt", ast.For: "_c_for", ast.While: "_c_while",
        ast.DoWhile: "_c_do_while", ast.Switch: "_c_switch"}
    EXPR_RULES: ClassVar[dict[type, str]] = {
        ast.Identifier: "_c_identifier", ast.Convert: "_c_convert", ast.Literal: "_c_literal",
        ast.Binary: "_c_binary", ast.Assign: "_c_assign", ast.Conditional: "_c_conditional",
        ast.Comma: "_c_comma", ast.Unary: "_c_unary", ast.Cast: "_c_cast",
        ast.Postfix: "_c_postfix", ast.Member: "_c_member", ast.Index: "_c_index",
        ast.MethodCall: "_c_method_call", ast.Call: "_c_call", ast.Construct: "_c_construct"}
    # node type -> the function of the most specific rule (built per class)
    _rules: ClassVar[dict[type, Callable[[Any, Any], str]]]
    _stmt_rules: ClassVar[dict[type, Callable[[Any, Any, int], list[str]]]]

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._rules = _rules_of(cls, "EXPR_RULES")
        cls._stmt_rules = _rules_of(cls, "STMT_RULES")

    def __init__(self, indent: str = INDENT) -> None:
        self.indent = indent

    # ------------------------------------------------------------ hooks

    def name(self, name: str) -> str:
        """A declared or referenced name as the target language spells it."""
        return name

    def type_spec(self, node: ast.TypeSpec) -> str:
        return node.name

    def attribute_lines(self, attributes: list[ast.Attribute], pad: str) -> list[str]:
        """Lines printed before a function or statement for its `[attributes]`."""
        return []

    def declarator_suffix(self, node: ast.Declarator) -> str:
        """What follows a declarator's name and dimensions, before its initializer."""
        return ""

    def var_modifiers(self, node: ast.VarDecl) -> list[str]:
        return list(node.modifiers)

    def function_head(self, node: ast.FunctionDecl) -> str:
        """Modifiers and return type of a function."""
        return " ".join([*node.modifiers, self.type_spec(node.return_type)])

    def function_suffix(self, node: ast.FunctionDecl) -> str:
        return ""

    def param(self, node: ast.Param) -> str:
        return " ".join([*node.modifiers, self.type_spec(node.type), self.name(node.name)]) \
            + self.dims(node.array_dims)

    # ------------------------------------------------------------ entry points

    def print(self, node: ast.Node) -> str:
        if isinstance(node, ast.TranslationUnit):
            return self.translation_unit(node)
        if isinstance(node, ast.Expr):
            return self.expr(node)
        if isinstance(node, ast.Stmt):
            return "\n".join(self.stmt(node, 0)) + "\n"
        return "\n".join(self.decl(node, 0)) + "\n"

    def translation_unit(self, unit: ast.TranslationUnit) -> str:
        chunks = ["\n".join(self.decl(decl, 0)) for decl in unit.decls]
        return "\n\n".join(chunks) + ("\n" if chunks else "")

    # ------------------------------------------------------------ declarations

    def decl(self, node: ast.Node, depth: int) -> list[str]:
        pad = self.indent * depth
        if isinstance(node, ast.FunctionDecl):
            return self.function(node, depth)
        if isinstance(node, ast.VarDecl):
            return [pad + self.var_decl(node) + ";"]
        if isinstance(node, ast.StructDecl):
            return self.struct(node, depth)
        if isinstance(node, ast.Pragma):
            return [node.text]
        raise TypeError(f"cannot print {type(node).__name__} as a declaration")

    def struct(self, node: ast.StructDecl, depth: int) -> list[str]:
        pad = self.indent * depth
        members = [*node.fields, *node.methods]
        return self.braced(pad + f"struct {node.name}", members, depth) + [pad + "};"]

    def braced(self, head: str, members: list[ast.Node], depth: int) -> list[str]:
        pad = self.indent * depth
        lines = [head, pad + "{"]
        for member in members:
            lines += self.decl(member, depth + 1)
        return lines

    def var_decl(self, node: ast.VarDecl) -> str:
        head = " ".join([*self.var_modifiers(node), self.type_spec(node.type)])
        return head + " " + ", ".join(self.declarator(d) for d in node.declarators)

    def dims(self, dims: list[ast.Expr | None]) -> str:
        if not dims:  # most declarators and parameters
            return ""
        return "".join(f"[{self.expr(d) if d is not None else ''}]" for d in dims)

    def declarator(self, node: ast.Declarator) -> str:
        text = self.name(node.name) + self.dims(node.array_dims) + self.declarator_suffix(node)
        if node.init is not None:
            text += " = " + self.init_value(node.init)
        return text

    def init_value(self, node: ast.Expr | ast.InitList) -> str:
        if isinstance(node, ast.InitList):
            return "{ " + ", ".join(self.init_value(i) for i in node.items) + " }"
        return self.expr(node, ASSIGN)

    def function(self, node: ast.FunctionDecl, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = self.attribute_lines(node.attributes, pad)
        params = ", ".join(self.param(p) for p in node.params)
        signature = (f"{pad}{self.function_head(node)} {self.name(node.name)}({params})"
                     f"{self.function_suffix(node)}")
        if node.body is None:
            return lines + [signature + ";"]
        return lines + [signature] + self.block(node.body, depth)

    # ------------------------------------------------------------ statements

    def block(self, node: ast.Block, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = [pad + "{"]
        for stmt in node.stmts:
            lines += self.stmt(stmt, depth + 1)
        lines.append(pad + "}")
        return lines

    def body(self, body: ast.Stmt, depth: int) -> list[str]:
        """A controlled statement: a block at the same depth, anything else indented (a
        statement a backend prints as a block of its own, such as a GLSL write through a
        matrix swizzle, too: at the same depth)."""
        if isinstance(body, ast.Block):
            return self.block(body, depth)
        lines = self.stmt(body, depth + 1)
        inner = self.indent * (depth + 1)
        if len(lines) > 1 and lines[0] == inner + "{" and lines[-1] == inner + "}":
            size = len(self.indent)
            return [line[size:] if line.startswith(self.indent) else line for line in lines]
        return lines

    def for_init(self, init: ast.VarDecl | ast.Expr | None) -> str:
        if isinstance(init, ast.VarDecl):
            return self.var_decl(init)
        return self.expr(init) if init is not None else ""

    def stmt(self, node: ast.Stmt, depth: int) -> list[str]:
        """`node`'s lines, printed by its statement type's rule (`STMT_RULES`)."""
        rule = self._stmt_rules.get(node.__class__)
        if rule is None:
            raise TypeError(f"cannot print {type(node).__name__} as a statement")
        return rule(self, node, depth)

    def _c_decl_stmt(self, node: ast.DeclStmt, depth: int) -> list[str]:
        return [self.indent * depth + self.var_decl(node.decl) + ";"]

    def _c_expr_stmt(self, node: ast.ExprStmt, depth: int) -> list[str]:
        return [self.indent * depth + self.expr(node.expr) + ";"]

    def _c_keyword(self, node: ast.Stmt, depth: int) -> list[str]:
        """`;`, `break;`, `continue;`, `discard;`."""
        return [self.indent * depth + _KEYWORDS[node.__class__]]

    def _c_pragma(self, node: ast.Pragma, depth: int) -> list[str]:
        return [node.text]

    def _c_return(self, node: ast.Return, depth: int) -> list[str]:
        pad = self.indent * depth
        return [pad + ("return;" if node.value is None else f"return {self.expr(node.value)};")]

    def _c_for(self, node: ast.For, depth: int) -> list[str]:
        pad = self.indent * depth
        attributes = self.attribute_lines(node.attributes, pad)
        cond = self.expr(node.cond) if node.cond is not None else ""
        step = self.expr(node.step) if node.step is not None else ""
        head = f"{pad}for ({self.for_init(node.init)}; {cond}; {step})".replace("; )", ";)")
        return attributes + [head] + self.body(node.body, depth)

    def _c_while(self, node: ast.While, depth: int) -> list[str]:
        pad = self.indent * depth
        attributes = self.attribute_lines(node.attributes, pad)
        return attributes + [f"{pad}while ({self.expr(node.cond)})"] + self.body(node.body, depth)

    def _c_do_while(self, node: ast.DoWhile, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = self.attribute_lines(node.attributes, pad) + [pad + "do"] + \
            self.body(node.body, depth)
        return lines + [f"{pad}while ({self.expr(node.cond)});"]

    def _c_switch(self, node: ast.Switch, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = self.attribute_lines(node.attributes, pad) + \
            [f"{pad}switch ({self.expr(node.expr)})", pad + "{"]
        for case in node.cases:
            for label in case.labels:
                text = "default:" if label is None else f"case {self.expr(label)}:"
                lines.append(pad + self.indent + text)
            for stmt in case.body:
                lines += self.stmt(stmt, depth + 2)
        return lines + [pad + "}"]

    def if_stmt(self, node: ast.If, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = self.attribute_lines(node.attributes, pad)
        lines += [f"{pad}if ({self.expr(node.cond)})"] + self.body(node.then, depth)
        else_ = node.else_
        if else_ is None:
            return lines
        if isinstance(else_, ast.If) and not self.attribute_lines(else_.attributes, ""):
            nested = self.if_stmt(else_, depth)
            return lines + [pad + "else " + nested[0].lstrip()] + nested[1:]
        return lines + [pad + "else"] + self.body(else_, depth)

    # ------------------------------------------------------------ expressions

    def expr(self, node: ast.Expr, minimum: int = COMMA) -> str:
        """Print `node`, parenthesised if its level binds looser than `minimum`."""
        kind = node.__class__
        rule = self._rules.get(kind)
        if rule is None:
            raise TypeError(f"cannot print {type(node).__name__} as an expression")
        text = rule(self, node)
        if minimum == COMMA:  # a statement's expression, an index, a condition
            return text
        if minimum == ASSIGN:  # an argument or initializer: only a comma binds looser,
            # also one under an implicit conversion (printed bare)
            if kind is ast.Comma or (kind is ast.Convert and level(node) < ASSIGN):
                return f"({text})"
            return text
        bound = _LEVELS.get(kind)  # `level` inline for the node types with one level
        if bound is None:
            bound = level(node)
        return f"({text})" if bound < minimum else text

    def _expr(self, node: ast.Expr) -> str:
        """`node` printed by its rule, without parentheses."""
        rule = self._rules.get(node.__class__)
        if rule is None:
            raise TypeError(f"cannot print {type(node).__name__} as an expression")
        return rule(self, node)

    def _c_identifier(self, node: ast.Identifier) -> str:
        return self.name(node.name)

    def _c_convert(self, node: ast.Convert) -> str:
        return self._expr(node.operand)

    def _c_literal(self, node: ast.Literal) -> str:
        return node.text

    def _c_binary(self, node: ast.Binary) -> str:
        op_level = BINARY_BASE + BINARY_PRECEDENCE[node.op]
        return (f"{self.expr(node.left, op_level)} {node.op} "
                f"{self.expr(node.right, op_level + 1)}")

    def _c_assign(self, node: ast.Assign) -> str:
        return f"{self.expr(node.target, UNARY)} {node.op} {self.expr(node.value, ASSIGN)}"

    def _c_conditional(self, node: ast.Conditional) -> str:
        return (f"{self.expr(node.cond, CONDITIONAL + 1)} ? {self.expr(node.then, ASSIGN)}"
                f" : {self.expr(node.else_, CONDITIONAL)}")

    def _c_comma(self, node: ast.Comma) -> str:
        return ", ".join(self.expr(e, ASSIGN) for e in node.exprs)

    def _c_unary(self, node: ast.Unary) -> str:
        operand = self.expr(node.operand, UNARY)
        # Keep `- -x` and `+ ++x` from fusing into `--x` / `+++x`.
        if operand[:1] in "+-" and node.op[-1] in "+-":
            return f"{node.op} {operand}"
        return node.op + operand

    def _c_cast(self, node: ast.Cast) -> str:
        return f"({self.type_spec(node.type)}{self.dims(node.array_dims)})" + \
            self.expr(node.operand, UNARY)

    def _c_postfix(self, node: ast.Postfix) -> str:
        return self.object(node.operand) + node.op

    def _c_member(self, node: ast.Member) -> str:
        return f"{self.object(node.object)}.{node.name}"

    def _c_index(self, node: ast.Index) -> str:
        return f"{self.object(node.object)}[{self.expr(node.index)}]"

    def _c_method_call(self, node: ast.MethodCall) -> str:
        return f"{self.object(node.object)}.{node.method}({self.args(node.args)})"

    def _c_call(self, node: ast.Call) -> str:
        return f"{self.name(node.name)}({self.args(node.args)})"

    def _c_construct(self, node: ast.Construct) -> str:
        return f"{self.type_spec(node.type)}({self.args(node.args)})"

    def object(self, node: ast.Expr) -> str:
        """The left of `.`, `[]`, `++`: a literal needs parentheses (`(1.0).xxx`)."""
        if isinstance(node, ast.Literal):
            return f"({node.text})"
        return self.expr(node, POSTFIX)

    def args(self, args: list[ast.Expr]) -> str:
        return ", ".join(self.expr(a, ASSIGN) for a in args)


def _rules_of(cls: type, table: str) -> dict[type, Callable[..., Any]]:
    """The rule table `table` of `cls` and its bases merged (a subclass's entry replaces its
    base's), each name resolved on `cls`: a subclass overriding a rule's method is not
    bypassed."""
    names: dict[type, str] = {}
    for klass in reversed(cls.__mro__):
        names.update(klass.__dict__.get(table, {}))
    return {kind: getattr(cls, name) for kind, name in names.items()}


_KEYWORDS = {ast.EmptyStmt: ";", ast.Break: "break;", ast.Continue: "continue;",
             ast.Discard: "discard;"}

CPrinter._rules = _rules_of(CPrinter, "EXPR_RULES")
CPrinter._stmt_rules = _rules_of(CPrinter, "STMT_RULES")
