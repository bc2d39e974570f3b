"""AST → HLSL text.

Declaration order, names and literal spellings are kept exactly, so that a
compiler sees the same program: glslang produces the same SPIR-V (after
`spirv-opt --strip-debug`) for the printed text as for the original.
Parentheses are printed where C precedence needs them, and only there.
"""

from __future__ import annotations

from shadergen.frontend import ast
from shadergen.frontend.ast_builder import BINARY_PRECEDENCE

INDENT = "    "

# Expression precedence levels used for parenthesisation (higher binds tighter).
_COMMA, _ASSIGN, _CONDITIONAL = 0, 1, 2
_BINARY_BASE = 2  # a binary operator's level is _BINARY_BASE + BINARY_PRECEDENCE[op]
_UNARY = 20
_POSTFIX = 21
_PRIMARY = 22


def _level(expr: ast.Expr) -> int:
    if isinstance(expr, ast.Comma):
        return _COMMA
    if isinstance(expr, ast.Assign):
        return _ASSIGN
    if isinstance(expr, ast.Conditional):
        return _CONDITIONAL
    if isinstance(expr, ast.Binary):
        return _BINARY_BASE + BINARY_PRECEDENCE[expr.op]
    if isinstance(expr, ast.Unary | ast.Cast):
        return _UNARY
    if isinstance(expr, ast.Literal | ast.Identifier):
        return _PRIMARY
    if isinstance(expr, ast.Convert):
        return _level(expr.operand)
    return _POSTFIX


class HlslPrinter:
    """Prints a tree (a whole translation unit, or any declaration, statement or expression)."""

    def __init__(self, indent: str = INDENT) -> None:
        self.indent = indent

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
            members = [*node.fields, *node.methods]
            return self._braced(pad + f"struct {node.name}", members, depth) + [pad + "};"]
        if isinstance(node, ast.TypedefDecl):
            head = " ".join([*node.modifiers, self.type_spec(node.type)])
            names = ", ".join(self.declarator(d) for d in node.declarators)
            return [f"{pad}typedef {head} {names};"]
        if isinstance(node, ast.BufferDecl):
            head = self._attribute_prefix(node.attributes) + f"{node.kind} {node.name}"
            if node.register is not None:
                head += " : " + self.qualifier(node.register)
            return self._braced(pad + head, node.members, depth) + [pad + "};"]
        if isinstance(node, ast.Pragma):
            return [node.text]
        if isinstance(node, ast.RenderTypeBlock):
            body = [f"{pad}{self.indent}{item};" for item in node.items]
            return [pad + "RenderType", pad + "{", *body, pad + "};"]
        if isinstance(node, ast.ShaderConstantBlock | ast.TextureResourceBlock):
            keyword = ("ShaderConstant" if isinstance(node, ast.ShaderConstantBlock)
                       else "TextureResource")
            return self._braced(pad + keyword, node.members, depth) + [pad + "};"]
        raise TypeError(f"cannot print {type(node).__name__} as a declaration")

    def _braced(self, head: str, members: list[ast.Node], depth: int) -> list[str]:
        pad = self.indent * depth
        lines = [head, pad + "{"]
        for member in members:
            lines += self.decl(member, depth + 1)
        return lines

    def _attribute_prefix(self, attributes: list[ast.Attribute]) -> str:
        return "".join(self.attribute(a) + " " for a in attributes)

    def var_decl(self, node: ast.VarDecl) -> str:
        head = self._attribute_prefix(node.attributes) + " ".join(
            [*node.modifiers, self.type_spec(node.type)])
        return head + " " + ", ".join(self.declarator(d) for d in node.declarators)

    def type_spec(self, node: ast.TypeSpec) -> str:
        if not node.args:
            return node.name
        parts = []
        for index, arg in enumerate(node.args):
            text = str(arg) if isinstance(arg, int) else self.type_spec(arg)
            modifiers = node.arg_modifiers[index] if index < len(node.arg_modifiers) else []
            parts.append(" ".join([*modifiers, text]))
        return f"{node.name}<{', '.join(parts)}>"

    def dims(self, dims: list[ast.Expr | None]) -> str:
        return "".join(f"[{self.expr(d) if d is not None else ''}]" for d in dims)

    def qualifier(self, node: ast.Semantic | ast.Register | ast.PackOffset) -> str:
        if isinstance(node, ast.Semantic):
            return node.name
        if isinstance(node, ast.Register):
            return f"register({', '.join(node.parts)})"
        component = f".{node.component}" if node.component else ""
        return f"packoffset({node.register}{component})"

    def qualifiers(self, qualifiers: list) -> str:
        return "".join(" : " + self.qualifier(q) for q in qualifiers)

    def declarator(self, node: ast.Declarator) -> str:
        text = node.name + self.dims(node.array_dims)
        if node.sampler_state is not None:
            entries = "".join(f" {e.name} = {self.init_value(e.value)};"
                              for e in node.sampler_state)
            text += f" {{{entries} }}"
        text += self.qualifiers(node.qualifiers)
        if node.annotations is not None:
            entries = " ".join(
                f"{self.type_spec(a.type)} {a.name} = {self.init_value(a.value)};"
                for a in node.annotations)
            text += f" <{entries}>" if entries else " <>"
        if node.init is not None:
            text += " = " + self.init_value(node.init)
        return text

    def init_value(self, node: ast.Expr | ast.InitList) -> str:
        if isinstance(node, ast.InitList):
            return "{ " + ", ".join(self.init_value(i) for i in node.items) + " }"
        return self.expr(node, _ASSIGN)

    def function(self, node: ast.FunctionDecl, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = [pad + self.attribute(a) for a in node.attributes]
        params = ", ".join(self.param(p) for p in node.params)
        head = " ".join([*node.modifiers, self.type_spec(node.return_type)])
        signature = f"{pad}{head} {node.name}({params}){self.qualifiers(node.qualifiers)}"
        if node.body is None:
            return lines + [signature + ";"]
        return lines + [signature] + self.block(node.body, depth)

    def param(self, node: ast.Param) -> str:
        text = self._attribute_prefix(node.attributes) + " ".join(
            [*node.modifiers, self.type_spec(node.type), node.name])
        text += self.dims(node.array_dims) + self.qualifiers(node.qualifiers)
        if node.default is not None:
            text += " = " + self.init_value(node.default)
        return text

    def attribute(self, node: ast.Attribute) -> str:
        text = node.name
        if node.args is not None:
            text += f"({', '.join(self.expr(a, _ASSIGN) for a in node.args)})"
        return f"[[{text}]]" if "::" in node.name else f"[{text}]"

    # ------------------------------------------------------------ statements

    def block(self, node: ast.Block, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = [pad + "{"]
        for stmt in node.stmts:
            lines += self.stmt(stmt, depth + 1)
        lines.append(pad + "}")
        return lines

    def _attributes(self, attributes: list[ast.Attribute], pad: str) -> list[str]:
        return [pad + self.attribute(a) for a in attributes]

    def _body(self, body: ast.Stmt, depth: int) -> list[str]:
        """A controlled statement: a block at the same depth, anything else indented."""
        if isinstance(body, ast.Block):
            return self.block(body, depth)
        return self.stmt(body, depth + 1)

    def stmt(self, node: ast.Stmt, depth: int) -> list[str]:
        pad = self.indent * depth
        if isinstance(node, ast.Block):
            return self.block(node, depth)
        if isinstance(node, ast.DeclStmt):
            return [pad + self.var_decl(node.decl) + ";"]
        if isinstance(node, ast.ExprStmt):
            return [pad + self.expr(node.expr) + ";"]
        if isinstance(node, ast.EmptyStmt):
            return [pad + ";"]
        if isinstance(node, ast.Pragma):
            return [node.text]
        if isinstance(node, ast.StructDecl):
            return self.decl(node, depth)
        if isinstance(node, ast.Return):
            return [pad + ("return;" if node.value is None else f"return {self.expr(node.value)};")]
        if isinstance(node, ast.Break):
            return [pad + "break;"]
        if isinstance(node, ast.Continue):
            return [pad + "continue;"]
        if isinstance(node, ast.Discard):
            return [pad + "discard;"]
        if isinstance(node, ast.If):
            return self.if_stmt(node, depth)
        if isinstance(node, ast.For):
            init = ""
            if isinstance(node.init, ast.VarDecl):
                init = self.var_decl(node.init)
            elif node.init is not None:
                init = self.expr(node.init)
            cond = self.expr(node.cond) if node.cond is not None else ""
            step = self.expr(node.step) if node.step is not None else ""
            head = f"{pad}for ({init}; {cond}; {step})".replace("; )", ";)")
            return self._attributes(node.attributes, pad) + [head] + self._body(node.body, depth)
        if isinstance(node, ast.While):
            head = f"{pad}while ({self.expr(node.cond)})"
            return self._attributes(node.attributes, pad) + [head] + self._body(node.body, depth)
        if isinstance(node, ast.DoWhile):
            lines = self._attributes(node.attributes, pad) + [pad + "do"]
            lines += self._body(node.body, depth)
            return lines + [f"{pad}while ({self.expr(node.cond)});"]
        if isinstance(node, ast.Switch):
            lines = self._attributes(node.attributes, pad)
            lines += [f"{pad}switch ({self.expr(node.expr)})", pad + "{"]
            for case in node.cases:
                for label in case.labels:
                    text = "default:" if label is None else f"case {self.expr(label)}:"
                    lines.append(pad + self.indent + text)
                for stmt in case.body:
                    lines += self.stmt(stmt, depth + 2)
            return lines + [pad + "}"]
        raise TypeError(f"cannot print {type(node).__name__} as a statement")

    def if_stmt(self, node: ast.If, depth: int) -> list[str]:
        pad = self.indent * depth
        lines = self._attributes(node.attributes, pad)
        lines += [f"{pad}if ({self.expr(node.cond)})"] + self._body(node.then, depth)
        else_ = node.else_
        if else_ is None:
            return lines
        if isinstance(else_, ast.If) and not else_.attributes:
            nested = self.if_stmt(else_, depth)
            return lines + [pad + "else " + nested[0].lstrip()] + nested[1:]
        return lines + [pad + "else"] + self._body(else_, depth)

    # ------------------------------------------------------------ expressions

    def expr(self, node: ast.Expr, minimum: int = _COMMA) -> str:
        """Print `node`, parenthesised if its level binds looser than `minimum`."""
        text = self._expr(node)
        return f"({text})" if _level(node) < minimum else text

    def _expr(self, node: ast.Expr) -> str:
        if isinstance(node, ast.Identifier):
            return node.name
        if isinstance(node, ast.Convert):
            return self._expr(node.operand)
        if isinstance(node, ast.Literal):
            return node.text
        if isinstance(node, ast.Binary):
            level = _BINARY_BASE + BINARY_PRECEDENCE[node.op]
            return f"{self.expr(node.left, level)} {node.op} {self.expr(node.right, level + 1)}"
        if isinstance(node, ast.Assign):
            return f"{self.expr(node.target, _UNARY)} {node.op} {self.expr(node.value, _ASSIGN)}"
        if isinstance(node, ast.Conditional):
            return (f"{self.expr(node.cond, _CONDITIONAL + 1)} ? {self.expr(node.then, _ASSIGN)}"
                    f" : {self.expr(node.else_, _CONDITIONAL)}")
        if isinstance(node, ast.Comma):
            return ", ".join(self.expr(e, _ASSIGN) for e in node.exprs)
        if isinstance(node, ast.Unary):
            operand = self.expr(node.operand, _UNARY)
            # Keep `- -x` and `+ ++x` from fusing into `--x` / `+++x`.
            if operand[:1] in "+-" and node.op[-1] in "+-":
                return f"{node.op} {operand}"
            return node.op + operand
        if isinstance(node, ast.Cast):
            return f"({self.type_spec(node.type)}{self.dims(node.array_dims)})" + \
                self.expr(node.operand, _UNARY)
        if isinstance(node, ast.Postfix):
            return self._object(node.operand) + node.op
        if isinstance(node, ast.Member):
            return f"{self._object(node.object)}.{node.name}"
        if isinstance(node, ast.Index):
            return f"{self._object(node.object)}[{self.expr(node.index)}]"
        if isinstance(node, ast.MethodCall):
            return f"{self._object(node.object)}.{node.method}({self._args(node.args)})"
        if isinstance(node, ast.Call):
            return f"{node.name}({self._args(node.args)})"
        if isinstance(node, ast.Construct):
            return f"{self.type_spec(node.type)}({self._args(node.args)})"
        raise TypeError(f"cannot print {type(node).__name__} as an expression")

    def _object(self, node: ast.Expr) -> str:
        """The left of `.`, `[]`, `++`: a literal needs parentheses (`(1.0).xxx`)."""
        if isinstance(node, ast.Literal):
            return f"({node.text})"
        return self.expr(node, _POSTFIX)

    def _args(self, args: list[ast.Expr]) -> str:
        return ", ".join(self.expr(a, _ASSIGN) for a in args)


def print_hlsl(node: ast.Node) -> str:
    """HLSL text for a tree or any node of one."""
    return HlslPrinter().print(node)
