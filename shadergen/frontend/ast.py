"""The HLSL syntax tree: plain typed nodes with source spans, and visitor bases.

Nodes are dataclasses whose fields are their children, in source order; the
span never takes part in equality, so `parse(print(tree)) == tree` compares
structure only.  Later stages annotate nodes (types, symbols) in their own
tables keyed by node identity rather than by adding fields here.
"""

from __future__ import annotations

import inspect
import re
from collections.abc import Iterator
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

from shadergen.util.source import Span


class Node:
    """A node; its span is the last field of each node class (see `node`)."""

    __slots__ = ("span",)
    span: Span | None

    _child_fields: ClassVar[tuple[str, ...]] = ()  # every field but the span
    _node_fields: ClassVar[tuple[str, ...]] = ()  # those whose type admits a node

    def children(self) -> Iterator[Node]:
        """Child nodes in source order (lists flattened, None skipped)."""
        return iter(self.child_list())

    def child_list(self) -> list[Node]:
        """`children()` as a new list: the tree walks' inner loop, so it reads only the
        fields that can hold a node (never a name or an operator string)."""
        found: list[Node] = []
        for name in self._node_fields:
            value = getattr(self, name)
            if isinstance(value, Node):
                found.append(value)
            elif value.__class__ is list:
                for item in value:
                    if isinstance(item, Node):
                        found.append(item)
        return found


# the words of a field's annotation that never name a node class
_SCALAR_WORDS = frozenset({"str", "int", "bool", "float", "None", "list"})


def _may_hold_node(annotation: str) -> bool:
    """Whether a field annotated so can hold a node (`Any` can: it is not known not to)."""
    return not set(re.findall(r"\w+", annotation)) <= _SCALAR_WORDS


def _register_children(cls: type[Node]) -> type[Node]:
    """Record which fields may hold nodes, so traversal needs no isinstance probing of strings."""
    cls._child_fields = tuple(f.name for f in fields(cls) if f.name != "span")
    cls._node_fields = tuple(f.name for f in fields(cls)
                             if f.name != "span" and _may_hold_node(str(f.type)))
    return cls


def node(cls: type) -> type:
    """The node class `cls` as a dataclass whose last field is the span: a parameter after
    the others that may also be given by position (`Identifier(name, span)`), as the
    parser does; a keyword argument makes a node's construction about 40% slower.  (A
    call with one positional argument too many gives that one as the span: construct
    nodes with every field or by keyword.)"""
    cls.__annotations__ = {**inspect.get_annotations(cls), "span": "Span | None"}
    cls.span = field(default=None, compare=False, repr=False)
    return _register_children(dataclass(eq=True, slots=True)(cls))


class Stmt(Node):
    __slots__ = ()


class Expr(Node):
    __slots__ = ()


# ---------------------------------------------------------------- types and declarators


@node
class TypeSpec(Node):
    """`float4`, `Texture2D<float4>`, `matrix<float, 4, 4>`, a struct or typedef name."""

    name: str
    args: list[TypeSpec | int] = field(default_factory=list)
    arg_modifiers: list[list[str]] = field(default_factory=list)


@node
class Semantic(Node):
    name: str


@node
class Register(Node):
    """`register(t0)`, `register(b1, space2)`: the identifiers as written."""

    parts: list[str]


@node
class PackOffset(Node):
    """`packoffset(c1.y)`."""

    register: str
    component: str | None = None


@node
class Annotation(Node):
    """One entry of an FX annotation block: `<string UIName = "Gloss";>`."""

    type: TypeSpec
    name: str
    value: Expr | InitList


@node
class InitList(Node):
    items: list[Expr | InitList]


@node
class SamplerStateEntry(Node):
    """One `Filter = MIN_MAG_MIP_LINEAR;` of an FX immediate sampler state block."""

    name: str
    value: Expr | InitList


@node
class Declarator(Node):
    """One name in a declaration, with what follows it: `x[4] : TEXCOORD0 <...> = init`.

    `sampler_state` holds an FX `SamplerState s { ... }` block's entries; the values
    are FX state names (`Wrap`), not expressions of the program, so nothing checks them.
    """

    name: str
    array_dims: list[Expr | None] = field(default_factory=list)
    qualifiers: list[Semantic | Register | PackOffset] = field(default_factory=list)
    annotations: list[Annotation] | None = None
    init: Expr | InitList | None = None
    sampler_state: list[SamplerStateEntry] | None = None


# ---------------------------------------------------------------- top-level declarations


@node
class VarDecl(Node):
    """A global, local, cbuffer member or struct field: `static const float a = 1, b;`."""

    modifiers: list[str]
    type: TypeSpec
    declarators: list[Declarator]
    attributes: list[Attribute] = field(default_factory=list)  # `[[vk::binding(0)]]`


@node
class StructDecl(Stmt):
    """A struct; at top level or in a block.  Member functions follow the fields."""

    name: str
    fields: list[VarDecl]
    methods: list[FunctionDecl] = field(default_factory=list)


@node
class TypedefDecl(Node):
    modifiers: list[str]
    type: TypeSpec
    declarators: list[Declarator]


@node
class BufferDecl(Node):
    """`cbuffer` or `tbuffer`."""

    kind: str
    name: str
    register: Register | None
    members: list[VarDecl]
    attributes: list[Attribute] = field(default_factory=list)


@node
class Attribute(Node):
    """`[numthreads(8, 8, 1)]`, `[unroll]`: the name and its arguments.

    A Vulkan attribute `[[vk::location(0)]]` is named with its scope: `vk::location`.
    """

    name: str
    args: list[Expr] | None = None


@node
class Param(Node):
    modifiers: list[str]
    type: TypeSpec
    name: str
    array_dims: list[Expr | None] = field(default_factory=list)
    qualifiers: list[Semantic | Register | PackOffset] = field(default_factory=list)
    default: Expr | InitList | None = None
    attributes: list[Attribute] = field(default_factory=list)


@node
class FunctionDecl(Node):
    attributes: list[Attribute]
    modifiers: list[str]
    return_type: TypeSpec
    name: str
    params: list[Param]
    qualifiers: list[Semantic | Register | PackOffset]
    body: Block | None


@node
class Pragma(Stmt):
    """A `#pragma` line, kept verbatim (`text` includes the `#`); at top level or in a block."""

    text: str


@node
class RenderTypeBlock(Node):
    items: list[str]


@node
class TessSetting(Node):
    key: str
    value: str


@node
class TessellationBlock(Node):
    """`Tessellation { key = value; ... }`: the tessellator's settings of a surface."""

    settings: list[TessSetting]


@node
class KeywordsBlock(Node):
    sets: list[list[str]]  # each set's names in order; "_" stands for "none of them"


@node
class ShaderConstantBlock(Node):
    members: list[VarDecl]


@node
class TextureResourceBlock(Node):
    members: list[VarDecl]


@node
class TranslationUnit(Node):
    decls: list[Node]


# ---------------------------------------------------------------- statements


@node
class Block(Stmt):
    stmts: list[Stmt]


@node
class DeclStmt(Stmt):
    decl: VarDecl


@node
class ExprStmt(Stmt):
    expr: Expr


@node
class EmptyStmt(Stmt):
    pass


@node
class If(Stmt):
    attributes: list[Attribute]
    cond: Expr
    then: Stmt
    else_: Stmt | None = None


@node
class For(Stmt):
    attributes: list[Attribute]
    init: VarDecl | Expr | None
    cond: Expr | None
    step: Expr | None
    body: Stmt


@node
class While(Stmt):
    attributes: list[Attribute]
    cond: Expr
    body: Stmt


@node
class DoWhile(Stmt):
    attributes: list[Attribute]
    body: Stmt
    cond: Expr


@node
class Case(Node):
    """One group of labels and the statements under it; a `None` label is `default`."""

    labels: list[Expr | None]
    body: list[Stmt]


@node
class Switch(Stmt):
    attributes: list[Attribute]
    expr: Expr
    cases: list[Case]


@node
class Break(Stmt):
    pass


@node
class Continue(Stmt):
    pass


@node
class Return(Stmt):
    value: Expr | None = None


@node
class Discard(Stmt):
    pass


# ---------------------------------------------------------------- expressions

@node
class Identifier(Expr):
    name: str


@node
class Literal(Expr):
    """A literal as written (`1.0f`, `0x1Fu`, `true`, `"text"`); `kind` is int/float/bool/string."""

    kind: str
    text: str


@node
class Binary(Expr):
    op: str
    left: Expr
    right: Expr


@node
class Unary(Expr):
    """Prefix operators: `- + ! ~ ++ --`."""

    op: str
    operand: Expr


@node
class Postfix(Expr):
    """`x++`, `x--`."""

    op: str
    operand: Expr


@node
class Assign(Expr):
    op: str
    target: Expr
    value: Expr


@node
class Conditional(Expr):
    cond: Expr
    then: Expr
    else_: Expr


@node
class Comma(Expr):
    exprs: list[Expr]


@node
class Call(Expr):
    """A call of a function or intrinsic by name: `dot(a, b)`; a static member function
    is named with its struct: `Test::scale(a)` has the name `Test::scale`."""

    name: str
    args: list[Expr]


@node
class Construct(Expr):
    """`float4(p, 1)`."""

    type: TypeSpec
    args: list[Expr]


@node
class Cast(Expr):
    """`(float3)x`, `(MyStruct)0`."""

    type: TypeSpec
    array_dims: list[Expr | None]
    operand: Expr


@node
class Member(Expr):
    """`a.b`: a field, a swizzle or a matrix swizzle; semantic analysis tells which."""

    object: Expr
    name: str


@node
class Index(Expr):
    object: Expr
    index: Expr


@node
class MethodCall(Expr):
    """`tex.Sample(s, uv)`."""

    object: Expr
    method: str
    args: list[Expr]


@node
class Convert(Expr):
    """An implicit conversion made explicit by semantic analysis (never written by users).

    `kind` is splat, truncate, convert (component type) or reshape (vector <->
    matrix); `type` is the target, a `shadergen.types.Type`.  HLSL printing
    leaves it implicit; translators to stricter languages spell it out.
    """

    kind: str
    type: Any
    operand: Expr


# ---------------------------------------------------------------- traversal


class NodeVisitor:
    """Calls `visit_<ClassName>` for a node, or `generic_visit` (visit the children)."""

    def visit(self, node: Node) -> Any:
        method = getattr(self, "visit_" + type(node).__name__, None)
        if method is None:
            return self.generic_visit(node)
        return method(node)

    def generic_visit(self, node: Node) -> None:
        for child in node.children():
            self.visit(child)


class NodeTransformer(NodeVisitor):
    """A visitor whose `visit_*` methods return a replacement (None deletes it from a list)."""

    def generic_visit(self, node: Node) -> Node:
        for name in node._node_fields:
            value = getattr(node, name)
            if isinstance(value, Node):
                setattr(node, name, self.visit(value))
            elif isinstance(value, list):
                new_items = []
                for item in value:
                    if isinstance(item, Node):
                        item = self.visit(item)
                        if item is None:
                            continue
                    new_items.append(item)
                value[:] = new_items
        return node


def walk(root: Node) -> Iterator[Node]:
    """Every node under `root`, parents before children, in source order."""
    stack = [root]
    pop = stack.pop
    while stack:
        current = pop()
        yield current
        found = current.child_list()
        if found:
            found.reverse()
            stack += found


def dump(root: Node) -> str:
    """An indented, span-free text form of a tree, for golden files and debugging.

    Scalar fields print inline (`Binary op='+'`); node fields print below,
    labelled with the field name; empty lists and None fields are left out.
    """
    lines: list[str] = []

    def scalar(value: Any) -> str:
        if isinstance(value, list):
            return "[" + ", ".join(scalar(v) for v in value) + "]"
        return repr(value)

    def is_tree(value: Any) -> bool:
        if isinstance(value, Node):
            return True
        return isinstance(value, list) and any(isinstance(v, Node) for v in value)

    def emit(current: Node, depth: int, label: str) -> None:
        pad = "  " * depth
        inline = [f"{name}={scalar(getattr(current, name))}" for name in current._child_fields
                  if not is_tree(getattr(current, name))
                  and getattr(current, name) not in (None, [])]
        lines.append(f"{pad}{label}{type(current).__name__}"
                     + (" " + " ".join(inline) if inline else ""))
        for name in current._child_fields:
            value = getattr(current, name)
            if isinstance(value, Node):
                emit(value, depth + 1, f"{name}: ")
            elif is_tree(value):
                for index, item in enumerate(value):
                    if isinstance(item, Node):
                        emit(item, depth + 1, f"{name}[{index}]: ")
                    else:
                        lines.append(f"{pad}  {name}[{index}]: {scalar(item)}")

    emit(root, 0, "")
    return "\n".join(lines) + "\n"
