"""Local texture variables (`Texture2D t = g_shadowMaps[i];`) as other names of a global.

GLSL has no sampler locals (a combined sampler is a uniform), and fxc only compiles a
local texture it can resolve statically to one of the program's textures.  So a local
texture is no GLSL declaration: each use reads the global texture (or texture array
element) it was initialised with, the index expression printed where it is used.  That
is the same texture only while nothing writes the local or a variable of the index
after the declaration (an assignment, `++`, an `out` argument of a function, intrinsic or
method) and no inner block declares another variable of an index's name, which is checked
over the whole function (conservatively: any such write or declaration anywhere in it
refuses the alias).
"""

from __future__ import annotations

from shadergen.codegen.glsl.printer import GlslError
from shadergen.codegen.glsl.writes import written_in
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import Symbol


def is_local_texture(decl: ast.VarDecl, model: SemanticModel) -> bool:
    """Whether `decl` declares sampled textures (a statement's declaration is a local)."""
    symbols = model.symbols
    for declarator in decl.declarators:  # (a loop: asked for every local declaration)
        symbol = symbols.get(id(declarator))
        if not (isinstance(symbol, Symbol) and isinstance(symbol.type, T.ResourceType) and
                symbol.type.kind.startswith("Texture")):
            return False
    return bool(decl.declarators)


def texture_aliases(decl: ast.VarDecl, body: ast.Block | None,
                    model: SemanticModel) -> dict[int, ast.Expr]:
    """id(declarator) -> the global texture expression each local of `decl` stands for;
    a GlslError names a local that cannot be one."""
    aliases: dict[int, ast.Expr] = {}
    for declarator in decl.declarators:
        init = declarator.init
        name = declarator.name
        if not isinstance(init, ast.Expr) or not _global_texture(init, model):
            raise GlslError(f"the local texture '{name}' not initialised with a global "
                            "texture or an element of a global texture array (GLSL has no "
                            "texture variables)", declarator)
        watched = {id(model.symbols[id(declarator)])}
        if isinstance(init, ast.Index):
            for inner in ast.walk(init.index):
                if isinstance(inner, ast.Call | ast.MethodCall | ast.Assign | ast.Postfix) \
                        or isinstance(inner, ast.Unary) and inner.op in ("++", "--"):
                    raise GlslError(f"the local texture '{name}' indexed with side effects",
                                    declarator)
                symbol = model.symbols.get(id(inner)) if isinstance(
                    inner, ast.Identifier) else None
                if isinstance(symbol, Symbol) and symbol.kind == "global" and \
                        not symbol.const:  # another function may write it meanwhile
                    raise GlslError(f"the local texture '{name}' indexed with the static "
                                    f"variable '{symbol.name}'", declarator)
                if symbol is not None:
                    watched.add(id(symbol))
        written = written_in(body, watched, model) if body is not None else None
        if written is not None:
            raise GlslError(f"the local texture '{name}': '{written}' is written in its "
                            "function, so the texture it stands for may change", declarator)
        shadowed = _shadowed_in(body, init, watched, model) if body is not None else None
        if shadowed is not None:
            raise GlslError(f"the local texture '{name}': another '{shadowed}' is declared "
                            "in its function, which its index would read where it is "
                            "used", declarator)
        aliases[id(declarator)] = init
    return aliases


def _global_texture(node: ast.Expr, model: SemanticModel) -> bool:
    """A global texture by name, or an element of a global texture array."""
    root = node.object if isinstance(node, ast.Index) else node
    if not isinstance(root, ast.Identifier):
        return False
    symbol = model.symbols.get(id(root))
    if not isinstance(symbol, Symbol) or symbol.kind in ("local", "param"):
        return False
    t = symbol.type
    if isinstance(node, ast.Index):
        if not isinstance(t, T.ArrayType):
            return False
        t = t.element
    return isinstance(t, T.ResourceType) and t.kind.startswith("Texture")


def _shadowed_in(body: ast.Block, init: ast.Expr, watched: set[int],
                 model: SemanticModel) -> str | None:
    """A name the index reads that the function declares again (in an inner block): printed
    where the local texture is used, the index would read that other variable."""
    names = {n.name for n in ast.walk(init) if isinstance(n, ast.Identifier)}
    for node in ast.walk(body):
        if isinstance(node, ast.Declarator) and node.name in names:
            symbol = model.symbols.get(id(node))
            if symbol is not None and id(symbol) not in watched:
                return node.name
    return None
