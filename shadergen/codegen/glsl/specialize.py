"""Functions with buffer or sampler parameters, or parameters of structs with resource
members, one GLSL copy per set of globals they are called with.

GLSL cannot pass a storage block to a function; HLSL passes (RW)StructuredBuffer,
(RW)Buffer, (RW)ByteAddressBuffer and Append/Consume buffers as ordinary parameters,
and every one is a global in the end.  So a function with such parameters is printed
once per tuple of globals its calls pass (followed through callers that pass their own
buffer parameters on), without those parameters, its body naming the globals: the one
copy keeps the function's name, several are named after their buffers
(`pull_position_positions`).  An argument that is not a named buffer is refused.
A sampler parameter is bound so too: GLSL samples through combined samplers (a texture
and a sampler, both globals), so the copy's body samples with the global it is given.
A parameter of a struct with resource members (`resource_members.py`) is kept (its GLSL
struct holds the data members) and binds one global per resource member, keyed
`param.member`, in the same tuple.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

from shadergen.codegen.glsl.printer import GlslError
from shadergen.codegen.glsl.resource_members import ResourceMembers
from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.symbols import FunctionSymbol, Symbol

KINDS = frozenset({"StructuredBuffer", "RWStructuredBuffer", "Buffer", "RWBuffer",
                   "AppendStructuredBuffer", "ConsumeStructuredBuffer", "ByteAddressBuffer",
                   "RWByteAddressBuffer"})


def is_buffer(t: T.Type | None) -> bool:
    return isinstance(t, T.ResourceType) and t.kind in KINDS


def is_global_only(t: T.Type | None) -> bool:
    """A buffer or a sampler: what GLSL cannot pass, so a function taking one is printed
    once per global its calls pass (a sampler, because a texture is sampled through the
    combined sampler of a texture and a sampler, both globals)."""
    return is_buffer(t) or isinstance(t, T.SamplerType)


@dataclass
class Specializations:
    """Per function with buffer parameters: the bindings (parameter -> global) it is
    called with, in the order first met."""

    model_of: Callable[[ast.Node], SemanticModel]
    bindings: dict[int, list[tuple[tuple[str, str], ...]]] = field(default_factory=dict)
    # id(decl) -> (decl, its buffer parameters): asked at every call the printer prints
    _params: dict[int, tuple[ast.FunctionDecl, list[str]]] = field(default_factory=dict)
    members: ResourceMembers = field(init=False)

    def __post_init__(self) -> None:
        self.members = ResourceMembers(self.model_of, self._call_key)

    def _call_key(self, call: ast.Call, callee: ast.FunctionDecl, caller: ast.Node,
                  binding: dict[str, str]) -> tuple[tuple[str, str], ...]:
        """The key of the copy of `callee` that `call` (in `caller`'s copy for `binding`)
        calls; () for a function printed once."""
        if not self.specialized(callee):
            return ()
        assert isinstance(caller, ast.FunctionDecl)
        return self.key(callee, call.args, binding, self.model_of(caller), caller)

    def specialized(self, decl: ast.FunctionDecl) -> bool:
        """Whether `decl` is printed once per set of globals its calls bind."""
        return bool(self.buffer_params(decl) or self.members.struct_params(decl))

    def buffer_params(self, decl: ast.FunctionDecl) -> list[str]:
        known = self._params.get(id(decl))
        if known is not None and known[0] is decl:
            return known[1]
        model = self.model_of(decl)
        names = [p.name for p in decl.params
                 if is_global_only(getattr(model.symbols.get(id(p)), "type", None))]
        self._params[id(decl)] = (decl, names)
        return names

    def scan(self, roots: Iterable[ast.FunctionDecl],
             members: Iterable[ast.FunctionDecl] = ()) -> None:
        """Follow every call from the functions and member functions without buffer,
        sampler or resource-struct parameters.  A call can only bind globals of a function
        the program holds (`roots`, or a member function of one of its structs, `members`):
        when none has such parameters there is nothing to follow, and the bodies are not
        walked (most programs)."""
        roots, members = list(roots), list(members)
        # (a list, not a generator: each asks the model once, which `specialized` memoizes)
        if not any([self.specialized(decl) for decl in (*roots, *members)]):
            return
        for decl in (*roots, *members):  # a member function's calls bind copies too
            if not self.specialized(decl):
                self._scan(decl, {})

    def _scan(self, decl: ast.FunctionDecl, binding: dict[str, str]) -> None:
        if decl.body is None:
            return
        model = self.model_of(decl)
        for node in ast.walk(decl.body):
            if type(node) is not ast.Call and type(node) is not ast.MethodCall:
                continue
            symbol = model.symbols.get(id(node))
            if not isinstance(symbol, FunctionSymbol):
                continue
            callee = symbol.decl
            if not self.specialized(callee):
                continue
            key = self.key(callee, node.args, binding, model, decl)
            known = self.bindings.setdefault(id(callee), [])
            if key not in known:
                known.append(key)
                self._scan(callee, dict(key))

    def key(self, callee: ast.FunctionDecl, args: list[ast.Expr], binding: dict[str, str],
            model: SemanticModel, caller: ast.FunctionDecl) -> tuple[tuple[str, str], ...]:
        """The globals a call (in `caller`) passes for the callee's buffer parameters and
        binds for its struct parameters' resource members."""
        pairs: list[tuple[str, str]] = []
        structs = self.members.struct_params(callee)
        for param, arg in zip(callee.params, args, strict=False):
            t = getattr(self.model_of(callee).symbols.get(id(param)), "type", None)
            if param.name in structs:
                pairs += self.members.argument(param.name, t, arg, caller.body, caller,
                                               binding)
                continue
            if not is_global_only(t):
                continue
            what = "buffer" if is_buffer(t) else "sampler"
            symbol = model.symbols.get(id(arg)) if isinstance(arg, ast.Identifier) else None
            if not isinstance(symbol, Symbol):
                raise GlslError(f"a {what} argument that is not a named {what}", arg)
            name = binding.get(arg.name, arg.name) if symbol.kind == "param" else arg.name
            if symbol.kind == "param" and arg.name not in binding:
                raise GlslError(f"the {what} parameter '{arg.name}' passed on", arg)
            pairs.append((param.name, name))
        return tuple(pairs)

    def name(self, callee: ast.FunctionDecl, key: tuple[tuple[str, str], ...],
             spelled: str) -> str:
        """The copy's GLSL name: the function's own when it has one copy, else named after
        its globals, or numbered where two copies' globals are the same names (a struct
        parameter binds only the members its argument has bound)."""
        keys = self.bindings.get(id(callee), [])
        if keys and key not in keys:  # (every call's key is found by `scan`)
            raise GlslError(f"a call of '{callee.name}' with globals no copy of it takes")
        if len(keys) <= 1:
            return spelled
        names = ["_".join([spelled, *(name for _, name in k)]) for k in keys]
        if len(set(names)) < len(names):
            return f"{spelled}_{keys.index(key)}"
        return names[keys.index(key)]

    def globals_for(self, decl: ast.FunctionDecl, param: str) -> set[str]:
        """The globals `decl`'s buffer parameter `param` stands for in its copies."""
        return {name for key in self.bindings.get(id(decl), []) for p, name in key
                if p == param}
