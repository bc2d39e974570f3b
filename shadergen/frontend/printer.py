"""AST → HLSL text.

Declaration order, names and literal spellings are kept exactly, so that a
compiler sees the same program: glslang produces the same SPIR-V (after
`spirv-opt --strip-debug`) for the printed text as for the original.  The
statement and expression shapes are the C-like core's (`c_printer`); this
module adds what only HLSL has: semantics, registers, packoffsets, attributes,
annotations, typedefs, cbuffers and the surface dialect's blocks.
"""

from __future__ import annotations

from shadergen.frontend import ast
from shadergen.frontend.c_printer import ASSIGN, INDENT, CPrinter

__all__ = ["INDENT", "HlslPrinter", "print_hlsl"]


class HlslPrinter(CPrinter):
    """Prints a tree (a whole translation unit, or any declaration, statement or expression)."""

    # ------------------------------------------------------------ declarations

    def decl(self, node: ast.Node, depth: int) -> list[str]:
        pad = self.indent * depth
        if isinstance(node, ast.TypedefDecl):
            head = " ".join([*node.modifiers, self.type_spec(node.type)])
            names = ", ".join(self.declarator(d) for d in node.declarators)
            return [f"{pad}typedef {head} {names};"]
        if isinstance(node, ast.BufferDecl):
            head = self._attribute_prefix(node.attributes) + f"{node.kind} {node.name}"
            if node.register is not None:
                head += " : " + self.qualifier(node.register)
            return self.braced(pad + head, node.members, depth) + [pad + "};"]
        if isinstance(node, ast.RenderTypeBlock):
            body = [f"{pad}{self.indent}{item};" for item in node.items]
            return [pad + "RenderType", pad + "{", *body, pad + "};"]
        if isinstance(node, ast.TessellationBlock):
            body = [f"{pad}{self.indent}{s.key} = {s.value};" for s in node.settings]
            return [pad + "Tessellation", pad + "{", *body, pad + "};"]
        if isinstance(node, ast.KeywordsBlock):
            body = [f"{pad}{self.indent}{' '.join(names)};" for names in node.sets]
            return [pad + "Keywords", pad + "{", *body, pad + "};"]
        if isinstance(node, ast.ShaderConstantBlock | ast.TextureResourceBlock):
            keyword = ("ShaderConstant" if isinstance(node, ast.ShaderConstantBlock)
                       else "TextureResource")
            return self.braced(pad + keyword, node.members, depth) + [pad + "};"]
        return super().decl(node, depth)

    def _attribute_prefix(self, attributes: list[ast.Attribute]) -> str:
        return "".join(self.attribute(a) + " " for a in attributes)

    def var_decl(self, node: ast.VarDecl) -> str:
        return self._attribute_prefix(node.attributes) + super().var_decl(node)

    def type_spec(self, node: ast.TypeSpec) -> str:
        if not node.args:
            return node.name
        parts = []
        for index, arg in enumerate(node.args):
            text = str(arg) if isinstance(arg, int) else self.type_spec(arg)
            modifiers = node.arg_modifiers[index] if index < len(node.arg_modifiers) else []
            parts.append(" ".join([*modifiers, text]))
        return f"{node.name}<{', '.join(parts)}>"

    def qualifier(self, node: ast.Semantic | ast.Register | ast.PackOffset) -> str:
        if isinstance(node, ast.Semantic):
            return node.name
        if isinstance(node, ast.Register):
            return f"register({', '.join(node.parts)})"
        component = f".{node.component}" if node.component else ""
        return f"packoffset({node.register}{component})"

    def qualifiers(self, qualifiers: list) -> str:
        return "".join(" : " + self.qualifier(q) for q in qualifiers)

    def declarator_suffix(self, node: ast.Declarator) -> str:
        text = ""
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
        return text

    def function_suffix(self, node: ast.FunctionDecl) -> str:
        return self.qualifiers(node.qualifiers)

    def param(self, node: ast.Param) -> str:
        text = self._attribute_prefix(node.attributes) + " ".join(
            [*node.modifiers, self.type_spec(node.type), node.name])
        text += self.dims(node.array_dims) + self.qualifiers(node.qualifiers)
        if node.default is not None:
            text += " = " + self.init_value(node.default)
        return text

    STMT_RULES = {ast.ExprStmt: "_hlsl_expr_stmt"}

    def _hlsl_expr_stmt(self, node: ast.ExprStmt, depth: int) -> list[str]:
        # `int(3);` would read as a declaration to glslang's HLSL parser: keep it an
        # expression with the parentheses the source had.
        if isinstance(_leftmost(node.expr), ast.Construct):
            return [self.indent * depth + f"({self.expr(node.expr)});"]
        return self._c_expr_stmt(node, depth)

    def attribute(self, node: ast.Attribute) -> str:
        text = node.name
        if node.args is not None:
            text += f"({', '.join(self.expr(a, ASSIGN) for a in node.args)})"
        return f"[[{text}]]" if "::" in node.name else f"[{text}]"

    def attribute_lines(self, attributes: list[ast.Attribute], pad: str) -> list[str]:
        return [pad + self.attribute(a) for a in attributes]


def _leftmost(expr: ast.Expr) -> ast.Expr:
    """The expression a printed `expr` starts with."""
    while True:
        if isinstance(expr, ast.Binary | ast.Conditional):
            expr = expr.left if isinstance(expr, ast.Binary) else expr.cond
        elif isinstance(expr, ast.Assign):
            expr = expr.target
        elif isinstance(expr, ast.Comma):
            expr = expr.exprs[0]
        elif isinstance(expr, ast.Postfix | ast.Convert):
            expr = expr.operand
        elif isinstance(expr, ast.Member | ast.Index | ast.MethodCall):
            expr = expr.object
        else:
            return expr


def print_hlsl(node: ast.Node) -> str:
    """HLSL text for a tree or any node of one."""
    return HlslPrinter().print(node)
