"""Surface-shader rules (DESIGN §1): entry signatures and the `*_FUNC_*` struct fields.

The user never declares the six surface structs.  Their fields are fixed
(`VTX_FUNC_INPUT`, `SUF_FUNC_OUTPUT`, `LIGHT_FUNC_*`) or grown from what the
vertex function writes (`VTX_FUNC_OUTPUT`, which `SUF_FUNC_INPUT` then
mirrors).  Semantic analysis asks `SurfaceStructs` for a field's type and
records every read and write, so the generator knows what each function uses.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from shadergen.frontend import ast
from shadergen.frontend.type_names import (
    BUFFER_KINDS,
    SAMPLER_KINDS,
    SURFACE_TYPE_NAMES,
    TEXTURE_KINDS,
)
from shadergen.semantics import types as T
from shadergen.semantics.registers import describe, owner_of, register_word
from shadergen.util.diagnostics import CompileError, Diagnostic, Note
from shadergen.util.resources import data_dir
from shadergen.util.source import Location

FLOAT2, FLOAT3, FLOAT4 = (T.vector_type(T.FLOAT, n) for n in (2, 3, 4))

VERTEX_INPUTS: dict[str, T.Type] = {
    "position": FLOAT3, "normal": FLOAT3, "tangent": FLOAT4, "uv0": FLOAT2, "uv1": FLOAT2,
    "color": FLOAT4,
}
SURFACE_OUTPUTS: dict[str, T.Type] = {
    "normal": FLOAT3, "diffuse": FLOAT3, "glossiness": T.FLOAT, "specular": FLOAT3,
    "emission": FLOAT3, "alpha": T.FLOAT, "occlusion": T.FLOAT,
}
# Derived inputs (README "Derived inputs"): fields of SUF_FUNC_INPUT that vtxFunc does not
# write, which the frames compute only when read.
DERIVED_SURFACE_INPUTS: dict[str, T.Type] = {
    "worldPos": FLOAT3, "viewDir": FLOAT3, "worldNormal": FLOAT3, "worldRefl": FLOAT3,
    "screenPos": FLOAT4, "color": FLOAT4, "isFrontFace": T.BOOL,
}
# Interpolants the vertex frame writes for them: kind -> type, and the engine function (in
# templates/engine.hlsli) and the VTX_FUNC_INPUT field its template code reads.
DERIVED_INTERPOLANTS: dict[str, tuple[T.Type, str | None, str | None]] = {
    "color": (FLOAT4, None, "color"),
    "worldPos": (FLOAT3, "shadergenClipToWorld", None),
    "worldNormal": (FLOAT3, "shadergenWorldNormal", "normal"),
    "screenPos": (FLOAT4, "shadergenScreenPosition", None),
}
PER_LIGHT_INPUTS = ("lightDir", "lightColor", "attenuation")  # the forward pass's light loop
# LIGHT_FUNC_INPUT fields the frames derive (templates/frame/surface.hlsl.j2 lists them too)
DERIVED_LIGHT_INPUTS = ("worldPos", "viewDir", *PER_LIGHT_INPUTS)
LIGHT_INPUTS: dict[str, T.Type] = {
    **SURFACE_OUTPUTS, "pxPos": FLOAT4, "worldPos": FLOAT3, "viewDir": FLOAT3,
    "lightDir": FLOAT3, "lightColor": FLOAT3, "attenuation": T.FLOAT,
}
# The pixel frame's engine functions for each derived field (beside the interpolants).
DERIVED_FUNCTIONS: dict[str, tuple[str, ...]] = {
    "viewDir": ("shadergenViewDirection",), "worldRefl": ("shadergenReflection",),
    "lightDir": ("shadergenLightDirection",), "lightColor": ("shadergenLightColor",),
    "attenuation": ("shadergenLightAttenuation",),
}
LIGHT_LOOP_FUNCTIONS = ("shadergenLightCount", "shadergenAmbient")
# What the forward frame's light loop reads of the surface itself (ambient, emission, alpha).
LIGHT_LOOP_READS = ("diffuse", "occlusion", "emission", "alpha")
LIGHT_OUTPUTS: dict[str, T.Type] = {"color": FLOAT4}
# tessFunc's three corners are vertex inputs after the mesh transform; its result the factors
TESS_INPUTS: dict[str, T.Type] = dict(VERTEX_INPUTS)
TESS_OUTPUTS: dict[str, T.Type] = {"edge": FLOAT3, "inside": T.FLOAT}
TESS_ENTRY = "tessFunc"

ENTRY_POINTS: dict[str, tuple[str, str]] = {
    "vtxFunc": ("VTX_FUNC_OUTPUT", "VTX_FUNC_INPUT"),
    "sufFunc": ("SUF_FUNC_OUTPUT", "SUF_FUNC_INPUT"),
    "lightFuncLPP": ("LIGHT_FUNC_OUTPUT", "LIGHT_FUNC_INPUT"),
    "lightFuncForward": ("LIGHT_FUNC_OUTPUT", "LIGHT_FUNC_INPUT"),
    TESS_ENTRY: ("TESS_FUNC_OUTPUT", "TESS_FUNC_INPUT"),
}
# parameter names of an entry point (one `input`, except the patch's three corners)
ENTRY_PARAMETERS: dict[str, tuple[str, ...]] = {TESS_ENTRY: ("v0", "v1", "v2")}
REQUIRED_ENTRY_POINTS = ("vtxFunc", "sufFunc")

_RESOURCE_TYPE_NAMES = frozenset(TEXTURE_KINDS) | frozenset(BUFFER_KINDS) | frozenset(SAMPLER_KINDS)

INPUT_STRUCTS = frozenset({"VTX_FUNC_INPUT", "SUF_FUNC_INPUT", "LIGHT_FUNC_INPUT",
                           "TESS_FUNC_INPUT"})


@dataclass
class FieldUse:
    struct: str
    name: str
    type: T.Type
    node: ast.Node
    write: bool


@dataclass
class SurfaceStructs:
    """Field tables for the surface structs, and every use of a field."""

    vertex_outputs: dict[str, T.Type] = field(default_factory=lambda: {"position": FLOAT4})
    uses: list[FieldUse] = field(default_factory=list)
    pending: list[tuple[str, ast.Node]] = field(default_factory=list)

    def is_surface_struct(self, t: T.Type) -> bool:
        return isinstance(t, T.StructType) and t.name in SURFACE_TYPE_NAMES

    def fields(self, struct: str) -> dict[str, T.Type]:
        if struct == "VTX_FUNC_OUTPUT":
            return self.vertex_outputs
        if struct == "SUF_FUNC_INPUT":
            return {**self.vertex_outputs, **{n: t for n, t in DERIVED_SURFACE_INPUTS.items()
                                              if n not in self.vertex_outputs}}
        return _TABLES[struct]

    def write_new(self, struct: str, name: str, value: T.Type) -> None:
        """An assignment to a field nobody declared: only VTX_FUNC_OUTPUT grows this way."""
        if struct == "VTX_FUNC_OUTPUT":
            self.vertex_outputs.setdefault(name, value)

    def lookup(self, struct: str, name: str, node: ast.Node, write: bool) -> T.Type | None:
        """The field's type, recording the use; None when the struct has no such field."""
        table = self.fields(struct)
        found = table.get(name)
        if found is None:
            if struct == "SUF_FUNC_INPUT":
                self.pending.append((name, node))  # vtxFunc may come later in the file
            return None
        self.uses.append(FieldUse(struct, name, found, node, write))
        return found


_TABLES: dict[str, dict[str, T.Type]] = {
    "VTX_FUNC_INPUT": VERTEX_INPUTS, "SUF_FUNC_OUTPUT": SURFACE_OUTPUTS,
    "LIGHT_FUNC_INPUT": LIGHT_INPUTS, "LIGHT_FUNC_OUTPUT": LIGHT_OUTPUTS,
    "TESS_FUNC_INPUT": TESS_INPUTS, "TESS_FUNC_OUTPUT": TESS_OUTPUTS,
}


PASS_RESOURCES_FILE = "resources.hlsli"


def pass_resource_files(template_dirs: Sequence[Path] = ()) -> dict[str, Path]:
    """Pass name -> its `resources.hlsli`: built-in passes, then the user's template folders
    (a user pass replacing a built-in one replaces its resources too)."""
    found: dict[str, Path] = {}
    for root in [data_dir("templates"), *template_dirs]:
        folder = root / "passes"
        if not folder.is_dir():
            continue
        for child in sorted(folder.iterdir()):
            if (child / "pass.toml").is_file():
                found.pop(child.name, None)
                if (child / PASS_RESOURCES_FILE).is_file():
                    found[child.name] = child / PASS_RESOURCES_FILE
    return found


@functools.lru_cache(maxsize=8)
def engine_include(template_dirs: tuple[Path, ...] = ()) -> ast.TranslationUnit:
    """The engine vocabulary every surface may use, parsed once per process: the engine
    include, then every pass's resources (which only the passes offering them may use;
    the generator checks that per pass).

    Each analysis makes the include's implicit conversions explicit in this
    shared tree; doing that again finds them explicit already, so it is a no-op.
    """
    from shadergen.frontend.parse import parse

    engine = parse(data_dir("templates") / "engine.hlsli")
    decls = list(engine.decls)
    problems: list[Diagnostic] = []
    for path in pass_resource_files(template_dirs).values():
        unit = parse(path)
        problems += _check_pass_registers(unit)
        decls += unit.decls
    if problems:
        raise CompileError(problems)
    return ast.TranslationUnit(decls, span=engine.span)


@functools.lru_cache(maxsize=8)
def pass_resources(template_dirs: tuple[Path, ...] = ()) -> dict[str, str]:
    """Name -> the pass whose `resources.hlsli` declares it (cbuffers give their members)."""
    from shadergen.frontend.parse import parse

    owners: dict[str, str] = {}
    for pass_name, path in pass_resource_files(template_dirs).items():
        for decl in parse(path).decls:
            for name in _declared(decl):
                owners.setdefault(name, pass_name)
    return owners


def _declared(decl: ast.Node) -> list[str]:
    if isinstance(decl, ast.BufferDecl):
        return [decl.name, *(d.name for m in decl.members for d in m.declarators)]
    if isinstance(decl, ast.VarDecl):
        return [d.name for d in decl.declarators]
    if isinstance(decl, ast.FunctionDecl | ast.StructDecl):
        return [decl.name]
    return []


def _bindings(decl: ast.Node) -> list[tuple[str, str | None, object]]:
    """(name, register as written or None, span) of a cbuffer or each declarator."""
    if isinstance(decl, ast.BufferDecl):
        pairs = [(decl.name, decl.register, decl.span)]
    elif isinstance(decl, ast.VarDecl):
        pairs = [(d.name, next((q for q in d.qualifiers if isinstance(q, ast.Register)), None),
                  d.span) for d in decl.declarators]
    else:
        return []
    return [(name, register_word(register.parts) if register is not None and register.parts
             else None, span)
            for name, register, span in pairs]


def check_registers(unit: ast.TranslationUnit) -> list[Diagnostic]:
    """A surface's explicit registers stay out of the engine's and the passes' ranges."""
    problems = []
    for decl in unit.decls:
        for name, written, span in _bindings(decl):
            owner = owner_of(written) if written else None
            if owner in ("engine", "pass"):
                problems.append(Diagnostic.error(
                    f"'{name}' is bound to {written}, a register reserved for the {owner} "
                    f"({describe(owner)}); surface resources use {describe('surface')}", span))
    return problems


def _check_pass_registers(unit: ast.TranslationUnit) -> list[Diagnostic]:
    """Every resource a pass declares has an explicit register in the pass range."""
    problems = []
    for decl in unit.decls:
        if isinstance(decl, ast.VarDecl) and "static" in decl.modifiers:
            continue
        for name, written, span in _bindings(decl):
            if written is None or owner_of(written) != "pass":
                problems.append(Diagnostic.error(
                    f"pass resource '{name}' needs an explicit register in the range reserved "
                    f"for passes ({describe('pass')})", span))
    return problems


def check_entry_points(unit: ast.TranslationUnit, file_start: Location) -> list[Diagnostic]:
    """Each entry function has its fixed signature; vtxFunc and sufFunc must exist."""
    diagnostics: list[Diagnostic] = []
    found: dict[str, ast.FunctionDecl] = {}
    for decl in unit.decls:
        if not isinstance(decl, ast.FunctionDecl) or decl.name not in ENTRY_POINTS:
            continue
        if decl.name in found and decl.body is not None and found[decl.name].body is not None:
            diagnostics.append(Diagnostic.error(
                f"'{decl.name}' is defined twice", decl.span,
                [Note("first definition", found[decl.name].span.begin
                      if found[decl.name].span else None)]))
            continue
        found[decl.name] = decl
        result, argument = ENTRY_POINTS[decl.name]
        names = ENTRY_PARAMETERS.get(decl.name, ("input",))
        wanted = f"{result} {decl.name}({', '.join(f'{argument} {n}' for n in names)})"
        params_ok = len(decl.params) == len(names) and all(
            p.type.name == argument and not ({"out", "inout"} & set(p.modifiers))
            for p in decl.params)
        if decl.return_type.name != result or not params_ok:
            diagnostics.append(Diagnostic.error(
                f"surface entry '{decl.name}' must be declared as '{wanted}'", decl.span))
    for name in REQUIRED_ENTRY_POINTS:
        if name not in found:
            result, argument = ENTRY_POINTS[name]
            diagnostics.append(Diagnostic.error(
                f"surface file defines no '{name}': expected '{result} {name}({argument} input)'",
                file_start))
    return diagnostics


def check_pending_reads(structs: SurfaceStructs) -> list[Diagnostic]:
    """Reads of SUF_FUNC_INPUT fields that vtxFunc never writes."""
    diagnostics = []
    available = ", ".join(sorted(structs.vertex_outputs))
    derived = ", ".join(n for n in DERIVED_SURFACE_INPUTS if n not in structs.vertex_outputs)
    for name, node in structs.pending:
        if name not in structs.vertex_outputs:
            diagnostics.append(Diagnostic.error(
                f"'SUF_FUNC_INPUT' has no field '{name}'; vtxFunc writes: {available}; "
                f"derived inputs: {derived}", node.span))
    return diagnostics


def unknown_field_message(struct: str, name: str, structs: SurfaceStructs) -> str:
    fields = list(structs.fields(struct))
    available = ", ".join(fields) or "none yet"
    close = difflib.get_close_matches(name, fields, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    if struct in INPUT_STRUCTS:
        return f"'{struct}' has no field '{name}'{hint}; available: {available}"
    return f"'{struct}' has no field '{name}'{hint}; its fields are: {available}"


def check_vertex_outputs(structs: SurfaceStructs) -> list[Diagnostic]:
    """Interpolants (VTX_FUNC_OUTPUT fields) must be numeric scalars, vectors or matrices.

    They become vertex-shader outputs with `TEXCOORDn` semantics; bools, arrays,
    structs and resources cannot be interpolated.
    """
    diagnostics = []
    reported: set[str] = set()
    for use in structs.uses:
        if use.struct != "VTX_FUNC_OUTPUT" or use.name in reported or use.name == "position":
            continue
        t = structs.vertex_outputs.get(use.name)
        if t is None or isinstance(t, T.ErrorType):
            continue
        scalar = T.scalar_of(t)
        if isinstance(t, T.ScalarType | T.VectorType | T.MatrixType) and scalar is not None \
                and scalar.kind != "bool":
            continue
        reported.add(use.name)
        diagnostics.append(Diagnostic.error(
            f"interpolant '{use.name}' has type '{t}'; an interpolant must be a numeric scalar, "
            "vector or matrix (use uint or float instead of bool)", use.node.span))
    return diagnostics


def check_globals(unit: ast.TranslationUnit) -> list[Diagnostic]:
    """Material constants belong in `ShaderConstant`; a loose uniform global has no binding.

    HLSL would put it in an implicit `$Globals` cbuffer that no engine binds.
    """
    diagnostics = []
    for decl in unit.decls:
        if not isinstance(decl, ast.VarDecl) or {"static", "groupshared"} & set(decl.modifiers):
            continue
        if decl.type.name in _RESOURCE_TYPE_NAMES:
            continue
        for declarator in decl.declarators:
            diagnostics.append(Diagnostic.error(
                f"global '{declarator.name}' is a uniform outside 'ShaderConstant': move it "
                "into the ShaderConstant block, or make it 'static const'", declarator.span))
    return diagnostics


def check_per_light_inputs(unit: ast.TranslationUnit, structs: SurfaceStructs) -> list[Diagnostic]:
    """lightDir, lightColor and attenuation are per light: the forward pass's light loop
    gives them; lightFuncLPP (the light buffer holds every light already) cannot read them."""
    lpp = next((d for d in unit.decls if isinstance(d, ast.FunctionDecl)
                and d.name == "lightFuncLPP" and d.body is not None), None)
    if lpp is None:
        return []
    inside = {id(n) for n in ast.walk(lpp)}
    return [Diagnostic.error(
        f"LIGHT_FUNC_INPUT.{u.name} is given per light, in lightFuncForward only (the forward "
        "pass calls it once per light); lightFuncLPP reads the light buffer, which sums every "
        "light already", u.node.span)
        for u in structs.uses if u.struct == "LIGHT_FUNC_INPUT" and u.name in PER_LIGHT_INPUTS
        and id(u.node) in inside]
