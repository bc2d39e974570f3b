"""Names that outputs are built from, in a module light enough for the no-op build path."""

from __future__ import annotations

from pathlib import Path

# The mesh types, as `mesh_types.MESH_TYPES` defines them (a test keeps the two equal);
# spelled here so that parsing a command line imports nothing of the compiler.
MESH_TYPE_NAMES = ("static", "skinned", "instanced")


def surface_name(path: str | Path) -> str:
    """`samples/seed.surf.hlsl` -> `seed`: the output folder of a surface's variants."""
    name = Path(path).name
    for suffix in (".surf.hlsl", ".hlsl"):
        if name.endswith(suffix):
            return name[: -len(suffix)]
    return Path(name).stem
