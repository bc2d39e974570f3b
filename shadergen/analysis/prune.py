"""Copies of functions, structs and cbuffers with what the liveness analysis found dead removed.

The copies reuse the original expression nodes, so the semantic model still
resolves every name in them; only containers (blocks, statements, declarations)
are new.  Removal is clean: a branch that loses its body loses its `else` or
keeps an empty block, a declaration whose value is dead but whose variable a
kept statement still names (a `return output;` whose fields are all dead) keeps
the declaration and drops the initializer.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable

from shadergen.analysis.dataflow import Dataflow
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol


class FunctionPruner:
    """Prunes function bodies by a finished `Dataflow`."""

    def __init__(self, flow: Dataflow) -> None:
        self.flow = flow
        self._named: set[int] = set()  # symbols kept code refers to (phase 2)
        self.dropped_params: dict[int, set[int]] = {}
        self.kept_statements: set[int] = set()  # originals kept, possibly in a trimmed copy
        self._model_list: list[SemanticModel] | None = None
        self._fixed: set[int] = set()

    def prune(self, decls: Iterable[ast.FunctionDecl],
              fixed: Iterable[int] = ()) -> dict[int, ast.FunctionDecl]:
        """Pruned copies of the analyzed functions, by id of the original.

        `fixed`: ids of functions whose signature must stay (called from templates).
        Parameters are dropped until nothing more goes: dropping an argument can leave a
        caller's own parameter unnamed.
        """
        decls = list(decls)
        self._fixed = set(fixed) | self.flow.entries
        copies = {id(d): self._function(d) for d in decls}
        for _ in range(len(decls) + 2):
            named = {id(s) for copy in copies.values() for s in self._symbols(copy)}
            changed = self._decide_params(decls, copies)
            if named == self._named and not changed:
                break
            self._named = named
            self.kept_statements.clear()
            copies = {id(d): self._function(d) for d in decls}
        return copies

    # ------------------------------------------------------------ parameters

    def _decide_params(self, decls: list[ast.FunctionDecl],
                       copies: dict[int, ast.FunctionDecl]) -> bool:
        """Parameters the pruned body never names are dropped: `out` ones no caller
        needs, and `in` ones (their arguments are dead) unless an argument has a side
        effect, the function is overloaded (a shorter signature could clash) or fixed.
        Returns whether anything new was dropped."""
        names = [d.name for d in decls]
        effectful = self._effectful_args(copies.values())
        changed = False
        for decl in decls:
            model = self.flow.model_of(decl)
            demanded = self.flow.demanded_outs.get(id(decl), set())
            named = {id(s) for s in self._symbols(copies[id(decl)])}
            in_droppable = id(decl) not in self._fixed and names.count(decl.name) == 1
            drop = set(self.dropped_params.get(id(decl), set()))
            for index, param in enumerate(decl.params):
                sym = model.symbols.get(id(param))
                if sym is not None and id(sym) in named:
                    continue
                if "out" in param.modifiers and "inout" not in param.modifiers:
                    if index not in demanded:
                        drop.add(index)
                elif not ({"out", "inout"} & set(param.modifiers)) and in_droppable and \
                        sym is not None and (id(decl), index) not in effectful:
                    drop.add(index)
            if drop != self.dropped_params.get(id(decl), set()):
                self.dropped_params[id(decl)] = drop
                changed = True
        return changed

    def _effectful_args(self, trees: Iterable[ast.Node]) -> set[tuple[int, int]]:
        """(callee id, parameter index) of arguments whose evaluation has a side effect."""
        found: set[tuple[int, int]] = set()
        models = self._models()
        for tree in trees:
            for node in ast.walk(tree):
                if not isinstance(node, ast.Call | ast.MethodCall):
                    continue
                for model in models:
                    symbol = model.symbols.get(id(node))
                    if isinstance(symbol, FunctionSymbol):
                        dropped = self.dropped_params.get(id(symbol.decl), set())
                        indices = [i for i in range(len(symbol.decl.params)) if i not in dropped]
                        for index, arg in zip(indices, node.args, strict=False):
                            if self.flow.expr_has_effects(arg, model):
                                found.add((id(symbol.decl), index))
                        break
        return found

    def _symbols(self, node: ast.Node) -> Iterable[Symbol]:
        models = self._models()
        for n in ast.walk(node):
            if isinstance(n, ast.Identifier):
                for model in models:
                    sym = model.symbols.get(id(n))
                    if isinstance(sym, Symbol):
                        yield sym
                        break

    def _models(self) -> list[SemanticModel]:
        if self._model_list is None:
            self._model_list = list({id(m): m for m in (
                self.flow.model_of(d) for d in self.flow.analyzed.values())}.values())
        return self._model_list

    # ------------------------------------------------------------ statements

    def _function(self, decl: ast.FunctionDecl) -> ast.FunctionDecl:
        assert decl.body is not None
        model = self.flow.model_of(decl)
        body = self._block(decl.body, model)
        drop = self.dropped_params.get(id(decl), set())
        params = [p for i, p in enumerate(decl.params) if i not in drop]
        return dataclasses.replace(decl, params=params, body=body)

    def _block(self, block: ast.Block, model: SemanticModel) -> ast.Block:
        stmts = []
        for stmt in block.stmts:
            kept = self._stmt(stmt, model)
            if kept is not None:
                stmts.append(kept)
        return dataclasses.replace(block, stmts=stmts)

    def _body(self, stmt: ast.Stmt, model: SemanticModel) -> ast.Stmt:
        kept = self._stmt(stmt, model)
        return kept if kept is not None else ast.Block([], span=stmt.span)

    def _stmt(self, stmt: ast.Stmt, model: SemanticModel) -> ast.Stmt | None:
        kept = self._kept_stmt(stmt, model)
        if kept is not None and not isinstance(stmt, ast.Block):
            self.kept_statements.add(id(stmt))
        return kept

    def _kept_stmt(self, stmt: ast.Stmt, model: SemanticModel) -> ast.Stmt | None:
        live = self.flow.is_live(stmt)
        if isinstance(stmt, ast.Block):
            block = self._block(stmt, model)
            return block if block.stmts else None
        if isinstance(stmt, ast.DeclStmt):
            return self._decl_stmt(stmt, model)
        if isinstance(stmt, ast.StructDecl | ast.Pragma):
            return stmt
        if not live:
            return None
        if isinstance(stmt, ast.ExprStmt):
            expr = self._expr(stmt.expr, model)
            return stmt if expr is stmt.expr else dataclasses.replace(stmt, expr=expr)
        if isinstance(stmt, ast.If):
            then = self._body(stmt.then, model)
            other = self._stmt(stmt.else_, model) if stmt.else_ is not None else None
            return dataclasses.replace(stmt, cond=self._expr(stmt.cond, model), then=then,
                                       else_=other)
        if isinstance(stmt, ast.For):
            init = stmt.init
            if isinstance(init, ast.VarDecl):
                init = self._var_decl(init, model, keep_all=True)
            elif init is not None:
                init = self._expr(init, model)
            return dataclasses.replace(stmt, init=init, cond=self._opt_expr(stmt.cond, model),
                                       step=self._opt_expr(stmt.step, model),
                                       body=self._body(stmt.body, model))
        if isinstance(stmt, ast.While | ast.DoWhile):
            return dataclasses.replace(stmt, cond=self._expr(stmt.cond, model),
                                       body=self._body(stmt.body, model))
        if isinstance(stmt, ast.Switch):
            cases = [dataclasses.replace(c, body=[k for s in c.body
                                                  if (k := self._stmt(s, model)) is not None])
                     for c in stmt.cases]
            return dataclasses.replace(stmt, expr=self._expr(stmt.expr, model), cases=cases)
        if isinstance(stmt, ast.Return) and stmt.value is not None:
            value = self._expr(stmt.value, model)
            return stmt if value is stmt.value else dataclasses.replace(stmt, value=value)
        return stmt  # return, break, continue, discard

    def _decl_stmt(self, stmt: ast.DeclStmt, model: SemanticModel) -> ast.DeclStmt | None:
        decl = self._var_decl(stmt.decl, model, keep_all=False)
        return dataclasses.replace(stmt, decl=decl) if decl is not None else None

    def _var_decl(self, decl: ast.VarDecl, model: SemanticModel,
                  keep_all: bool) -> ast.VarDecl | None:
        declarators = []
        for declarator in decl.declarators:
            if keep_all or id(declarator) in self.flow.live_declarators:
                init = declarator.init
                new = self._expr(init, model) if init is not None else None
                declarators.append(declarator if new is init else
                                   dataclasses.replace(declarator, init=new))
                continue
            sym = model.symbols.get(id(declarator))
            if sym is not None and id(sym) in self._named:
                declarators.append(dataclasses.replace(declarator, init=None))
        if not declarators:
            return None
        return dataclasses.replace(decl, declarators=declarators)

    def _expr(self, expr, model: SemanticModel):
        """`expr` with the arguments of dropped parameters removed from calls.

        Only the nodes on the way to such a call are copied (the original tree is
        shared by every variant); each copy is registered in the model.
        """
        if not self.dropped_params:
            return expr
        return self._rebuild(expr, model)

    def _opt_expr(self, expr, model: SemanticModel):
        return self._expr(expr, model) if expr is not None else None

    def _rebuild(self, node, model: SemanticModel):
        changes = {}
        for name in node._child_fields:
            value = getattr(node, name)
            if isinstance(value, ast.Node):
                new = self._rebuild(value, model)
                if new is not value:
                    changes[name] = new
            elif isinstance(value, list) and any(isinstance(v, ast.Node) for v in value):
                new_list = [self._rebuild(v, model) if isinstance(v, ast.Node) else v
                            for v in value]
                if any(a is not b for a, b in zip(new_list, value, strict=True)):
                    changes[name] = new_list
        symbol = model.symbols.get(id(node)) if isinstance(node, ast.Call | ast.MethodCall) \
            else None
        drop = (self.dropped_params.get(id(symbol.decl))
                if isinstance(symbol, FunctionSymbol) else None)
        if drop:
            args = changes.get("args", node.args)
            changes["args"] = [a for i, a in enumerate(args) if i not in drop]
        if not changes:
            return node
        copy = dataclasses.replace(node, **changes)
        if id(node) in model.symbols:
            model.symbols[id(copy)] = model.symbols[id(node)]
        if id(node) in model.types:
            model.types[id(copy)] = model.types[id(node)]
        return copy


def used_fields(trees: Iterable[ast.Node], models: Iterable[SemanticModel]) -> dict[str, set[str]]:
    """Struct name -> the fields kept code names (`a.field`)."""
    models = list(models)
    out: dict[str, set[str]] = {}
    for tree in trees:
        for node in ast.walk(tree):
            if not isinstance(node, ast.Member):
                continue
            for model in models:
                t = model.type_of(node.object)
                if isinstance(t, T.StructType):
                    out.setdefault(t.name, set()).add(node.name)
                    break
    return out


def _keep(members: list[ast.VarDecl], names: set[str]) -> list[ast.VarDecl]:
    """The member declarations with only the declarators named in `names`."""
    kept = []
    for member in members:
        declarators = [d for d in member.declarators if d.name in names]
        if declarators:
            kept.append(dataclasses.replace(member, declarators=declarators))
    return kept


def struct_with_fields(decl: ast.StructDecl, fields: set[str]) -> ast.StructDecl:
    return dataclasses.replace(decl, fields=_keep(decl.fields, fields))


def cbuffer_with_members(decl: ast.BufferDecl, keep: set[str]) -> ast.BufferDecl:
    return dataclasses.replace(decl, members=_keep(decl.members, keep))
