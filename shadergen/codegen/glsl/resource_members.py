"""Structs with resource members: which global resource each member stands for.

GLSL structs hold no textures, samplers, images or buffers, and HLSL (fxc, glslang)
requires every resource to resolve statically to one of the program's globals.  So a
struct's resource members are no GLSL fields (its GLSL struct keeps the data members)
and every use of one (`m.depth.Load(c)`, `m.tex.Sample(m.smp, uv)`) reads the global
it is bound to:

- a local's members are bound by plain assignments `local.member = GLOBAL;` (a global
  resource, or a member of another bound struct) and whole-struct copies (`S b = a;`,
  `b = a;`, `b.inner = a;`), initializer lists and results of calls (`S b = make();`,
  bound as the returned local is in the copy of the function the call calls), each a
  statement of the block that declares the local, so that it runs whenever it exists;
- a parameter's members are bound by the calls: `specialize.py` prints the function once
  per set of globals its calls bind, keyed `param.member` (nested: `param.inner.member`).

A member bound to two different globals, assigned under control flow or inside an
expression, or used without being assigned, and such structs as globals, arrays,
`out`/`inout` parameters, or results that are not a variable (or differ between
`return`s) are `GlslError`s naming them: a guess could read the wrong texture.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from shadergen.codegen.glsl.printer import GlslError
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol

Path = tuple[str, ...]
# (call, the function called, the function calling, its copy's binding) -> the key of the
# copy of the function called that the call calls (`specialize.py`)
CallKey = Callable[[ast.Call, ast.FunctionDecl, ast.Node, dict[str, str]],
                   tuple[tuple[str, str], ...]]


def is_resource(t: T.Type | None) -> bool:
    return isinstance(t, T.ResourceType | T.SamplerType)


def resource_leaves(t: T.Type | None) -> list[Path]:
    """The field paths of a struct type's resource members (nested structs followed)."""
    if not isinstance(t, T.StructType):
        return []
    found: list[Path] = []
    for name, field_type in t.fields:
        if is_resource(field_type):
            found.append((name,))
        else:
            found += [(name, *inner) for inner in resource_leaves(field_type)]
    return found


def holds_resources(t: T.Type | None) -> bool:
    """A struct with a resource member somewhere inside it (arrays of it looked through;
    an array member is not a resource member: `_opaque` counts those too)."""
    return bool(resource_leaves(_element(t)))


def _element(t: T.Type | None) -> T.Type | None:
    """The element of an array (of arrays), else `t` itself."""
    while isinstance(t, T.ArrayType):
        t = t.element
    return t


def data_type(t: T.Type) -> T.Type:
    """A struct type as GLSL holds it: without its resource members, nested ones too."""
    if not holds_resources(t) or not isinstance(t, T.StructType):
        return t
    return T.StructType(t.name, tuple((name, data_type(field)) for name, field in t.fields
                                      if not is_resource(field)))


@dataclass
class DataPart:
    """An initializer list of a struct with resource members split in two: the GLSL struct
    (data members only) and its list, and the items that bind resource members (a
    resource, or a whole struct copied) by member path."""

    type: T.StructType
    init: ast.InitList
    resources: list[tuple[Path, ast.Expr, T.Type]]


def data_part(t: T.StructType, init: ast.InitList) -> DataPart:
    """`{ 0.5, colors, linearSampler }` of `Pair`: `Pair(0.5)` and (tex, colors), (smp,
    linearSampler).  The items must match the fields one to one (inner braces for
    structs with resource members inside), since a resource fills no components."""
    if len(init.items) != len(t.fields):
        raise GlslError(f"an initializer list of struct '{t.name}' with resource members "
                        f"that does not give each of its {len(t.fields)} members one item",
                        init)
    fields: list[tuple[str, T.Type]] = []
    items: list[ast.Expr | ast.InitList] = []
    resources: list[tuple[Path, ast.Expr, T.Type]] = []
    for (name, field_type), item in zip(t.fields, init.items, strict=True):
        if is_resource(field_type) or holds_resources(field_type) and \
                not isinstance(item, ast.InitList):
            if isinstance(item, ast.InitList):
                raise GlslError(f"an initializer list for the resource member '{name}'", item)
            resources.append(((name,), item, field_type))
            if is_resource(field_type):
                continue
            field_type = data_type(field_type)
        elif holds_resources(field_type):
            assert isinstance(field_type, T.StructType) and isinstance(item, ast.InitList)
            inner = data_part(field_type, item)
            if not inner.type.fields:
                raise GlslError(f"an initializer list of the member '{name}' of struct "
                                f"'{field_type.name}', which holds resources only", item)
            resources += [((name, *path), value, vt) for path, value, vt in inner.resources]
            field_type, item = inner.type, inner.init
        fields.append((name, field_type))
        items.append(item)
    return DataPart(T.StructType(t.name, tuple(fields)),
                    ast.InitList(items, span=init.span), resources)


def _path(node: ast.Expr) -> tuple[ast.Identifier, Path] | None:
    """`a.b.c` as (a, ("b", "c")); None for anything that is not a chain of fields."""
    names: list[str] = []
    while isinstance(node, ast.Member):
        names.append(node.name)
        node = node.object
    if not isinstance(node, ast.Identifier):
        return None
    return node, tuple(reversed(names))


def _spelled(named: ast.Identifier | Symbol, path: Path) -> str:
    """`a.b.c`: a local's or parameter's member path as the source spells it."""
    return ".".join([named.name, *path])


@dataclass
class Bindings:
    """One function body's locals: (id(local symbol), member path) -> what the member
    stands for (a global's name, or `param.path` of a parameter of the function, which
    each of its copies binds), and the assignments that only bind (printed as nothing)."""

    leaves: dict[tuple[int, Path], str] = field(default_factory=dict)
    binding_only: set[int] = field(default_factory=set)  # id(Assign)
    copies: set[int] = field(default_factory=set)  # id(Assign) of whole structs


class ResourceMembers:
    """The members' bindings of every function body, worked out once per body."""

    def __init__(self, model_of: Callable[[ast.Node], SemanticModel], call_key: CallKey) -> None:
        self.model_of = model_of
        self.call_key = call_key
        self.nodes: dict[str, ast.Identifier] = {}  # a bound global -> a node naming it
        self._bodies: dict[int, tuple[ast.Block, Bindings]] = {}
        self._params: dict[int, tuple[ast.FunctionDecl, list[str]]] = {}
        self._calls: dict[int, tuple[ast.Call, ast.Node]] = {}  # id -> (call, its caller)
        self._results: dict[tuple[int, tuple[tuple[str, str], ...]], dict[Path, str]] = {}
        self._scanning: ast.Node | None = None  # the function whose body `_scan` reads
        self._any: dict[int, tuple[SemanticModel, bool]] = {}  # id(model) -> `holders`

    def struct_params(self, decl: ast.FunctionDecl) -> list[str]:
        """The parameters of struct types with resource members (each call binds them)."""
        known = self._params.get(id(decl))
        if known is not None and known[0] is decl:
            return known[1]
        model = self.model_of(decl)
        if not self.holders(model):  # (most programs: asked for every function)
            return []
        names = []
        for param in decl.params:
            t = getattr(model.symbols.get(id(param)), "type", None)
            if not holds_resources(t):
                continue
            struct = _struct_name(t)
            if isinstance(t, T.ArrayType):
                raise GlslError(f"the array parameter '{param.name}' of struct '{struct}' "
                                "with resource members", param)
            if "out" in param.modifiers or "inout" in param.modifiers:
                raise GlslError(f"the {'inout' if 'inout' in param.modifiers else 'out'} "
                                f"parameter '{param.name}' of struct '{struct}' with resource "
                                "members (its resources cannot be passed back)", param)
            names.append(param.name)
        self._params[id(decl)] = (decl, names)
        return names

    def holders(self, model: SemanticModel) -> bool:
        """Whether any struct of the program has a resource member (or an array of them)."""
        known = self._any.get(id(model))
        if known is None or known[0] is not model:
            known = self._any[id(model)] = (model, any(
                _opaque(t) for t in model.structs.values()))
        return known[1]

    def of(self, body: ast.Block | None, decl: ast.Node) -> Bindings:
        """The bindings of the locals of `body` (the body of `decl`)."""
        if body is None:
            return Bindings()
        known = self._bodies.get(id(body))
        if known is None or known[0] is not body:
            self._scanning = decl  # (a scan reads no other body: calls settle lazily)
            known = (body, self._scan(body, self.model_of(decl)))
            self._bodies[id(body)] = known
        return known[1]

    def resolve(self, node: ast.Expr, body: ast.Block | None, decl: ast.Node,
                binding: dict[str, str]) -> ast.Identifier | None:
        """The global a resource member (`m.tex`, `p.inner.smp`) stands for, in the copy
        of the function whose parameters `binding` binds; None when `node` is none."""
        if not isinstance(node, ast.Member):
            return None
        found = _path(node)
        model = self.model_of(decl)
        if found is None or not is_resource(model.types.get(id(node))):
            return None
        root, path = found
        symbol = model.symbols.get(id(root))
        if not isinstance(symbol, Symbol) or not holds_resources(symbol.type):
            return None
        if symbol.kind not in ("local", "param"):
            raise GlslError(f"the global '{root.name}' of struct '{_struct_name(symbol.type)}' "
                            "with resource members", node)
        value = self._settled(symbol, root, path, body, decl, binding)
        if value is None:
            raise GlslError(f"the resource member '{_spelled(root, path)}', used but never "
                            "assigned a global resource", node)
        return self.nodes[value]

    def argument(self, param: str, t: T.Type, arg: ast.Expr, body: ast.Block | None,
                 decl: ast.Node, binding: dict[str, str]) -> list[tuple[str, str]]:
        """What a call binds for the struct parameter `param` (of type `t`) from `arg`:
        (`param.member`, global) per member the argument's struct has bound."""
        found = _path(arg)
        model = self.model_of(decl)
        symbol = model.symbols.get(id(found[0])) if found is not None else None
        if isinstance(symbol, Symbol) and symbol.kind not in ("local", "param"):
            raise GlslError(f"the global '{symbol.name}' of struct '{_struct_name(t)}' with "
                            "resource members", arg)
        if found is None or not isinstance(symbol, Symbol):
            raise GlslError(f"a '{_struct_name(t)}' argument that is not a local variable or "
                            "parameter (its resource members must be bound statically)", arg)
        root, prefix = found
        pairs = []
        for leaf in resource_leaves(t):
            value = self._settled(symbol, root, prefix + leaf, body, decl, binding)
            if value is not None:  # unbound: an error where the callee uses it
                pairs.append((".".join([param, *leaf]), value))
        return pairs

    def _settled(self, symbol: Symbol, root: ast.Identifier, path: Path, body: ast.Block | None,
                 decl: ast.Node, binding: dict[str, str]) -> str | None:
        """The global the member `path` of a local or parameter stands for, if bound."""
        if symbol.kind == "param":
            return binding.get(_spelled(root, path))
        return self._settle(self.of(body, decl).leaves.get((id(symbol), path)), binding)

    def _settle(self, value: str | None, binding: dict[str, str]) -> str | None:
        """A local's member binding as a global's name: `p.tex` through the parameters'
        `binding`, `@<call>/tex` through what the call's copy of its function returns."""
        if value is None or not value.startswith("@") and "." not in value:
            return value
        if not value.startswith("@"):
            return binding.get(value)
        call_id, _, leaf = value[1:].partition("/")
        call, caller = self._calls[int(call_id)]
        model = self.model_of(caller)
        callee = model.symbols[id(call)]
        assert isinstance(callee, FunctionSymbol)
        key = self.call_key(call, callee.decl, caller, binding)
        return self.result(callee.decl, key).get(tuple(leaf.split(".")))

    def result(self, decl: ast.FunctionDecl, key: tuple[tuple[str, str], ...]
               ) -> dict[Path, str]:
        """What a function returning a struct with resource members binds them to, in its
        copy for `key`: the same at every `return`, each returning a local or parameter."""
        known = self._results.get((id(decl), key))
        if known is not None:
            return known
        model = self.model_of(decl)
        binding = dict(key)
        found: dict[Path, str] | None = None
        for node in ast.walk(decl.body) if decl.body is not None else ():
            if not isinstance(node, ast.Return) or node.value is None:
                continue
            origin = _path(node.value)
            symbol = model.symbols.get(id(origin[0])) if origin is not None else None
            t = model.types.get(id(node.value))
            if origin is None or not isinstance(symbol, Symbol) or \
                    symbol.kind not in ("local", "param"):
                raise GlslError(f"the function '{decl.name}' returning a '{_struct_name(t)}' "
                                "that is not a local variable or parameter (its resource "
                                "members must be bound statically)", node)
            returned = {}
            for leaf in resource_leaves(t):
                value = self._settled(symbol, origin[0], origin[1] + leaf, decl.body, decl,
                                      binding)
                if value is not None:
                    returned[leaf] = value
            if found is not None and found != returned:
                raise GlslError(f"the function '{decl.name}' returning '{_struct_name(t)}'s "
                                "whose resource members stand for other globals at its "
                                "returns", node)
            found = returned
        self._results[(id(decl), key)] = found or {}
        return found or {}

    # ------------------------------------------------------------ one body

    def _scan(self, body: ast.Block, model: SemanticModel) -> Bindings:
        found = Bindings()
        homes: dict[int, int] = {}  # id(local symbol) -> id(the block declaring it)
        for block in ast.walk(body):  # outer blocks first, statements in order
            if not isinstance(block, ast.Block):
                continue
            for stmt in block.stmts:
                if isinstance(stmt, ast.DeclStmt):
                    self._declare(stmt.decl, block, homes, found, model)
                elif isinstance(stmt, ast.ExprStmt) and isinstance(stmt.expr, ast.Assign):
                    self._assign(stmt.expr, block, homes, found, model)
        for node in ast.walk(body):
            if isinstance(node, ast.Declarator):
                symbol = model.symbols.get(id(node))
                if isinstance(symbol, Symbol) and holds_resources(symbol.type) and \
                        id(symbol) not in homes:
                    raise GlslError(f"the local '{node.name}' of struct "
                                    f"'{_struct_name(symbol.type)}' with resource members "
                                    "outside a block's statements", node)
            elif isinstance(node, ast.Assign) and id(node) not in found.binding_only and \
                    id(node) not in found.copies and (
                    is_resource(model.types.get(id(node.target))) or
                    holds_resources(model.types.get(id(node.target)))):
                self._unhandled(node, homes, model)
        return found

    def _declare(self, decl: ast.VarDecl, block: ast.Block, homes: dict[int, int],
                 found: Bindings, model: SemanticModel) -> None:
        for declarator in decl.declarators:
            symbol = model.symbols.get(id(declarator))
            if not isinstance(symbol, Symbol) or not holds_resources(symbol.type):
                continue
            struct = _struct_name(symbol.type)
            if isinstance(symbol.type, T.ArrayType):
                raise GlslError(f"the array '{declarator.name}' of struct '{struct}' with "
                                "resource members", declarator)
            homes[id(symbol)] = id(block)
            init = declarator.init
            if isinstance(init, ast.InitList):
                assert isinstance(symbol.type, T.StructType)
                for path, item, t in data_part(symbol.type, init).resources:
                    if is_resource(t):
                        self._bind(found, symbol, path, self._value(item, found, model, item),
                                   item)
                    else:
                        self._copy(symbol, path, item, t, found, model,
                                   _spelled(symbol, path))
            elif init is not None:
                self._copy(symbol, (), init, symbol.type, found, model, declarator.name)

    def _assign(self, node: ast.Assign, block: ast.Block, homes: dict[int, int],
                found: Bindings, model: SemanticModel) -> None:
        t = model.types.get(id(node.target))
        if not (is_resource(t) or holds_resources(t)):
            return
        target = _path(node.target)
        symbol = model.symbols.get(id(target[0])) if target is not None else None
        if target is None or not isinstance(symbol, Symbol) or symbol.kind != "local" or \
                homes.get(id(symbol)) != id(block) or node.op != "=":
            return  # refused, with its reason, by `_unhandled`
        root, path = target
        if isinstance(t, T.ArrayType):
            raise GlslError(f"the resource array '{_spelled(root, path)}' assigned", node)
        if is_resource(t):
            self._bind(found, symbol, path, self._value(node.value, found, model, node), node)
            found.binding_only.add(id(node))
        else:
            self._copy(symbol, path, node.value, t, found, model, _spelled(root, path))
            found.copies.add(id(node))

    def _copy(self, symbol: Symbol, prefix: Path, source: ast.Expr, t: T.Type,
              found: Bindings, model: SemanticModel, what: str) -> None:
        """`what = source` of a struct with resource members: its members' bindings."""
        callee = model.symbols.get(id(source)) if isinstance(source, ast.Call) else None
        if isinstance(callee, FunctionSymbol):  # bound to what its copy for this call returns
            self._calls[id(source)] = (source, self._scanning)
            for leaf in resource_leaves(t):
                self._bind(found, symbol, prefix + leaf, f"@{id(source)}/{'.'.join(leaf)}",
                           source)
            return
        origin = _path(source)
        other = model.symbols.get(id(origin[0])) if origin is not None else None
        if origin is None or not isinstance(other, Symbol) or \
                other.kind not in ("local", "param"):
            raise GlslError(f"'{what}' of struct '{_struct_name(t)}' with resource members set "
                            "from something other than a local variable or parameter", source)
        root, path = origin
        for leaf in resource_leaves(t):
            if other.kind == "param":
                value: str | None = _spelled(root, path + leaf)
            else:
                value = found.leaves.get((id(other), path + leaf))
            if value is not None:
                self._bind(found, symbol, prefix + leaf, value, source)

    def _value(self, value: ast.Expr, found: Bindings, model: SemanticModel,
               node: ast.Node) -> str:
        """What a resource member is assigned: a global resource, or a bound member."""
        if isinstance(value, ast.Identifier):
            symbol = model.symbols.get(id(value))
            if isinstance(symbol, Symbol) and symbol.kind not in ("local", "param") and \
                    is_resource(symbol.type):
                self.nodes.setdefault(value.name, value)
                return value.name
        origin = _path(value)
        symbol = model.symbols.get(id(origin[0])) if origin is not None else None
        if origin is not None and isinstance(symbol, Symbol) and \
                holds_resources(symbol.type) and origin[1]:
            root, path = origin
            if symbol.kind == "param":
                return _spelled(root, path)
            if symbol.kind == "local":
                bound = found.leaves.get((id(symbol), path))
                if bound is None:
                    raise GlslError(f"the resource member '{_spelled(root, path)}', used "
                                    "but never assigned a global resource", value)
                return bound
        raise GlslError("a resource member assigned something other than a global resource "
                        "or another struct's resource member", node)

    def _bind(self, found: Bindings, symbol: Symbol, path: Path, value: str,
              node: ast.Node) -> None:
        key = (id(symbol), path)
        before = found.leaves.get(key)
        if before is not None and before != value:
            raise GlslError(f"the resource member '{_spelled(symbol, path)}' assigned "
                            f"both {self._readable(before)} and {self._readable(value)} (it "
                            "must stand for one global resource)", node)
        found.leaves[key] = value

    def _readable(self, value: str) -> str:
        """A binding as a diagnostic names it: `'colors'`, `'p.tex'`, or what a call of
        `make` returns."""
        if value.startswith("@"):
            call = self._calls[int(value[1:].partition("/")[0])][0]
            return f"what '{call.name}' returns"
        return f"'{value}'"

    def _unhandled(self, node: ast.Assign, homes: dict[int, int],
                   model: SemanticModel) -> None:
        """An assignment of a resource member (or such a struct) `_assign` did not take:
        the reason it cannot be one."""
        target = _path(node.target)
        symbol = model.symbols.get(id(target[0])) if target is not None else None
        what = _spelled(*target) if target is not None else "a resource member"
        if target is None:
            raise GlslError("an assignment to an element of an array of resources or of "
                            "structs with resource members", node)
        if isinstance(symbol, Symbol) and symbol.kind == "param":
            raise GlslError(f"'{what}' assigned in the function: the resource members of the "
                            f"parameter '{symbol.name}' are bound by its calls", node)
        if isinstance(symbol, Symbol) and symbol.kind == "local" and id(symbol) in homes:
            if node.op != "=":
                raise GlslError(f"the compound assignment '{node.op}' of '{what}'", node)
            raise GlslError(f"'{what}' assigned under control flow or inside an expression "
                            "(a resource member must be bound by a statement of the block "
                            "that declares its struct)", node)
        raise GlslError(f"'{what}': a resource member of something other than a local "
                        "variable", node)


def _opaque(t: T.Type | None) -> bool:
    """Whether `t` holds a resource anywhere (fields, nested structs, arrays, arrays of
    resources as members, which `holds_resources` does not count): whether the analysis
    runs at all (`ResourceMembers.holders`), so that such members are refused by name."""
    t = _element(t)
    if isinstance(t, T.StructType):
        return any(_opaque(field) for _, field in t.fields)
    return is_resource(t)


def _struct_name(t: T.Type | None) -> str:
    t = _element(t)
    return t.name if isinstance(t, T.StructType) else str(t)


