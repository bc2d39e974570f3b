"""What a stage may not do, decided from the call graph alone (no pass, no glslang).

The vertex stage runs `vtxFunc` and everything it calls (the domain stage, when the
surface tessellates), the hull stage `tessFunc`; operations that need pixel quads
(derivatives, implicit-LOD sampling) or a pixel to kill (`discard`, `clip`) are errors
there, at the operation, with the chain of calls from the entry that reaches it.
`check` and `build` report the same diagnostic.
"""

from __future__ import annotations

from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol
from shadergen.util.diagnostics import Diagnostic, Note

# Operations that need pixel quads (derivatives) or a pixel to kill.
PIXEL_ONLY_CALLS = frozenset({
    "ddx", "ddy", "ddx_coarse", "ddy_coarse", "ddx_fine", "ddy_fine", "fwidth", "clip",
    "EvaluateAttributeAtCentroid", "EvaluateAttributeAtSample", "EvaluateAttributeSnapped",
    "GetRenderTargetSampleCount", "GetRenderTargetSamplePosition",
})
PIXEL_ONLY_METHODS = frozenset({"Sample", "SampleBias", "SampleCmp", "CalculateLevelOfDetail",
                                "CalculateLevelOfDetailUnclamped"})


def pixel_only_in(decl: ast.FunctionDecl, model: SemanticModel) -> list[tuple[ast.Node, str]]:
    """The pixel-only operations in one function's body, with their spelling."""
    found: list[tuple[ast.Node, str]] = []
    for node in ast.walk(decl):
        if isinstance(node, ast.Discard):
            found.append((node, "discard"))
        elif isinstance(node, ast.Call) and node.name in PIXEL_ONLY_CALLS and \
                model.symbols.get(id(node)) is None:
            found.append((node, f"{node.name}()"))
        elif isinstance(node, ast.MethodCall) and node.method in PIXEL_ONLY_METHODS and \
                isinstance(model.type_of(node.object), T.ResourceType):
            found.append((node, f".{node.method}()"))
    return found


# the entry functions that run outside the pixel stage, and the shader each runs in
NON_PIXEL_ENTRIES = {"vtxFunc": "vertex", "tessFunc": "hull"}


def pixel_only_message(spelling: str, chain: str = "", root: str = "vtxFunc") -> str:
    """`chain`: the functions from the entry `root` to the one holding the operation."""
    through = f" (through {chain})" if chain else ""
    return (f"'{spelling}' needs a pixel shader (derivatives or a pixel to kill) but {root} "
            f"reaches it{through}; in a {NON_PIXEL_ENTRIES[root]} shader use SampleLevel or "
            "SampleGrad")


def _calls(decl: ast.FunctionDecl, model: SemanticModel) -> list[tuple[ast.Node, ast.FunctionDecl]]:
    out = []
    for node in ast.walk(decl):
        if isinstance(node, ast.Call | ast.MethodCall):
            symbol = model.symbols.get(id(node))
            if isinstance(symbol, FunctionSymbol) and symbol.decl.body is not None:
                out.append((node, symbol.decl))
    return out


def check_vertex_stage(unit: ast.TranslationUnit, model: SemanticModel) -> list[Diagnostic]:
    """Pixel-only operations `vtxFunc` or `tessFunc` reaches, with the calls reaching them."""
    return [d for name in NON_PIXEL_ENTRIES for d in _check_entry(unit, model, name)]


def _check_entry(unit: ast.TranslationUnit, model: SemanticModel,
                 name: str) -> list[Diagnostic]:
    root = next((d for d in unit.decls if isinstance(d, ast.FunctionDecl) and
                 d.name == name and d.body is not None), None)
    if root is None:
        return []
    # breadth first: each function with the shortest chain of call sites reaching it
    chains: dict[int, list[tuple[ast.Node, ast.FunctionDecl]]] = {id(root): []}
    order = [root]
    for decl in order:
        for call, callee in _calls(decl, model):
            if id(callee) not in chains:
                chains[id(callee)] = [*chains[id(decl)], (call, callee)]
                order.append(callee)
    problems = []
    for decl in order:
        chain = chains[id(decl)]
        names = " \u2192 ".join([name, *(callee.name for _, callee in chain)])
        for node, spelling in pixel_only_in(decl, model):
            notes = [Note(f"'{callee.name}' is called here", call.span.begin
                          if call.span is not None else None) for call, callee in chain]
            problems.append(Diagnostic.error(
                pixel_only_message(spelling, names if chain else "", name), node.span, notes))
    return problems
