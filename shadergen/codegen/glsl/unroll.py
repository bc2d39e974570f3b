"""Counted loops the GLSL target unrolls: HLSL's texel offsets may follow a loop counter
(`Sample(s, uv, int2(x, y))` in `for (int x = -1; x <= 1; x++)`), since fxc unrolls such
loops; GLSL wants a constant expression there, so the translator prints the body once
per value, the counter a `const` in each copy (what fxc does).

`counted(loop)` recognises `for (int|uint v = A; v <op> B; v++ | v-- | v += C | v -= C)`
with integer constants (literals, `const` integers and integer arithmetic of them, as
`static const int BEGIN = SIZE / -2;`), a body that neither writes `v` nor breaks or
continues, and at most `LIMIT` iterations, and returns the counter's name, type and values.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass

from shadergen.frontend import ast
from shadergen.frontend.literals import int_value
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import Symbol

LIMIT = 64
_COMPARE = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
            "!=": operator.ne}
# HLSL's integer arithmetic on constants: division and remainder truncate toward zero
_ARITHMETIC = {"+": operator.add, "-": operator.sub, "*": operator.mul,
               "/": lambda a, b: abs(a) // abs(b) * (1 if (a < 0) == (b < 0) else -1),
               "%": lambda a, b: abs(a) % abs(b) * (1 if a >= 0 else -1)}


@dataclass(frozen=True)
class Counted:
    name: str
    type: str  # int or uint
    values: list[int]


def counted(loop: ast.For, model: SemanticModel | None = None) -> Counted | None:
    """The loop's counter and values, if it is a counted loop; `model` resolves the names
    of constants in its bounds."""
    init = loop.init
    if not isinstance(init, ast.VarDecl) or len(init.declarators) != 1 or \
            init.type.name not in ("int", "uint") or init.type.args:
        return None
    declarator = init.declarators[0]
    name, start = declarator.name, _integer(declarator.init, model)
    cond, step = loop.cond, _step(loop.step, name)
    if start is None or step is None or not isinstance(cond, ast.Binary) or \
            cond.op not in _COMPARE or not _names(cond.left, name):
        return None
    bound = _integer(cond.right, model)
    if bound is None or _writes_or_jumps(loop.body, name):
        return None
    values, value = [], start
    while _COMPARE[cond.op](value, bound):
        values.append(value)
        value += step
        if len(values) > LIMIT:
            return None
    return Counted(name, init.type.name, values)


def _bare(node: ast.Node | None) -> ast.Node | None:
    while isinstance(node, ast.Convert):
        node = node.operand
    return node


def _names(node: ast.Node | None, name: str) -> bool:
    node = _bare(node)
    return isinstance(node, ast.Identifier) and node.name == name


def _integer(node: ast.Node | None, model: SemanticModel | None = None) -> int | None:
    node = _bare(node)
    if isinstance(node, ast.Unary) and node.op in ("-", "+"):
        value = _integer(node.operand, model)
        return None if value is None else (-value if node.op == "-" else value)
    if isinstance(node, ast.Binary) and node.op in _ARITHMETIC:
        left, right = _integer(node.left, model), _integer(node.right, model)
        if left is None or right is None or node.op in "/%" and right == 0:
            return None
        return _ARITHMETIC[node.op](left, right)
    if isinstance(node, ast.Identifier) and model is not None:
        symbol = model.symbols.get(id(node))
        if isinstance(symbol, Symbol) and symbol.const and symbol.type.spelling() in (
                "int", "uint") and isinstance(symbol.node, ast.Declarator):
            return _integer(symbol.node.init, model)
        return None
    if isinstance(node, ast.Literal) and node.kind == "int":
        try:
            return int_value(node.text)
        except ValueError:
            return None
    return None


def _step(node: ast.Expr | None, name: str) -> int | None:
    node = _bare(node)
    if isinstance(node, ast.Postfix | ast.Unary) and node.op in ("++", "--") and \
            _names(node.operand, name):
        return 1 if node.op == "++" else -1
    if isinstance(node, ast.Assign) and node.op in ("+=", "-=") and _names(node.target, name):
        amount = _integer(node.value)
        if amount:
            return amount if node.op == "+=" else -amount
    return None


def _writes_or_jumps(body: ast.Stmt, name: str) -> bool:
    for node in ast.walk(body):
        if isinstance(node, ast.Break | ast.Continue):
            return True
        target = node.target if isinstance(node, ast.Assign) else \
            node.operand if isinstance(node, ast.Postfix) or isinstance(
                node, ast.Unary) and node.op in ("++", "--") else None
        if target is not None and _names(target, name):
            return True
    return False
