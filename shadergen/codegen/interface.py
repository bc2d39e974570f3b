"""Struct synthesis: the surface structs' fields, semantics and locations for one variant.

The user never declares `VTX_FUNC_INPUT/OUTPUT`, `SUF_FUNC_INPUT/OUTPUT` or
`LIGHT_FUNC_INPUT/OUTPUT`; each gets the fields that the stage's selected code
reads or writes, in the fixed order of DESIGN §1's tables (vertex inputs,
surface outputs, light inputs) or, for interpolants, in the order `vtxFunc`
first writes them.  Semantics and locations follow from that order alone, so
the same surface always yields the same interface.

A tessellated variant adds `TESS_FUNC_INPUT/OUTPUT` and two control points: the vertex
stage's output (what the hull or the domain stage reads, with the instance's columns
when a later stage derives a per-instance matrix) and the hull stage's (what the domain
stage reads), each with `TEXCOORDn` semantics and locations from 0.
"""

from __future__ import annotations

from dataclasses import dataclass

from shadergen.codegen.mesh_types import VERTEX_SEMANTICS, MeshType
from shadergen.semantics import types as T
from shadergen.semantics.surface import (
    DERIVED_SURFACE_INPUTS,
    FLOAT4,
    LIGHT_INPUTS,
    LIGHT_OUTPUTS,
    SURFACE_OUTPUTS,
    TESS_INPUTS,
    TESS_OUTPUTS,
    VERTEX_INPUTS,
)

# DXGI formats for the attribute types a vertex stream can hold.
_FORMATS = {
    ("float", 1): "R32_FLOAT", ("float", 2): "R32G32_FLOAT", ("float", 3): "R32G32B32_FLOAT",
    ("float", 4): "R32G32B32A32_FLOAT", ("uint", 1): "R32_UINT", ("uint", 2): "R32G32_UINT",
    ("uint", 3): "R32G32B32_UINT", ("uint", 4): "R32G32B32A32_UINT", ("int", 1): "R32_SINT",
    ("int", 2): "R32G32_SINT", ("int", 3): "R32G32B32_SINT", ("int", 4): "R32G32B32A32_SINT",
}


@dataclass(frozen=True)
class Field:
    """One member of a synthesized struct, as the templates spell it."""

    name: str
    type: T.Type
    semantic: str | None = None
    location: int | None = None
    interpolation: str | None = None  # "nointerpolation" for integer interpolants
    per_instance: bool = False

    @property
    def type_name(self) -> str:
        return str(self.type)

    @property
    def slots(self) -> int:
        """Locations (16-byte registers) the field occupies: a matrix takes one per row."""
        return self.type.rows if isinstance(self.type, T.MatrixType) else 1

    @property
    def format(self) -> str | None:
        scalar = T.scalar_of(self.type)
        size = self.type.size if isinstance(self.type, T.VectorType) else 1
        kind = "float" if scalar is not None and scalar.kind == "float" else \
            scalar.kind if scalar is not None else None
        return _FORMATS.get((kind, size))


@dataclass(frozen=True)
class Interface:
    """Every synthesized struct of one variant, and the vertex input layout."""

    vertex_inputs: tuple[Field, ...]      # VTX_FUNC_INPUT
    skinned_inputs: tuple[str, ...]       # of those, the ones the skinned template transforms
    attributes: tuple[Field, ...]         # the vertex shader's input layout (with locations)
    interpolants: tuple[Field, ...]       # VTX_FUNC_OUTPUT = SUF_FUNC_INPUT
    surface_outputs: tuple[Field, ...]    # SUF_FUNC_OUTPUT
    light_inputs: tuple[Field, ...]       # LIGHT_FUNC_INPUT
    light_outputs: tuple[Field, ...]      # LIGHT_FUNC_OUTPUT
    derived_inputs: tuple[Field, ...] = ()  # SUF_FUNC_INPUT fields the pixel frame computes
    # (interpolant, kind) the vertex frame writes itself: color, worldPos, worldNormal, screenPos
    vertex_derived: tuple[tuple[str, str], ...] = ()

    @property
    def derived_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.derived_inputs)

    def derived_interpolant(self, kind: str) -> str | None:
        """The interpolant that carries the derived `kind` (None when the variant has none)."""
        return next((name for name, k in self.vertex_derived if k == kind), None)
    tess_inputs: tuple[Field, ...] = ()   # TESS_FUNC_INPUT (a tessellated variant's)
    tess_outputs: tuple[Field, ...] = ()  # TESS_FUNC_OUTPUT
    control_points: tuple[Field, ...] = ()  # vertex stage → hull stage
    domain_points: tuple[Field, ...] = ()   # hull stage → domain stage

    @property
    def tessellated(self) -> bool:
        return bool(self.tess_outputs)

    @property
    def domain_inputs(self) -> tuple[Field, ...]:
        """VTX_FUNC_INPUT in the domain stage: the fields the hull stage passes on."""
        carried = {f.name for f in self.domain_points}
        return tuple(f for f in self.vertex_inputs if f.name in carried)

    def vertex_input_fields(self, stage: str) -> tuple[Field, ...]:
        """VTX_FUNC_INPUT as declared in `stage`."""
        return self.domain_inputs if stage == "domain" else self.vertex_inputs


def _ordered(table: dict[str, T.Type], used: set[str]) -> tuple[Field, ...]:
    return tuple(Field(name, t) for name, t in table.items() if name in used)


def _semantics(fields: list[tuple[str, T.Type]], first_semantic: str | None,
               base: str) -> tuple[Field, ...]:
    """Numbered semantics (`TEXCOORD0`, ...) and locations in order; matrices take a row each."""
    out: list[Field] = []
    location = 0
    number = 0
    for index, (name, t) in enumerate(fields):
        if index == 0 and first_semantic is not None:
            out.append(Field(name, t, first_semantic))
            continue
        scalar = T.scalar_of(t)
        flat = "nointerpolation" if scalar is not None and scalar.kind != "float" else None
        field = Field(name, t, f"{base}{number}", location, flat)
        out.append(field)
        location += field.slots
        number += field.slots
    return tuple(out)


def _point(names: list[str]) -> tuple[Field, ...]:
    return _semantics([(n, VERTEX_INPUTS.get(n, FLOAT4)) for n in names], None, "TEXCOORD")


def build_interface(mesh: MeshType, vertex_reads: set[str], interpolants: dict[str, T.Type],
                    surface_used: set[str], light_reads: set[str],
                    engine_reads: set[str], derived: tuple[str, ...] = (),
                    vertex_derived: tuple[tuple[str, str], ...] = (),
                    points: dict[str, list[str]] | None = None,
                    tess_reads: set[str] = frozenset()) -> Interface:
    """`points`: a tessellated variant's control-point fields (stage → names, the vertex
    inputs and the instance's columns); `tess_reads` the TESS_FUNC_INPUT fields used."""
    vertex_inputs = _ordered(VERTEX_INPUTS, vertex_reads)
    input_names = [f.name for f in vertex_inputs]
    attributes: list[Field] = []
    location = 0
    for f in vertex_inputs:
        attributes.append(Field(f.name, f.type, VERTEX_SEMANTICS[f.name], location))
        location += f.slots
    for extra in mesh.attributes_for(input_names, engine_reads):
        attributes.append(Field(extra.name, extra.type, extra.semantic, location,
                                per_instance=extra.per_instance))
        location += 1
    skinned = tuple(n for n in input_names if n in mesh.skinned_inputs)
    return Interface(
        vertex_inputs=vertex_inputs,
        skinned_inputs=skinned,
        attributes=tuple(attributes),
        interpolants=_semantics(list(interpolants.items()), "SV_Position", "TEXCOORD"),
        surface_outputs=_ordered(SURFACE_OUTPUTS, surface_used),
        light_inputs=_ordered(LIGHT_INPUTS, light_reads),
        light_outputs=_ordered(LIGHT_OUTPUTS, set(LIGHT_OUTPUTS)),
        derived_inputs=_ordered(DERIVED_SURFACE_INPUTS, set(derived)),
        vertex_derived=vertex_derived,
        tess_inputs=_ordered(TESS_INPUTS, tess_reads) if points is not None else (),
        tess_outputs=_ordered(TESS_OUTPUTS, set(TESS_OUTPUTS)) if points is not None else (),
        control_points=_point(points["vertex"]) if points is not None else (),
        domain_points=_point(points["hull"]) if points is not None else (),
    )
