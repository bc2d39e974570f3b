"""Which declarations a stage program contains: reachability from its entry functions.

A vertex shader needs `vtxFunc` and what it reaches; a pixel shader needs
`sufFunc`, the pass's lighting function and what they reach.  This works at
declaration granularity (a function, a struct, a global, a whole cbuffer, one
`TextureResource` member) over the symbols semantic analysis resolved, so a
stage never carries the other stage's functions or resources.  Statement- and
field-level pruning is a later, finer stage; this one only assembles programs.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.stage_rules import pixel_only_in

SIDE_EFFECT_CALLS = frozenset({"clip", "abort", "errorf", "printf"})
_RW_METHODS = frozenset({"Append", "Store", "Store2", "Store3", "Store4"})


@dataclass(eq=False, slots=True)
class Item:
    """One selectable declaration: where it came from and what it declares."""

    decl: ast.Node
    origin: str  # "engine", "user" or "lighting" (a pass's default lighting function)
    model: SemanticModel
    names: tuple[str, ...]
    order: int
    in_texture_block: bool = False  # a `TextureResource` member: a material texture

    @property
    def is_function(self) -> bool:
        return isinstance(self.decl, ast.FunctionDecl)


def _declared_names(decl: ast.Node) -> tuple[str, ...]:
    kind = decl.__class__  # compared exactly: no declaration class has subclasses
    if kind is ast.FunctionDecl or kind is ast.StructDecl:
        return (decl.name,)
    if kind is ast.VarDecl or kind is ast.TypedefDecl:
        return tuple([d.name for d in decl.declarators])
    if kind is ast.BufferDecl or kind is ast.ShaderConstantBlock:
        return tuple([d.name for m in decl.members for d in m.declarators])
    return ()


def _declaring_nodes(decl: ast.Node) -> list[ast.Node]:
    """The nodes of a declaration a symbol resolved elsewhere can point at: the
    declaration, its declarators and member functions, and the declarations holding
    them (a cbuffer's members, a struct's fields).  Never what is inside a function, an
    initializer or a type (walking every body of a large include was most of the index's
    time, then big constant tables)."""
    kind = decl.__class__
    if kind is ast.VarDecl or kind is ast.TypedefDecl:  # the commonest: no search
        return [decl, *decl.declarators]
    if kind not in _HOLDS_DECLARATIONS:
        return [decl]
    found: list[ast.Node] = [decl]
    for child in decl.child_list():  # a struct's fields and methods, a block's members
        if child.__class__ in _DECLARING:
            found += _declaring_nodes(child)
    return found


# declarations whose children may declare names (a cbuffer's members, a struct's fields
# and methods, ...; node classes compared exactly: none of them has subclasses)
_HOLDS_DECLARATIONS = frozenset({ast.VarDecl, ast.TypedefDecl, ast.BufferDecl, ast.StructDecl,
                                 ast.ShaderConstantBlock, ast.TextureResourceBlock})
# what a symbol can point at, and what holds those
_DECLARING = _HOLDS_DECLARATIONS | {ast.Declarator, ast.FunctionDecl}


# top-level blocks that declare nothing a program selects
_NOT_ITEMS = (ast.RenderTypeBlock, ast.TessellationBlock, ast.KeywordsBlock, ast.Pragma)


@dataclass
class ProgramIndex:
    """Every item of the engine include, the surface and any default lighting, indexed."""

    items: list[Item] = field(default_factory=list)
    owner: dict[int, Item] = field(default_factory=dict)
    types: dict[str, Item] = field(default_factory=dict)
    by_name: dict[str, list[Item]] = field(default_factory=dict)  # in `items` order
    # id(item) -> the items it uses, worked out once however many stages select it (until
    # a unit is added)
    used: dict[int, list[Item]] = field(default_factory=dict, repr=False)
    # whether a struct or typedef is named like a numeric type (`struct float4`): the
    # checker records no use of a numeric type name, so then only the walk finds its uses
    numeric_named: bool = False

    def add_unit(self, unit: ast.TranslationUnit, origin: str, model: SemanticModel) -> None:
        self.used.clear()  # a type name may now name one of the new unit's items
        for decl in unit.decls:
            if isinstance(decl, ast.TextureResourceBlock):
                for member in decl.members:  # each texture binds on its own
                    self._add(member, origin, model, in_texture_block=True)
            elif not isinstance(decl, _NOT_ITEMS):
                self._add(decl, origin, model)

    def _add(self, decl: ast.Node, origin: str, model: SemanticModel,
             in_texture_block: bool = False) -> None:
        item = Item(decl, origin, model, _declared_names(decl), len(self.items),
                    in_texture_block)
        self.items.append(item)
        for name in item.names:
            found = self.by_name.setdefault(name, [])
            if not found or found[-1] is not item:  # `float a, a;` names it once
                found.append(item)
        for node in _declaring_nodes(decl):
            self.owner[id(node)] = item
        if isinstance(decl, ast.StructDecl):
            self._add_type(decl.name, item)
        elif isinstance(decl, ast.TypedefDecl):
            for declarator in decl.declarators:
                self._add_type(declarator.name, item)

    def _add_type(self, name: str, item: Item) -> None:
        self.types[name] = item
        if T.numeric_type_by_name(name) is not None:
            self.numeric_named = True

    def named(self, name: str, origins: Iterable[str] | None = None) -> list[Item]:
        found = self.by_name.get(name, [])
        if origins is None:
            return list(found)
        wanted = set(origins)
        return [i for i in found if i.origin in wanted]

    def references(self, item: Item, decl: ast.Node | None = None) -> list[tuple[Item, ast.Node]]:
        """The items `item` (or `decl`, a pruned copy of it) uses, each with its first use
        in source order (a walk of the tree: `uses_of` is the quick way to the items)."""
        found: dict[int, tuple[Item, ast.Node]] = {}
        stack = [decl if decl is not None else item.decl]
        while stack:  # `ast.walk` inlined: parents first, in source order
            node = stack.pop()
            below = node.child_list()
            if below:
                below.reverse()
                stack += below
            kind = node.__class__
            if kind is ast.TypeSpec or kind is ast.Identifier or kind is ast.Call:
                self._note_use(item, node, found)
        return list(found.values())

    def uses_of(self, item: Item) -> list[Item]:
        """The items `item` uses (those of `references`, in no particular order), from the
        uses the checker recorded in its declaration: no walk of its tree."""
        used = self.used.get(id(item))
        if used is None:
            recorded = None if self.numeric_named else _recorded_uses(item)
            if recorded is None:  # a declaration its model did not check
                used = [target for target, _ in self.references(item)]
            else:
                found: dict[int, tuple[Item, ast.Node]] = {}
                types, owner = self.types, self.owner
                for node in recorded:
                    # `_note_use`'s type-name and variable cases inline: most uses are type
                    # names, most of them built-in (`float4`: no item), then variables
                    kind = node.__class__
                    if kind is ast.TypeSpec:
                        target = types.get(node.name)
                    elif kind is ast.Declarator:
                        target = owner.get(id(node))
                    else:
                        self._note_use(item, node, found)
                        continue
                    if target is not None and target is not item:
                        found.setdefault(id(target), (target, node))
                used = [target for target, _ in found.values()]
            self.used[id(item)] = used
        return used

    def _note_use(self, item: Item, node: ast.Node,
                  found: dict[int, tuple[Item, ast.Node]]) -> None:
        """Adds the item a type name, name or call names (a call: every overload of it)."""
        target: Item | None = None
        if node.__class__ is ast.TypeSpec:
            target = self.types.get(node.name)
        else:
            symbol = item.model.symbols.get(id(node))
            if symbol is None:
                return
            declared = getattr(symbol, "decl", None) or getattr(symbol, "node", None)
            if declared is not None:
                target = self.owner.get(id(declared))
            if node.__class__ is ast.Call and target is not None and target.is_function:
                for overload in self.named(node.name, [target.origin]):
                    if overload is not target and overload.is_function:
                        found.setdefault(id(overload), (overload, node))
        if target is not None and target is not item:
            found.setdefault(id(target), (target, node))


def _recorded_uses(item: Item) -> list[ast.Node] | None:
    """What the checker recorded as used in an item's declaration (a cbuffer: and in each
    of its members), or None where it has no record of it."""
    uses, decl = item.model.uses, item.decl
    recorded = uses.get(id(decl))
    if recorded is None or decl.__class__ not in _BLOCKS:
        return recorded
    parts = [recorded] + [uses.get(id(member)) for member in decl.members]
    if any(part is None for part in parts):
        return None
    return [node for part in parts for node in part]


# an item declaring a block of members, whose uses the checker records member by member
_BLOCKS = frozenset({ast.BufferDecl, ast.ShaderConstantBlock})


@dataclass(eq=False)
class Selection:
    """The items one stage contains, in declaration order, and why each was taken."""

    items: list[Item]
    index: ProgramIndex
    roots: Sequence[Item]
    skip: set[int]  # the ids of the excluded items
    view: Mapping[int, ast.Node]

    @functools.cached_property
    def chosen(self) -> set[int]:
        return {id(i) for i in self.items}

    @functools.cached_property
    def reason(self) -> dict[int, ast.Node | None]:
        """id(item) -> the use that brought it in (None for a root): only diagnostics ask,
        so it is found then, by the walk in source order that decides which use is first."""
        reason: dict[int, ast.Node | None] = {}
        work = self._roots(reason)
        while work:
            item = work.pop()
            for target, node in self.index.references(item, self.view.get(id(item))):
                if id(target) not in reason and id(target) not in self.skip:
                    reason[id(target)] = node
                    work.append(target)
        return reason

    def _roots(self, reached: dict[int, ast.Node | None]) -> list[Item]:
        work: list[Item] = []
        for root in self.roots:
            if id(root) not in reached and id(root) not in self.skip:
                reached[id(root)] = None
                work.append(root)
        return work

    def contains(self, item: Item) -> bool:
        return id(item) in self.chosen

    def by_origin(self, origin: str) -> list[Item]:
        return [i for i in self.items if i.origin == origin]

    def used_node(self, item: Item) -> ast.Node | None:
        return self.reason.get(id(item))


def select(index: ProgramIndex, roots: Sequence[Item], excluded: Iterable[Item] = (),
           view: Mapping[int, ast.Node] | None = None) -> Selection:
    """The closure of `roots` under references, leaving out `excluded` (what a template defines).

    `view` maps an item to its pruned copy: references are then those the copy keeps.  The
    closure does not depend on the order uses are found in, so it takes each item's uses
    from the checker's record (`ProgramIndex.uses_of`); which use brought an item in is
    worked out only when asked (`Selection.reason`).
    """
    view = view or {}
    selection = Selection([], index, roots, {id(i) for i in excluded}, view)
    reached: dict[int, ast.Node | None] = {}
    work = selection._roots(reached)
    skip = selection.skip
    while work:
        item = work.pop()
        copy = view.get(id(item))
        if copy is None:
            used = index.uses_of(item)
        else:
            used = [target for target, _ in index.references(item, copy)]
        for target in used:
            if id(target) not in reached and id(target) not in skip:
                reached[id(target)] = None
                work.append(target)
    # the index is in declaration order
    selection.items = [i for i in index.items if id(i) in reached]
    return selection


def side_effects(selection: Selection) -> list[ast.Node]:
    """`discard`, `clip` and writes to RW resources in the selected functions.

    A pass that needs no pixel output (depth) still runs its pixel shader for
    these: an alpha-tested surface must keep its alpha test.
    """
    return [node for item in selection.items if item.is_function
            for node in ast.walk(item.decl) if has_side_effect(node, item.model)]


def pixel_only(selection: Selection) -> list[tuple[ast.Node, str]]:
    """Uses of pixel-shader-only operations, with their spelling, for a vertex stage."""
    return [found for item in selection.items if item.is_function
            for found in pixel_only_in(item.decl, item.model)]


def has_side_effect(node: ast.Node, model: SemanticModel) -> bool:
    """Whether this one node (not its children) has an effect beyond its value."""
    if isinstance(node, ast.Discard):
        return True
    if isinstance(node, ast.Call):
        return node.name in SIDE_EFFECT_CALLS or node.name.startswith("Interlocked")
    if isinstance(node, ast.MethodCall):
        rw_method = node.method in _RW_METHODS or node.method.startswith("Interlocked")
        return rw_method and _is_rw(model.type_of(node.object))
    if isinstance(node, ast.Assign) and isinstance(node.target, ast.Index):
        return _is_rw(model.type_of(node.target.object))
    return False


def _is_rw(t: T.Type | None) -> bool:
    return isinstance(t, T.ResourceType) and t.kind.startswith(("RW", "Append", "Consume"))
