"""At most one Python call per LALR reduction: Lark's callback wrappers flattened.

For every reduction Lark calls a chain of wrapper objects: a child filter (drops
punctuation tokens, splices `_rule` children, inserts `[x]` placeholders), then
`ExpandSingleChild` for `?rules`, then the tree builder's method; and it finds the chain
in a dict keyed by `Rule` objects, whose `__hash__` and `__eq__` are Python methods.
Here each chain becomes one generated function that does the same list work inline (or,
where that work is nothing or picking one child, the builder itself or an `itemgetter`),
and each reduce action in the parse table points at a light rule object hashed by identity.
Both the fast lexer's parse and Lark's own (the diagnostic path) use the result.
"""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from operator import itemgetter
from typing import Any

from lark.parse_tree_builder import (
    ChildFilterLALR,
    ChildFilterLALR_NoPlaceholders,
    ExpandSingleChild,
)
from lark.parsers.lalr_analysis import Reduce

_Callback = Callable[[list], Any]


class Expansion:
    """What an anonymous `x*` / `(a b)*` rule builds: only its children, which the parent
    rule's child filter splices in.  Lark builds a full `Tree` here, through three calls."""

    __slots__ = ("children",)

    def __init__(self, children: list) -> None:
        self.children = children


def light_expansions(callbacks: dict) -> None:
    """Point the callbacks of Lark's generated `__...` rules at `Expansion` (about 10%
    of all reductions; the parents always splice these in, never keep them)."""
    for rule, callback in callbacks.items():
        if not rule.origin.name.startswith("__"):
            continue
        if isinstance(callback, functools.partial):
            callbacks[rule] = Expansion
        elif isinstance(getattr(callback, "node_builder", None), functools.partial):
            callback.node_builder = Expansion


class _Origin:
    """The rule's left-hand side, as the parser loops read it (`rule.origin.name`)."""

    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name


class LightRule:
    """What the parser loops read of a `Rule` (its origin's name, its expansion's length),
    hashed and compared by identity (a C-level dict lookup)."""

    __slots__ = ("origin", "expansion", "alias", "options", "order", "rule")

    def __init__(self, rule: Any) -> None:
        # A plain str: Lark's name is a `Token`, whose Python `__eq__` every goto lookup
        # of the parse table would call.
        self.origin = _Origin(sys.intern(str(rule.origin.name)))
        self.expansion = rule.expansion
        self.alias = rule.alias
        self.options = rule.options
        self.order = rule.order
        self.rule = rule

    def __repr__(self) -> str:
        return repr(self.rule)


def _unwrap(callback: Any) -> tuple[list | None, bool, Any]:
    """(the child filter's (index, splice, Nones before) list or None, whether `?rule`
    single-child expansion applies, node builder)."""
    included = None
    if type(callback) is ChildFilterLALR:
        included = list(callback.to_include)
        if callback.append_none:
            included.append((None, False, callback.append_none))
        callback = callback.node_builder
    elif type(callback) is ChildFilterLALR_NoPlaceholders:
        included = [(index, splice, 0) for index, splice in callback.to_include]
        callback = callback.node_builder
    expand_single = isinstance(callback, ExpandSingleChild)
    if expand_single:
        callback = callback.node_builder
    return included, expand_single, callback


def flatten(callback: Any, size: int | None = None, name: str = "reduce") -> _Callback:
    """One callable doing what Lark's wrapper chain around a node builder does, for a rule
    of `size` symbols (None: unknown); chains of another shape (a Lark version with other
    wrappers) are returned unchanged.

    Where the chain's work is trivial no Python function is made at all: a `?rule` that
    passes one child through is a C-level `itemgetter` (about a third of all reductions are
    such unit steps, `unary -> assign -> expr`), and a builder that gets every child as
    it is is called directly.
    """
    included, expand_single, build = _unwrap(callback)
    if isinstance(build, ChildFilterLALR | ChildFilterLALR_NoPlaceholders | ExpandSingleChild):
        return callback  # a chain of another shape: kept as Lark built it
    if included is None and size is not None:
        included = [(index, False, 0) for index in range(size)]
    if included is not None and expand_single and len(included) == 1:
        index, splice, nones = included[0]
        if index is not None and not splice and not nones:
            return itemgetter(index)
    if (not expand_single and included is not None and size is not None
            and included == [(index, False, 0) for index in range(size)]):
        return build
    return _generated(included, expand_single, build, name)


def _generated(included: list | None, expand_single: bool, build: Any, name: str) -> _Callback:
    """The generated function for a chain that filters, splices or pads children.

    A leading splice reuses the spliced expansion's own list, as Lark's filter does: the
    expansion (`x*` built left-recursively) is thrown away after, and appending to it
    keeps a long repetition linear instead of copying it at every item.  Where the rule is
    itself such an expansion (`__x: __x item`), the expansion object is kept as well.
    """
    lines = ["def reduce(c):"]
    spliced = _leading_splice(included)
    if included is None:
        lines.append("    f = c")
    elif spliced is None:
        lines.append(f"    f = [{', '.join(_parts(included))}]")
    elif build is Expansion and not expand_single:
        lines += [f"    e = c[{spliced}]", *_grow("e.children", included[1:]), "    return e"]
        return _compiled(lines, build, name)
    else:
        lines += [f"    f = c[{spliced}].children", *_grow("f", included[1:])]
    if expand_single:
        lines += ["    if len(f) == 1:", "        return f[0]"]
    lines.append("    return build(f)")
    return _compiled(lines, build, name)


def _leading_splice(included: list | None) -> int | None:
    """The index of the child spliced first, when nothing comes before it."""
    if not included:
        return None
    index, splice, nones = included[0]
    return index if index is not None and splice and not nones else None


def _grow(target: str, included: list) -> list[str]:
    """Lines appending the filtered children to the list `target`."""
    parts = _parts(included)
    if not parts:
        return []
    if len(parts) == 1 and not parts[0].startswith("*"):
        return [f"    {target}.append({parts[0]})"]
    return [f"    {target} += [{', '.join(parts)}]"]


def _parts(included: list) -> list[str]:
    """Python expressions for the filtered children, in order (`*` for a splice)."""
    parts: list[str] = []
    for index, splice, nones in included:
        parts += ["None"] * nones
        if index is not None:
            parts.append(f"*c[{index}].children" if splice else f"c[{index}]")
    return parts


def _compiled(lines: list[str], build: Any, name: str) -> _Callback:
    """The function `lines` define, with `build` in its namespace."""
    namespace: dict[str, Any] = {"build": build}
    # Named after the rule, so that profiles and tracebacks tell the reductions apart.
    code = compile("\n".join(lines), f"<reduce {name}>", "exec")
    exec(code, namespace)  # noqa: S102 - code built here from the grammar's shape
    return namespace["reduce"]


def install(callbacks: dict, parse_table: Any) -> None:
    """Flatten every callback and point the table's reduce actions at light rules.

    The table's symbol names are interned, as the lexer's token types and the light rules'
    names are: every action and goto lookup then finds its key by identity, with no string
    comparison.  Idempotent: a table already pointing at light rules is left as it is.
    """
    light: dict[Any, LightRule] = {}
    for state in parse_table.states.values():
        actions = list(state.items())
        state.clear()
        state.update((sys.intern(str(symbol)), action) for symbol, action in actions)
        for terminal, (action, argument) in state.items():
            if action is not Reduce or isinstance(argument, LightRule):
                continue
            rule = light.get(argument)
            if rule is None:
                rule = light[argument] = LightRule(argument)
                name = argument.alias or argument.origin.name
                callbacks[rule] = flatten(callbacks[argument], len(argument.expansion), name)
            state[terminal] = (action, rule)
