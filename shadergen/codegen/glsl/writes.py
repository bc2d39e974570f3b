"""Which variables a function body writes: what a GLSL form that reads a variable
elsewhere than HLSL did (a local texture's global, a static local kept as a plain one)
must know is never written."""

from __future__ import annotations

from shadergen.frontend import ast
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol


def written_in(body: ast.Block, watched: set[int], model: SemanticModel) -> str | None:
    """The name of a watched variable `body` assigns, increments or passes to an `out`
    or `inout` parameter, if any."""
    for node in ast.walk(body):
        targets: list[ast.Expr] = []
        if isinstance(node, ast.Assign):
            targets.append(node.target)
        elif isinstance(node, ast.Postfix) or isinstance(node, ast.Unary) and \
                node.op in ("++", "--"):
            targets.append(node.operand)
        elif isinstance(node, ast.Call | ast.MethodCall):
            targets += written_arguments(node, model)
        for target in targets:
            while isinstance(target, ast.Index | ast.Member):
                target = target.object
            symbol = model.symbols.get(id(target)) if isinstance(
                target, ast.Identifier) else None
            if symbol is not None and id(symbol) in watched:
                return target.name
    return None


def written_arguments(call: ast.Call | ast.MethodCall, model: SemanticModel) -> list[ast.Expr]:
    """What a call may write: the arguments of its `out` and `inout` parameters (a user
    function's, or an intrinsic's or method's: `GetDimensions(w, h)`, `InterlockedAdd(x, 1,
    old)`), and the object of a member function."""
    callee = model.symbols.get(id(call))
    if isinstance(callee, FunctionSymbol):
        written = [arg for param, arg in zip(callee.decl.params, call.args, strict=False)
                   if "out" in param.modifiers or "inout" in param.modifiers]
        return written + ([call.object] if isinstance(call, ast.MethodCall) else [])
    overload = model.overloads.get(id(call))
    if overload is None:
        return []
    return [call.args[i] for i in (*overload.out_params, *overload.inout_params)
            if i < len(call.args)]
