"""Surface blocks to plain HLSL, with every binding and cbuffer offset made explicit.

`ShaderConstant` becomes `cbuffer Material : register(b2)`; `TextureResource`
members become textures bound from `t0` on, in declaration order; user
textures, samplers and cbuffers without a register get the next free one in the
surface's range (`semantics/registers.py`: b8-b13, t0-t63, s5-s11, u0-u3).
Registers are assigned once per surface, over everything it declares, so a
resource binds to the same slot in every pass and mesh type however much of the
program a stage keeps.  Every cbuffer member gets an explicit `packoffset` from
the fxc packing rules (`layout.py`): glslang's own default packing differs after
arrays and matrices, and explicit offsets make every compiler agree with the
reflection.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from shadergen.analysis.selection import Item, ProgramIndex
from shadergen.codegen.layout import PackedBuffer, PackedMember, pack_cbuffer
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.registers import REGISTER_RANGES, register_word
from shadergen.util.diagnostics import CompileError, Diagnostic

MATERIAL_CBUFFER = "Material"
MATERIAL_REGISTER = "b2"
FIRST_MATERIAL_TEXTURE = REGISTER_RANGES["surface"]["t"][0]
_REGISTER_CLASS = {"cbuffer": "b", "tbuffer": "t", "texture": "t", "sampler": "s", "uav": "u"}


@dataclass(frozen=True)
class Binding:
    """A resource a shader binds: its name, what it is, and its register (`t1`, `s0`)."""

    name: str
    kind: str  # cbuffer, tbuffer, texture, sampler, uav
    register: str
    type: str

    @property
    def slot(self) -> int:
        return int(self.register[1:])


@dataclass(frozen=True)
class CBufferLayout:
    name: str
    register: str
    packed: PackedBuffer


class Lowered:
    """What one item prints as, the bindings it declares and the cbuffer layout, if any.

    The declaration is built when first read (`build`, once): the GLSL translator reads
    only the bindings and the layout, and building a declaration copies its nodes."""

    __slots__ = ("bindings", "layout", "_build", "_decl")

    def __init__(self, build: Callable[[], ast.Node], bindings: list[Binding],
                 layout: CBufferLayout | None = None) -> None:
        self.bindings = bindings
        self.layout = layout
        self._build: Callable[[], ast.Node] | None = build
        self._decl: ast.Node | None = None

    @property
    def decl(self) -> ast.Node:
        if self._build is not None:
            self._decl, self._build = self._build(), None
        assert self._decl is not None
        return self._decl


def _resource_kind(t: T.Type) -> str | None:
    if isinstance(t, T.SamplerType):
        return "sampler"
    if isinstance(t, T.ArrayType):
        return _resource_kind(t.element)
    if isinstance(t, T.ResourceType):
        return "uav" if t.kind.startswith(("RW", "Append", "Consume")) else "texture"
    return None


def _explicit_register(declarator: ast.Declarator | ast.BufferDecl) -> str | None:
    qualifiers = ([declarator.register] if isinstance(declarator, ast.BufferDecl)
                  else declarator.qualifiers)
    for qualifier in qualifiers:
        if isinstance(qualifier, ast.Register) and qualifier.parts:
            return register_word(qualifier.parts)
    return None


def _plain(declarator: ast.Declarator, *qualifiers: ast.Node) -> ast.Declarator:
    """The declarator without semantics, annotations or initializer, with `qualifiers`."""
    return dataclasses.replace(declarator, qualifiers=list(qualifiers), annotations=None,
                               init=None)


class Lowering:
    """Lowers every item of a program index; ask it per item with `lowered(item)`.

    Registers are assigned to every item up front, in index order (so a slot never
    depends on what a stage reaches); the lowered declaration and cbuffer layout of an
    item are built when first asked for, so a translation builds only those it prints."""

    def __init__(self, index: ProgramIndex) -> None:
        self.diagnostics: list[Diagnostic] = []
        self._used: dict[str, set[int]] = {c: set() for c in "btsu"}
        self._results: dict[int, Lowered] = {}
        self._items: dict[int, Item] = {}  # every item with its registers, in assigned order
        self._registers: dict[int, list[str]] = {}
        for item in index.items:  # explicit registers first, so assigned ones avoid them
            for register, count in self._explicit(item):
                first = int(register[1:])
                self._used[register[0]].update(range(first, first + count))
        for item in index.items:
            self._assign(item)

    def lowered(self, item: Item) -> Lowered:
        """Items added to the index later (a pass's default lighting) get registers on demand."""
        key = id(item)
        if key not in self._registers:
            self._assign(item)
        found = self._results.get(key)
        if found is None:
            found = self._results[key] = self._lower(item, iter(self._registers[key]))
        return found

    def surface_binding(self, name: str) -> Binding | None:
        """The binding a surface resource has in every variant, bound there or not."""
        return next((b for lowered in self._every() for b in lowered.bindings
                     if b.name == name and b.kind != "cbuffer"), None)

    def material_offset(self, name: str) -> int | None:
        """A material constant's offset in `Material`, fixed per surface."""
        return next((m.offset for lowered in self._every()
                     if lowered.layout is not None and lowered.layout.name == MATERIAL_CBUFFER
                     for m in lowered.layout.packed.members if m.name == name), None)

    def _every(self) -> Iterator[Lowered]:
        return (self.lowered(item) for item in list(self._items.values()))

    def _assign(self, item: Item) -> None:
        """The registers of the item's resources, in declaration order (`_lower` takes them)."""
        decl = item.decl
        registers: list[str] = []
        if isinstance(decl, ast.BufferDecl):
            registers.append(_explicit_register(decl) or
                             self._take(_REGISTER_CLASS[decl.kind]))
        elif _constant_buffer(decl):
            registers.append(_explicit_register(decl.declarators[0]) or self._take("b"))
        elif _binds_resources(decl):
            for declarator in decl.declarators:
                kind = _declarator_kind(item, declarator)
                if kind is not None:
                    registers.append(_explicit_register(declarator) or self._take(
                        _REGISTER_CLASS[kind],
                        FIRST_MATERIAL_TEXTURE if item.in_texture_block else None,
                        _slots(item, declarator)))
        self._items[id(item)] = item
        self._registers[id(item)] = registers

    def _explicit(self, item: Item) -> list[tuple[str, int]]:
        """The registers the item's declarations name, each with how many slots it takes."""
        decl = item.decl
        found: list[tuple[str | None, int]] = []
        if isinstance(decl, ast.BufferDecl) and _explicit_register(decl):
            found.append((_explicit_register(decl), 1))
        elif isinstance(decl, ast.VarDecl):
            found += [(r, _slots(item, d)) for d in decl.declarators
                      if (r := _explicit_register(d))]
        elif isinstance(decl, ast.ShaderConstantBlock):
            found.append((MATERIAL_REGISTER, 1))
        return [(r, n) for r, n in found if r and r[0] in self._used and r[1:].isdigit()]

    def _take(self, register_class: str, start: int | None = None, count: int = 1) -> str:
        """The first of `count` consecutive free registers of the class, from the surface
        range's first."""
        slot = REGISTER_RANGES["surface"][register_class][0] if start is None else start
        used = self._used[register_class]
        while any(s in used for s in range(slot, slot + count)):
            slot += 1
        used.update(range(slot, slot + count))
        return f"{register_class}{slot}"

    def _lower(self, item: Item, registers: Iterator[str]) -> Lowered:
        decl = item.decl
        if isinstance(decl, ast.ShaderConstantBlock):
            return self._cbuffer(item, "cbuffer", MATERIAL_CBUFFER, MATERIAL_REGISTER,
                                 decl.members, decl.span)
        if isinstance(decl, ast.BufferDecl):
            return self._cbuffer(item, decl.kind, decl.name, next(registers), decl.members,
                                 decl.span)
        if _constant_buffer(decl):  # `ConstantBuffer<T> cb`: `cbuffer cb { T cb; }`
            assert isinstance(decl, ast.VarDecl) and decl.type.args
            declarator = decl.declarators[0]
            member = ast.VarDecl([], decl.type.args[0], [declarator], span=decl.span)
            return self._cbuffer(item, "cbuffer", declarator.name, next(registers), [member],
                                 decl.span)
        if _binds_resources(decl):
            return self._resources(item, decl, registers)
        return Lowered(lambda: decl, [])

    def _resources(self, item: Item, decl: ast.VarDecl, registers: Iterator[str]) -> Lowered:
        registered: list[tuple[ast.Declarator, str | None]] = []
        bindings = []
        for declarator in decl.declarators:
            kind = _declarator_kind(item, declarator)
            if kind is None:
                registered.append((declarator, None))
                continue
            register = next(registers)
            registered.append((declarator, register))
            symbol_type = item.model.symbols[id(declarator)].type
            bindings.append(Binding(declarator.name, kind, register, str(symbol_type)))

        def build() -> ast.Node:
            return dataclasses.replace(decl, declarators=[
                d if register is None else _plain(d, ast.Register([register]))
                for d, register in registered])
        return Lowered(build, bindings)

    def _cbuffer(self, item: Item, kind: str, name: str, register: str,
                 members: list[ast.VarDecl], span) -> Lowered:
        entries: list[tuple[str, T.Type, bool]] = []
        for member in members:
            for declarator in member.declarators:
                symbol = item.model.symbols.get(id(declarator))
                member_type = symbol.type if symbol is not None else T.FLOAT
                if _resource_kind(member_type) is not None:
                    raise CompileError(Diagnostic.error(
                        f"the {member_type} '{declarator.name}' declared inside {kind} "
                        f"'{name}' is not supported (fxc and glslang take it as a global "
                        "of its own: declare it outside the block)", declarator.span))
                entries.append((declarator.name, member_type, "row_major" in member.modifiers))
        packed = pack_cbuffer(entries)

        def build() -> ast.Node:
            by_name: dict[str, PackedMember] = {m.name: m for m in packed.members}
            lowered_members = []
            for member in members:
                declarators = [
                    _plain(d, ast.PackOffset(*_split(by_name[d.name].packoffset())))
                    for d in member.declarators
                ]
                modifiers = [m for m in member.modifiers if m in ("row_major", "column_major")]
                lowered_members.append(dataclasses.replace(member, modifiers=modifiers,
                                                           declarators=declarators))
            return ast.BufferDecl(kind, name, ast.Register([register]), lowered_members,
                                  span=span)
        binding = Binding(name, kind, register, kind)
        return Lowered(build, [binding], CBufferLayout(name, register, packed))


def _constant_buffer(decl: ast.Node) -> bool:
    """`ConstantBuffer<T> cb : register(b1);` (SM 5.1): a cbuffer at that register holding
    one T named `cb`, read as `cb.field` (the checker types `cb` as T). An array of them
    (a D3D12 descriptor range) is not one."""
    return _binds_resources(decl) and decl.type.name == "ConstantBuffer" and \
        bool(decl.type.args) and isinstance(decl.type.args[0], ast.TypeSpec) and \
        len(decl.declarators) == 1 and not decl.declarators[0].array_dims


def _binds_resources(decl: ast.Node) -> bool:
    """A global that is no static or groupshared variable: its resources take registers."""
    return isinstance(decl, ast.VarDecl) and "static" not in decl.modifiers and \
        "groupshared" not in decl.modifiers


def _declarator_kind(item: Item, declarator: ast.Declarator) -> str | None:
    """The register kind of the resource one declarator declares; None for a value."""
    symbol = item.model.symbols.get(id(declarator))
    return _resource_kind(symbol.type) if symbol is not None else None


def _slots(item: Item, declarator: ast.Declarator) -> int:
    """How many consecutive registers the declarator's resource takes: one per element of
    a sized array (`Texture2D t[4]` at t2 is t2..t5), else one."""
    symbol = item.model.symbols.get(id(declarator))
    t, count = symbol.type if symbol is not None else None, 1
    while isinstance(t, T.ArrayType):
        count *= t.size or 1
        t = t.element
    return count


def _split(offset: str) -> tuple[str, str | None]:
    register, _, component = offset.partition(".")
    return register, component or None
