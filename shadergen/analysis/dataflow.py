"""Backward liveness over the typed tree: which statements, fields and globals a stage needs.

A *location* is a variable (its symbol) and a struct-field path into it:
`(output, ("diffuse",))`, `(f, ("n",))`, `(input, ())` for the whole thing.
Starting from what a pass consumes (the demanded fields of an entry function's
result), the analysis walks each function body backwards, keeping the set of
live locations:

- an assignment or declaration is live when it defines a live location (or has
  a side effect); a full assignment kills what it overwrites, a partial one
  (swizzle, array element, compound operator) does not;
- a live statement makes the locations its expressions read live;
- branches join, loops iterate to a fixpoint (each loop remembers its last one,
  see `_loop`), `break`/`continue`/`return` jump to the right live sets, and the
  condition of a branch, loop or switch that contains a live statement is live
  (control dependence); jumps and returns are
  kept whenever the code around them is, so their guards are too;
- a call to a user function is analyzed with what the caller needs of its
  result and of its `out` parameters (one summary per demand); the callee's
  live parameters become uses of the arguments, field by field when the
  argument is a variable or a field path;
- side effects (`discard`, `clip`, RW writes, Interlocked*, writes to static
  globals, calls of functions that have any) are always live.

The result is a set of live statements and declarators, the demanded `out`
parameters per function, the live-in locations of each entry, and, for
`shadergen explain`, why each location and statement became live.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from shadergen.analysis.selection import SIDE_EFFECT_CALLS, has_side_effect
from shadergen.frontend import ast
from shadergen.frontend.printer import HlslPrinter
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol

Path = tuple[str, ...]
Loc = tuple[int, Path]
WHOLE: frozenset[Path] = frozenset({()})
_MAX_ITERATIONS = 1000


def _overlap(a: Path, b: Path) -> bool:
    n = min(len(a), len(b))
    return a[:n] == b[:n]


def overlaps(live: frozenset[Loc], sym: int, path: Path) -> bool:
    return any(s == sym and _overlap(p, path) for s, p in live)


def add(live: frozenset[Loc], locs: Iterable[Loc]) -> frozenset[Loc]:
    """The union, normalised: a location covered by a shorter live path is left out."""
    result = set(live)
    for sym, path in locs:
        if any(s == sym and path[:len(p)] == p for s, p in result):
            continue
        result = {(s, p) for s, p in result if not (s == sym and p[:len(path)] == path)}
        result.add((sym, path))
    return frozenset(result)


def kill(live: frozenset[Loc], sym: int, path: Path) -> frozenset[Loc]:
    """After a full write of `path`: its own and deeper paths are dead before the write."""
    return frozenset((s, p) for s, p in live if not (s == sym and p[:len(path)] == path))


def demand_of(live: frozenset[Loc], sym: int, path: Path) -> frozenset[Path]:
    """What of the value stored at (sym, path) is live, as paths relative to it."""
    out: set[Path] = set()
    for s, p in live:
        if s != sym:
            continue
        if p[:len(path)] == path:
            out.add(p[len(path):])
        elif path[:len(p)] == p:
            out.add(())
    return frozenset(out)


@dataclass
class Reason:
    """Why something is live: a message (or the statement that reads it, printed only
    when an explanation is asked for) and the key of what it serves."""

    text: str
    parent: object | None = None
    node: ast.Node | None = None


@dataclass
class _Frame:
    """The function being analyzed: where returns and jumps lead."""

    decl: ast.FunctionDecl
    model: SemanticModel
    exit: frozenset[Loc]               # live at the function's end (demanded out params)
    returns: frozenset[Path]           # demanded paths of the returned value
    breaks: list[frozenset[Loc]] = field(default_factory=list)
    continues: list[frozenset[Loc]] = field(default_factory=list)
    stmt: ast.Node | None = None       # the statement whose uses are being collected
    # (call, symbol, path, live after) when the statement stores a call's result whole in
    # a variable: the callee's returned fields then serve that variable's live fields
    target: tuple[ast.Expr, int, Path, frozenset[Loc]] | None = None
    # per loop: (live after it, live at its head) from its last fixpoint in this frame
    loops: dict[int, tuple[frozenset[Loc], frozenset[Loc]]] = field(default_factory=dict)


class Dataflow:
    """Liveness for one stage program; call `entry` for each entry function, then read results."""

    def __init__(self, model_of: Callable[[ast.FunctionDecl], SemanticModel]) -> None:
        self.model_of = model_of
        self.live_stmts: set[int] = set()
        self.live_declarators: set[int] = set()
        self.demanded_outs: dict[int, set[int]] = {}
        self.analyzed: dict[int, ast.FunctionDecl] = {}
        self.entries: set[int] = set()  # ids of the entry functions (their callers are templates)
        self.reasons: dict[object, Reason] = {}
        self._summaries: dict[tuple[int, tuple], frozenset[Loc]] = {}  # live-in per demand
        self._effects: dict[int, bool] = {}
        self._sym_names: dict[int, str] = {}
        self._globals: set[int] = set()  # symbols of uniforms and static globals seen
        self._field_reasons: dict[int, set[Path]] = {}
        self._symbol_types: dict[int, T.Type] = {}
        self._statements_under: dict[int, tuple[int, ...]] = {}
        # (function, location) of locals some path reads before writing them: found where
        # the declaration without an initializer meets a read that no write precedes
        self.uninitialized: dict[tuple[int, Loc], ast.FunctionDecl] = {}
        self._expr_effect_cache: dict[int, bool] = {}

    # ------------------------------------------------------------ public

    def entry(self, decl: ast.FunctionDecl, returns: frozenset[Path], reason: str,
              field_reasons: dict[Path, str] | None = None) -> frozenset[Loc]:
        """Analyze an entry function whose result's `returns` paths are consumed.

        `field_reasons` says, per returned field, who consumes it (for `explain`).
        """
        key = ("entry", id(decl))
        self.entries.add(id(decl))
        self.reasons.setdefault(key, Reason(reason))
        for path, text in (field_reasons or {}).items():
            self.reasons.setdefault(("demand", id(decl), path), Reason(text, key))
        self._field_reasons[id(decl)] = set(field_reasons or ())
        return self.function(decl, returns, frozenset(), key)

    def chain(self, key: object) -> list[str]:
        """The reasons from `key` up to what the pass consumes, for `explain`.

        A location read only in parts (`input.tangent.xyz`) has its reasons on the
        parts: the first part stands for it.
        """
        if key not in self.reasons and isinstance(key, tuple) and key[:1] == ("loc",):
            _, sym, path = key
            parts = sorted(k for k in self.reasons if isinstance(k, tuple) and len(k) == 3
                           and k[0] == "loc" and k[1] == sym and k[2][:len(path)] == path)
            key = parts[0] if parts else key
        out: list[str] = []
        seen: set[object] = set()
        while key is not None and key not in seen and key in self.reasons:
            seen.add(key)
            reason = self.reasons[key]
            text = reason.text or (self._stmt_text(reason.node) if reason.node else "")
            if text and (not out or out[-1] != text):
                out.append(text)
            key = reason.parent
        return out

    def param_demand(self, decl: ast.FunctionDecl, live_in: frozenset[Loc],
                     index: int = 0) -> frozenset[Path]:
        """The paths of parameter `index` that are live on entry (`()` = all of it)."""
        sym = self.model_of(decl).symbols.get(id(decl.params[index]))
        return demand_of(live_in, id(sym), ()) if sym is not None else WHOLE

    def uninitialized_reads(self) -> list[tuple[str, ast.Node | None, str]]:
        """(variable path, the statement reading it, function) for each read that no
        write reaches on some path: the value is undefined there."""
        out = []
        for (_, (sym, path)), decl in sorted(self.uninitialized.items(),
                                            key=lambda kv: kv[1].name):
            # a component split off a whole-value read carries that read's reason
            reason = next((self.reasons[("loc", sym, path[:n])] for n in
                           range(len(path), -1, -1) if ("loc", sym, path[:n]) in self.reasons),
                          None)
            out.append((self.describe(sym, path), reason.node if reason else None, decl.name))
        return out

    def describe(self, sym: int, path: Path) -> str:
        return ".".join([self._sym_names.get(sym, "?"), *path])

    def is_live(self, node: ast.Node) -> bool:
        return id(node) in self.live_stmts

    def expr_has_effects(self, expr: ast.Expr, model: SemanticModel) -> bool:
        """Whether evaluating `expr` has a side effect (an argument that must stay)."""
        return self._expr_effects(expr, model)

    # ------------------------------------------------------------ functions

    def has_effects(self, decl: ast.FunctionDecl) -> bool:
        """Side effects anywhere in the function or the functions it calls."""
        key = id(decl)
        if key not in self._effects:
            self._effects[key] = False  # no recursion in HLSL; guards malformed input
            model = self.model_of(decl)
            found = False
            for node in ast.walk(decl):
                if has_side_effect(node, model) or self._writes_global(node, model):
                    found = True
                    break
                callee = self._callee(node, model)
                if callee is not None and callee.decl.body is not None and \
                        self.has_effects(callee.decl):
                    found = True
                    break
            self._effects[key] = found
        return self._effects[key]

    def function(self, decl: ast.FunctionDecl, returns: frozenset[Path],
                 outs: frozenset[int], why: object) -> frozenset[Loc]:
        """Live-in (parameters and globals) of `decl` when `returns`/`outs` are needed."""
        demand = (returns, outs)
        key = (id(decl), demand)
        if key in self._summaries:
            return self._summaries[key]
        self._summaries[key] = frozenset()  # provisional; HLSL has no recursion
        self.analyzed[id(decl)] = decl
        self.reasons.setdefault(("return", id(decl)), Reason("", why))
        if id(decl) not in self.entries:
            for path in returns:  # a returned field serves the call that asked for it
                self.reasons.setdefault(("demand", id(decl), path), Reason("", why))
        self.demanded_outs.setdefault(id(decl), set()).update(outs)
        model = self.model_of(decl)
        params = [model.symbols.get(id(p)) for p in decl.params]
        for sym, param in zip(params, decl.params, strict=True):
            if sym is not None:
                self._sym_names[id(sym)] = param.name
        exit_live = frozenset((id(params[i]), ()) for i in outs if params[i] is not None)
        for i in outs:
            if params[i] is not None:
                self.reasons.setdefault(("loc", id(params[i]), ()),
                                        Reason(f"out parameter '{decl.params[i].name}' of "
                                               f"'{decl.name}' is read by the caller", why))
        frame = _Frame(decl, model, exit_live, returns)
        live = self.stmt(frame, decl.body, exit_live) if decl.body is not None else frozenset()
        keep = {id(p) for p in params if p is not None}
        live_in = frozenset((s, p) for s, p in live if s in keep or s in self._globals)
        for sym, param in zip(params, decl.params, strict=True):
            if sym is not None and "out" in param.modifiers and "inout" not in param.modifiers:
                for loc in live:  # an out parameter starts undefined
                    if loc[0] == id(sym):
                        self.uninitialized.setdefault((id(decl), loc), decl)
        self._summaries[key] = live_in
        return live_in

    # ------------------------------------------------------------ statements

    def _mark(self, node: ast.Node, why: Reason) -> None:
        if id(node) not in self.live_stmts:
            self.live_stmts.add(id(node))
            self.reasons.setdefault(("stmt", id(node)), why)

    def _contains_live(self, node: ast.Node | None) -> bool:
        if node is None:
            return False
        under = self._statements_under.get(id(node))
        if under is None:
            under = tuple(id(n) for n in ast.walk(node) if isinstance(n, ast.Stmt))
            self._statements_under[id(node)] = under
        return any(i in self.live_stmts for i in under)

    def stmt(self, f: _Frame, node: ast.Stmt, live: frozenset[Loc]) -> frozenset[Loc]:
        method = getattr(self, "_" + type(node).__name__, None)
        if method is None:  # structs, pragmas, empty statements: no data flow
            return live
        return method(f, node, live)

    def _Block(self, f: _Frame, node: ast.Block, live: frozenset[Loc]) -> frozenset[Loc]:
        for stmt in reversed(node.stmts):
            live = self.stmt(f, stmt, live)
        return live

    def _DeclStmt(self, f: _Frame, node: ast.DeclStmt, live: frozenset[Loc]) -> frozenset[Loc]:
        return self._declare(f, node, node.decl, live)

    def _declare(self, f: _Frame, node: ast.Stmt, decl: ast.VarDecl,
                 live: frozenset[Loc]) -> frozenset[Loc]:
        """The declarators of `decl` (a statement's, or a for loop's init), last first."""
        for declarator in reversed(decl.declarators):
            sym = f.model.symbols.get(id(declarator))
            if sym is None:
                continue
            self._sym_names[id(sym)] = declarator.name
            init = declarator.init
            needed = overlaps(live, id(sym), ())
            effects = init is not None and (self._expr_effects(init, f.model) or
                                            self._object_writes(f, init, live))
            if init is not None and (needed or effects):
                why = self._def_reason(live, id(sym), (), "side effect")
                self.live_declarators.add(id(declarator))
                self._mark(node, why)
                self.reasons.setdefault(("stmt", id(declarator)), why)
                demand = demand_of(live, id(sym), ()) or WHOLE
                f.stmt = declarator
                f.target = (_stripped(init), id(sym), (), live)
                live = add(kill(live, id(sym), ()), self.uses(f, init, demand))
                f.target = None
            else:
                if init is None and not isinstance(sym.type, T.ArrayType):
                    for loc in live:  # declared without a value, yet read later
                        if loc[0] == id(sym):
                            self.uninitialized.setdefault((id(f.decl), loc), f.decl)
                live = kill(live, id(sym), ())
        return live

    def _def_reason(self, live: frozenset[Loc], sym: int, path: Path, fallback: str) -> Reason:
        """The live locations a write of (sym, path) defines, named in order; the chain
        goes on from the first."""
        defined = sorted(p for s, p in live if s == sym and _overlap(p, path))
        if not defined:
            return Reason(fallback)
        names = ", ".join(self.describe(sym, p) for p in defined)
        return Reason(f"defines {names}", ("loc", sym, defined[0]))

    def _ExprStmt(self, f: _Frame, node: ast.ExprStmt, live: frozenset[Loc]) -> frozenset[Loc]:
        f.stmt = node
        return self._effect_expr(f, node, node.expr, live)

    def _effect_expr(self, f: _Frame, node: ast.Node, expr: ast.Expr,
                     live: frozenset[Loc]) -> frozenset[Loc]:
        """An expression evaluated for its effect (a statement, a for step)."""
        model = f.model
        while isinstance(expr, ast.Convert):
            expr = expr.operand
        if isinstance(expr, ast.Assign):
            target = self.lvalue(f, expr.target)
            effects = self._expr_effects(expr.value, model)
            if target is None:  # a write to a global or an RW resource: a side effect
                self._mark(node, Reason("writes a resource or a static global"))
                return add(live, self.uses(f, expr.value) | self.uses(f, expr.target))
            sym, path, exact, extra = target
            effects = effects or self._object_writes(f, expr.value, live)
            swizzle = self._swizzle(f, expr.target) if expr.op == "=" else None
            if swizzle is not None:  # `v.xy = ...`: the other components stay live
                sym, path, components = swizzle
                if not (overlaps(live, sym, path) or effects):
                    return live
                self._mark(node, self._def_reason(live, sym, path, "side effect"))
                after = live
                for component in components:
                    after = kill(self._split(after, sym, path + (component,)), sym,
                                 path + (component,))
                return add(after, self.uses(f, expr.value) | extra)
            if not (overlaps(live, sym, path) or effects):
                return live
            self._mark(node, self._def_reason(live, sym, path, "side effect"))
            demand = demand_of(live, sym, path) or WHOLE
            full = exact and expr.op == "="
            after = kill(self._split(live, sym, path), sym, path) if full else live
            f.target = (_stripped(expr.value), sym, path, live) if full else None
            used = self.uses(f, expr.value, demand if expr.op == "=" else WHOLE) | extra
            f.target = None
            if expr.op != "=":
                used |= {(sym, path)}
            return add(after, used)
        if isinstance(expr, ast.Unary | ast.Postfix) and expr.op in ("++", "--"):
            target = self.lvalue(f, expr.operand)
            if target is None:
                self._mark(node, Reason("writes a resource or a static global"))
                return add(live, self.uses(f, expr.operand))
            sym, path, _, extra = target
            if not overlaps(live, sym, path):
                return live
            self._mark(node, self._def_reason(live, sym, path, "side effect"))
            return add(live, {(sym, path)} | extra)
        if isinstance(expr, ast.Call | ast.MethodCall):
            return self._call_stmt(f, node, expr, live)
        uses = self.uses(f, expr)
        if self._expr_effects(expr, model) or _has_assignment(expr) or \
                self._object_writes(f, expr, live):
            self._mark(node, Reason("side effect"))
            return add(live, uses)
        return live

    def _call_stmt(self, f: _Frame, node: ast.Node, call: ast.Call | ast.MethodCall,
                   live: frozenset[Loc]) -> frozenset[Loc]:
        """A call whose value is discarded: live for its effects or its live `out` args."""
        outs = self._out_indices(call, f.model)
        out_targets = {}
        for index in outs:
            if index < len(call.args):
                target = self.lvalue(f, call.args[index])
                if target is not None:
                    out_targets[index] = target
        demanded = {i for i, (s, p, _, _) in out_targets.items() if overlaps(live, s, p)}
        callee = self._callee(call, f.model)
        effects = self._expr_effects(call, f.model)
        mutated = self._object_writes(f, call, live)
        if not demanded and not effects and not mutated:
            return live
        if effects or (mutated and not demanded):
            reason = Reason("side effect") if effects else Reason(
                "a member function call on an object read later")
        else:
            reason = self._def_reason(live, out_targets[min(demanded)][0],
                                      out_targets[min(demanded)][1], "")
        self._mark(node, reason)
        after = live
        for index in demanded:
            sym, path, exact, _ = out_targets[index]
            if exact and index not in self._inout_indices(call, f.model):
                after = kill(after, sym, path)
        if callee is not None and callee.decl.body is not None:
            used = self._user_call(f, call, callee, frozenset(), frozenset(demanded))
            for index in demanded:
                used |= out_targets[index][3]
        else:
            used = self._args_uses(f, call, skip=frozenset(outs - self._inout_indices(
                call, f.model)))
            if isinstance(call, ast.MethodCall):
                used |= self._uses(f, call.object, WHOLE)
            for index in demanded:
                used |= out_targets[index][3]
        return add(after, self._noted(f, frozenset(used)))

    def _If(self, f: _Frame, node: ast.If, live: frozenset[Loc]) -> frozenset[Loc]:
        then_live = self.stmt(f, node.then, live)
        else_live = self.stmt(f, node.else_, live) if node.else_ is not None else live
        if self._contains_live(node.then) or self._contains_live(node.else_) or \
                self._expr_effects(node.cond, f.model):
            self._mark(node, Reason("guards a live statement"))
            f.stmt = node
            return add(then_live | else_live, self.uses(f, node.cond))
        return live

    def _loop(self, f: _Frame, node: ast.Stmt, cond: ast.Expr | None, body: ast.Stmt,
              step: ast.Expr | None, live: frozenset[Loc], body_first: bool) -> frozenset[Loc]:
        """Live before a loop: iterate the body until the head's live set stops growing.

        `body_first` is a do-while: body, then condition, then the head or the exit.
        An enclosing loop visits this one once per iteration of its own; the last
        fixpoint is kept (per frame): the same live set after the loop gives the same
        head, and a larger one starts from the old head (liveness is monotone, so
        the least fixpoint above the new set contains it).  Each loop thus iterates
        about as often as its live sets grow, not once per iteration of every loop
        around it: the cost is linear in the nesting depth, not exponential.
        """
        remembered = f.loops.get(id(node))
        if remembered is not None and remembered[0] == live:
            f.stmt = node
            return remembered[1]
        head = live
        if remembered is not None and add(live, remembered[0]) == live:
            head = add(live, remembered[1])
        for _ in range(_MAX_ITERATIONS):
            alive = self._contains_live(body) or (
                cond is not None and self._expr_effects(cond, f.model))
            f.stmt = node
            cond_uses = self.uses(f, cond) if alive and cond is not None else frozenset()
            if body_first:
                after_body = add(add(head, live), cond_uses)
            elif alive and step is not None:
                after_body = add(head, self.uses(f, step))
            else:
                after_body = head
            f.breaks.append(live)
            f.continues.append(after_body)
            body_live = self.stmt(f, body, after_body)
            f.continues.pop()
            f.breaks.pop()
            new_head = body_live if body_first else add(add(live, body_live), cond_uses)
            new_head = add(new_head, head)
            still = self._contains_live(body) or (
                cond is not None and self._expr_effects(cond, f.model))
            if still:
                self._mark(node, Reason("contains a live statement"))
            if new_head == head and still == alive:
                f.loops[id(node)] = (live, head)
                return head
            head = new_head
        raise RuntimeError("liveness did not converge")  # pragma: no cover - sets only grow

    def _For(self, f: _Frame, node: ast.For, live: frozenset[Loc]) -> frozenset[Loc]:
        head = self._loop(f, node, node.cond, node.body, node.step, live, body_first=False)
        if not self._contains_live(node):
            return live
        if isinstance(node.init, ast.VarDecl):
            return self._declare(f, node, node.init, head)
        if node.init is not None:
            f.stmt = node
            return add(head, self.uses(f, node.init))
        return head

    def _While(self, f: _Frame, node: ast.While, live: frozenset[Loc]) -> frozenset[Loc]:
        result = self._loop(f, node, node.cond, node.body, None, live, body_first=False)
        return result if self._contains_live(node) else live

    def _DoWhile(self, f: _Frame, node: ast.DoWhile, live: frozenset[Loc]) -> frozenset[Loc]:
        result = self._loop(f, node, node.cond, node.body, None, live, body_first=True)
        return result if self._contains_live(node) else live

    def _Switch(self, f: _Frame, node: ast.Switch, live: frozenset[Loc]) -> frozenset[Loc]:
        f.breaks.append(live)
        incoming = live
        entries: list[frozenset[Loc]] = []
        for case in reversed(node.cases):
            block = ast.Block(case.body)
            incoming = self.stmt(f, block, add(incoming, live))
            entries.append(incoming)
        f.breaks.pop()
        if not any(self._contains_live(s) for c in node.cases for s in c.body):
            return live
        self._mark(node, Reason("contains a live statement"))
        f.stmt = node
        result = add(live, self.uses(f, node.expr))
        for entry in entries:
            result = add(result, entry)
        return result

    def _Return(self, f: _Frame, node: ast.Return, live: frozenset[Loc]) -> frozenset[Loc]:
        self._mark(node, Reason(f"returns from '{f.decl.name}'", ("return", id(f.decl))))
        result = f.exit
        if node.value is not None and f.returns:
            f.stmt = node
            fields = self._field_reasons.get(id(f.decl), set()) \
                if id(f.decl) in self.entries else f.returns
            for demanded in sorted(fields):  # each read serves the returned field it feeds
                for loc in self._uses(f, node.value, frozenset({demanded})):
                    self.reasons.setdefault(("loc", *loc), Reason(
                        "", ("demand", id(f.decl), demanded), node))
            result = add(result, self.uses(f, node.value, f.returns))
        return result

    def _Discard(self, f: _Frame, node: ast.Discard, live: frozenset[Loc]) -> frozenset[Loc]:
        self._mark(node, Reason("discard is a side effect"))
        return frozenset()

    def _Break(self, f: _Frame, node: ast.Break, live: frozenset[Loc]) -> frozenset[Loc]:
        self._mark(node, Reason("leaves a loop or switch"))
        return f.breaks[-1] if f.breaks else live

    def _Continue(self, f: _Frame, node: ast.Continue, live: frozenset[Loc]) -> frozenset[Loc]:
        self._mark(node, Reason("continues a loop"))
        return f.continues[-1] if f.continues else live

    # ------------------------------------------------------------ expressions

    def lvalue(self, f: _Frame, expr: ast.Expr) -> tuple[int, Path, bool, frozenset[Loc]] | None:
        """(symbol, field path, whether the write covers the whole path, index uses).

        None for targets outside the analysis (RW resources, static globals): writing
        those is a side effect.
        """
        path: list[str] = []
        exact = True
        extra: frozenset[Loc] = frozenset()
        node = expr
        while True:
            while isinstance(node, ast.Convert):
                node = node.operand
            if isinstance(node, ast.Member):
                if isinstance(f.model.type_of(node.object), T.StructType):
                    path.insert(0, node.name)
                else:  # a swizzle writes part of the value
                    path.clear()
                    exact = False
                node = node.object
            elif isinstance(node, ast.Index):
                extra = extra | self.uses(f, node.index)
                path.clear()
                exact = False
                node = node.object
            else:
                break
        if not isinstance(node, ast.Identifier):
            return None
        sym = f.model.symbols.get(id(node))
        if not isinstance(sym, Symbol) or sym.kind not in ("local", "param"):
            return None
        self._sym_names[id(sym)] = node.name
        self._symbol_types[id(sym)] = sym.type
        return id(sym), tuple(path), exact, extra

    def _swizzle(self, f: _Frame, target: ast.Expr) -> tuple[int, Path, str] | None:
        """`v.xy` or `s.field.zw` written whole: (symbol, path of the vector, components)."""
        if not isinstance(target, ast.Member):
            return None
        vector = f.model.type_of(target.object)
        letters = target.name.translate(_RGBA)
        if not isinstance(vector, T.VectorType) or len(set(letters)) != len(letters) or \
                any(c not in "xyzw"[:vector.size] for c in letters):
            return None
        found = self.lvalue(f, target.object)
        if found is None or not found[2]:  # an indexed base: no per-component tracking
            return None
        return found[0], found[1], letters

    def _split(self, live: frozenset[Loc], sym: int, path: Path) -> frozenset[Loc]:
        """Live entries that cover `path` from above, replaced by their children down to
        `path`'s level, so that writing `path` kills exactly it and keeps its siblings."""
        root = self._symbol_types.get(sym)
        if root is None:
            return live
        result = set(live)
        for depth in range(len(path)):
            prefix = path[:depth]
            if (sym, prefix) not in result:
                continue
            children = _children(_type_at(root, prefix))
            if children is None:
                return frozenset(result)
            result.discard((sym, prefix))
            result |= {(sym, prefix + (c,)) for c in children}
        return frozenset(result)

    def _path(self, f: _Frame, expr: ast.Expr) -> tuple[ast.Expr, Path]:
        """The base expression and struct-field path of `a.b.c` (fields only)."""
        path: list[str] = []
        node = expr
        while isinstance(node, ast.Member) and isinstance(f.model.type_of(node.object),
                                                           T.StructType):
            path.insert(0, node.name)
            node = node.object
        return node, tuple(path)

    def uses(self, f: _Frame, expr: ast.Expr | ast.InitList,
             demand: frozenset[Path] = WHOLE) -> frozenset[Loc]:
        """The locations evaluating `expr` reads, when `demand` of its value is needed."""
        return self._noted(f, self._uses(f, expr, demand))

    def _noted(self, f: _Frame, found: frozenset[Loc]) -> frozenset[Loc]:
        """Record, for each newly live location, the statement that reads it."""
        for loc in found:
            key = ("loc", *loc)
            if key not in self.reasons:
                self.reasons[key] = Reason(
                    "", ("stmt", id(f.stmt)) if f.stmt is not None else None, f.stmt)
        return found

    def _uses(self, f: _Frame, expr, demand: frozenset[Path]) -> frozenset[Loc]:
        if isinstance(expr, ast.InitList):
            return frozenset().union(*(self._uses(f, i, WHOLE) for i in expr.items))
        if isinstance(expr, ast.Convert):
            return self._uses(f, expr.operand, demand)
        if isinstance(expr, ast.Identifier | ast.Member):
            base, path = self._path(f, expr)
            if isinstance(base, ast.Identifier):
                sym = f.model.symbols.get(id(base))
                if isinstance(sym, Symbol):
                    self._sym_names[id(sym)] = base.name
                    if sym.kind in ("global", "uniform"):
                        self._globals.add(id(sym))
                    return frozenset((id(sym), path + p) for p in demand)
                return frozenset()
            if base is not expr:  # call().field, a[i].field: demand the field of the base
                return self._uses(f, base, frozenset(path + p for p in demand))
            vector = f.model.type_of(expr.object)
            letters = expr.name.translate(_RGBA)
            if isinstance(vector, T.VectorType) and vector.size > 1 and \
                    all(c in "xyzw"[:vector.size] for c in letters):
                # a swizzle reads its components
                return self._uses(f, expr.object, frozenset((c,) for c in set(letters)))
            return self._uses(f, expr.object, WHOLE)
        if isinstance(expr, ast.Call):
            callee = self._callee(expr, f.model)
            if callee is not None and callee.decl.body is not None:
                outs = frozenset(callee.out_params)
                return self._user_call(f, expr, callee, demand, outs)
            return self._args_uses(f, expr)
        if isinstance(expr, ast.MethodCall):
            return self._uses(f, expr.object, WHOLE) | self._args_uses(f, expr)
        found: frozenset[Loc] = frozenset()
        for child in expr.children():
            if isinstance(child, ast.Expr | ast.InitList):
                found = found | self._uses(f, child, WHOLE)
        return found

    def _args_uses(self, f: _Frame, call: ast.Call | ast.MethodCall,
                   skip: frozenset[int] = frozenset()) -> frozenset[Loc]:
        found: frozenset[Loc] = frozenset()
        for index, arg in enumerate(call.args):
            if index not in skip:
                found = found | self._uses(f, arg, WHOLE)
        return found

    def _user_call(self, f: _Frame, call: ast.Call | ast.MethodCall, callee: FunctionSymbol,
                   returns: frozenset[Path], outs: frozenset[int]) -> frozenset[Loc]:
        """Uses at the call site: the callee's live parameters mapped onto the arguments.

        For `explain`, a returned field stored in a variable serves that variable's live
        field, and an argument serves what the callee reads of its parameter.
        """
        if f.target is not None and f.target[0] is call:
            _, sym, path, live = f.target
            for returned in returns:
                served = sorted(p for s, p in live if s == sym and _overlap(p, path + returned))
                if served:
                    self.reasons.setdefault(("demand", id(callee.decl), returned),
                                            Reason("", ("loc", sym, served[0]), f.stmt))
        live_in = self.function(callee.decl, returns, outs, ("stmt", id(f.stmt)))
        model = self.model_of(callee.decl)
        found: set[Loc] = {loc for loc in live_in if loc[0] in self._globals}
        if isinstance(call, ast.MethodCall):
            found |= self._uses(f, call.object, WHOLE)
        for param, arg in zip(callee.decl.params, call.args, strict=False):
            if "out" in param.modifiers and "inout" not in param.modifiers:
                continue  # an out argument is written, not read
            sym = model.symbols.get(id(param))
            wanted = demand_of(live_in, id(sym), ()) if sym is not None else WHOLE
            if not wanted:
                continue
            if sym is not None:
                for part in sorted(wanted):
                    for loc in self._uses(f, arg, frozenset({part})):
                        self.reasons.setdefault(("loc", *loc), Reason(
                            "", ("loc", id(sym), part), f.stmt))
            found |= self._uses(f, arg, wanted)
        return frozenset(found)

    def _callee(self, node: ast.Node, model: SemanticModel) -> FunctionSymbol | None:
        if isinstance(node, ast.Call | ast.MethodCall):
            symbol = model.symbols.get(id(node))
            if isinstance(symbol, FunctionSymbol):
                return symbol
        return None

    def _out_indices(self, call: ast.Call | ast.MethodCall, model: SemanticModel) -> set[int]:
        callee = self._callee(call, model)
        if callee is not None:
            return set(callee.out_params)
        overload = model.overloads.get(id(call))
        return set(overload.out_params) if overload is not None else set()

    def _inout_indices(self, call: ast.Call | ast.MethodCall, model: SemanticModel) -> set[int]:
        callee = self._callee(call, model)
        if callee is not None:
            return {i for i, p in enumerate(callee.decl.params) if "inout" in p.modifiers}
        overload = model.overloads.get(id(call))
        return set(overload.inout_params) if overload is not None else set()

    def _expr_effects(self, expr, model: SemanticModel) -> bool:
        cached = self._expr_effect_cache.get(id(expr))
        if cached is None:
            cached = self._expr_effect_cache[id(expr)] = self._find_effects(expr, model)
        return cached

    def _find_effects(self, expr, model: SemanticModel) -> bool:
        for node in ast.walk(expr):
            if has_side_effect(node, model):
                return True
            if isinstance(node, ast.Call) and node.name in SIDE_EFFECT_CALLS:
                return True
            callee = self._callee(node, model)
            if callee is not None and callee.decl.body is not None and \
                    self.has_effects(callee.decl):
                return True
        return False

    def _object_writes(self, f: _Frame, expr: ast.Node, live: frozenset[Loc]) -> bool:
        """Whether `expr` calls a member function on an object that is read later, or on
        a global one: a member function may change its object (GLSL passes it inout)."""
        for node in ast.walk(expr):
            if not isinstance(node, ast.MethodCall):
                continue
            callee = self._callee(node, f.model)
            if callee is None or callee.decl.body is None or "static" in callee.decl.modifiers:
                continue
            target = self.lvalue(f, node.object)
            if target is None or overlaps(live, target[0], target[1]):
                return True
        return False

    def _writes_global(self, node: ast.Node, model: SemanticModel) -> bool:
        if isinstance(node, ast.Assign):
            target = node.target
        elif isinstance(node, ast.Unary | ast.Postfix) and node.op in ("++", "--"):
            target = node.operand
        else:
            return False
        while isinstance(target, ast.Member | ast.Index | ast.Convert):
            target = target.object if not isinstance(target, ast.Convert) else target.operand
        if not isinstance(target, ast.Identifier):
            return False
        sym = model.symbols.get(id(target))
        return isinstance(sym, Symbol) and sym.kind == "global"

    def _stmt_text(self, node: ast.Node | None) -> str:
        if node is None:
            return "?"
        printer = HlslPrinter()
        if isinstance(node, ast.Declarator):
            text = printer.declarator(node)
        elif isinstance(node, ast.If | ast.While):
            text = f"condition {printer.expr(node.cond)}"
        elif isinstance(node, ast.For):
            text = f"loop condition {printer.expr(node.cond) if node.cond else ''}"
        elif isinstance(node, ast.Switch):
            text = f"switch ({printer.expr(node.expr)})"
        elif isinstance(node, ast.Stmt):
            text = printer.print(node).strip().splitlines()[0]
        else:
            text = printer.print(node).strip()
        return text


_RGBA = str.maketrans("rgba", "xyzw")


def _stripped(expr):
    """The expression under its implicit conversions."""
    while isinstance(expr, ast.Convert):
        expr = expr.operand
    return expr


def _type_at(t: T.Type | None, path: Path) -> T.Type | None:
    for name in path:
        if isinstance(t, T.StructType):
            t = t.field(name)
        else:
            return None
    return t


def _children(t: T.Type | None) -> list[str] | None:
    """The next level of locations below a value: struct fields, vector components."""
    if isinstance(t, T.StructType):
        return [name for name, _ in t.fields]
    if isinstance(t, T.VectorType) and t.size > 1:
        return list("xyzw"[:t.size])
    return None


def _has_assignment(expr: ast.Expr) -> bool:
    return any(isinstance(n, ast.Assign) or (isinstance(n, ast.Unary | ast.Postfix) and
                                             n.op in ("++", "--")) for n in ast.walk(expr))
