"""Mesh types: the vertex streams a variant reads and what its template derives from them.

One `vtxFunc` serves every mesh type because the mesh template runs first: it
reads the mesh type's own attributes (bone indices and weights, per-instance
transforms), skins the vertex or sets the per-instance matrices, and only then
calls `vtxFunc` with an ordinary `VTX_FUNC_INPUT`.  The code lives in
`templates/mesh/<name>.hlsl.j2`; this table holds what the generator must know
about it to build the input layout and pick engine declarations.
"""

from __future__ import annotations

from dataclasses import dataclass

from shadergen.semantics import types as T
from shadergen.semantics.surface import FLOAT4

UINT4 = T.VectorType(T.UINT, 4)

# Semantics of the surface's vertex inputs (DESIGN §1), the same for every mesh type.
VERTEX_SEMANTICS: dict[str, str] = {
    "position": "POSITION", "normal": "NORMAL", "tangent": "TANGENT", "uv0": "TEXCOORD0",
    "uv1": "TEXCOORD1", "color": "COLOR",
}


@dataclass(frozen=True)
class Attribute:
    """A vertex attribute the mesh template reads besides the surface's own inputs."""

    name: str
    type: T.Type
    semantic: str
    per_instance: bool = False


@dataclass(frozen=True)
class MeshType:
    """What the generator needs to know about one mesh template.

    `attributes` are read whenever the template runs; `needs` maps a surface
    vertex input to the extra attributes that reading it requires (skinning a
    normal needs the bone weights).  `provides` are engine names the template
    defines itself (as static globals), so their engine declaration is left out;
    `uses` maps what the template computes (a skinned input, a provided matrix) to
    the engine names computing it reads; `uses_for` picks those a variant needs.
    """

    name: str
    description: str
    attributes: tuple[Attribute, ...] = ()
    skinned_inputs: frozenset[str] = frozenset()
    provides: frozenset[str] = frozenset()
    uses: tuple[tuple[str, str], ...] = ()

    @property
    def template(self) -> str:
        return f"mesh/{self.name}.hlsl.j2"

    @property
    def glsl_template(self) -> str:
        return f"mesh/{self.name}.glsl.j2"

    def uses_for(self, inputs: list[str], reads: set[str]) -> list[str]:
        """Engine names the template reads, given the vertex inputs and provided names used."""
        return sorted({name for need, name in self.uses if need in inputs or need in reads})

    def attributes_for(self, inputs: list[str], reads: set[str]) -> list[Attribute]:
        """The template's own attributes, needed when what they feed is used: a skinned
        input, or a per-instance matrix."""
        if (self.skinned_inputs or self.provides) and \
                not (self.skinned_inputs & set(inputs) or self.provides & reads):
            return []
        return list(self.attributes)


_BONES = (Attribute("boneIndices", UINT4, "BLENDINDICES"),
          Attribute("boneWeights", FLOAT4, "BLENDWEIGHT"))
_INSTANCE = tuple(Attribute(f"instanceWorld{i}", FLOAT4, f"INSTANCE_WORLD{i}", per_instance=True)
                  for i in range(3))

MESH_TYPES: dict[str, MeshType] = {
    "static": MeshType("static", "rigid geometry; world matrices from the PerObject cbuffer"),
    "skinned": MeshType(
        "skinned", "4 bone indices and weights per vertex, bonePalette[64] in the Skinning "
        "cbuffer; position, normal and tangent are skinned before vtxFunc",
        attributes=_BONES, skinned_inputs=frozenset({"position", "normal", "tangent"}),
        uses=(("position", "bonePalette"), ("normal", "bonePalette"),
              ("tangent", "bonePalette"))),
    "instanced": MeshType(
        "instanced", "per-instance world matrix as three float4 vertex attributes (the "
        "columns of the affine 4x3 part); world, worldInv and worldViewProj are derived per "
        "instance", attributes=_INSTANCE,
        provides=frozenset({"world", "worldInv", "worldViewProj"}),
        uses=(("worldViewProj", "viewProj"),)),
}
