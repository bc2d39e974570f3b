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
        self.origin = _Origin(str(rule.origin.name))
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
    """The generated function for a chain that filters, splices or pads children."""
    lines = ["def reduce(c):"]
    if included is None:
        lines.append("    f = c")
    else:
        lines += _filter_lines(included)
    if expand_single:
        lines += ["    if len(f) == 1:", "        return f[0]"]
    lines.append("    return build(f)")
    namespace: dict[str, Any] = {"build": build}
    # Named after the rule, so that profiles and tracebacks tell the reductions apart.
    code = compile("\n".join(lines), f"<reduce {name}>", "exec")
    exec(code, namespace)  # noqa: S102 - code built here from the grammar's shape
    return namespace["reduce"]


def _filter_lines(included: list) -> list[str]:
    """Lines building the filtered child list `f` from the rule's children `c`.

    A leading splice reuses the spliced expansion's own list, as Lark's filter does: the
    expansion (`x*` built left-recursively) is thrown away after, and appending to it
    keeps a long repetition linear instead of copying it at every item.
    """
    parts: list[str] = []
    lines: list[str] = []
    if included and included[0][0] is not None and included[0][1] and not included[0][2]:
        first_index = included[0][0]
        lines.append(f"    f = c[{first_index}].children")
        included = included[1:]
        for index, splice, nones in included:
            parts += ["None"] * nones
            if index is not None:
                parts.append(f"*c[{index}].children" if splice else f"c[{index}]")
        if len(parts) == 1 and not parts[0].startswith("*"):
            lines.append(f"    f.append({parts[0]})")
        elif parts:
            lines.append(f"    f += [{', '.join(parts)}]")
        return lines
    for index, splice, nones in included:
        parts += ["None"] * nones
        if index is not None:
            parts.append(f"*c[{index}].children" if splice else f"c[{index}]")
    return [f"    f = [{', '.join(parts)}]"]


def install(callbacks: dict, parse_table: Any) -> None:
    """Flatten every callback and point the table's reduce actions at light rules.

    Idempotent: a table already pointing at light rules is left as it is.
    """
    light: dict[Any, LightRule] = {}
    for state in parse_table.states.values():
        for terminal, (action, argument) in state.items():
            if action is not Reduce or isinstance(argument, LightRule):
                continue
            rule = light.get(argument)
            if rule is None:
                rule = light[argument] = LightRule(argument)
                name = argument.alias or argument.origin.name
                callbacks[rule] = flatten(callbacks[argument], len(argument.expansion), name)
            state[terminal] = (action, rule)
