"""A built variant as the build step carries it: its identity, and its files or where to
load them from (the cache)."""

from __future__ import annotations

from dataclasses import dataclass

from shadergen.build.cache import Cache
from shadergen.util.naming import MESH_TYPE_NAMES


@dataclass(slots=True)
class BuiltVariant:
    """A variant's identity and files; `files` is None while they rest in the cache
    (`texts` loads them: an up-to-date variant whose placement is unchanged never does)."""

    surface: str
    pass_name: str
    mesh: str
    key: str
    files: dict[str, str | bytes] | None  # bytes: a binary target's files (SPIR-V)
    inputs: dict[str, str]
    source: str
    defines: dict[str, str]
    cache: Cache | None = None        # where `files` rest when they are None
    request_key: str = ""             # the surface's key in the cache (its record's name)

    def produced(self) -> list:
        """The variant as its surface's cache record lists it."""
        return [self.surface, self.pass_name, self.mesh, self.key, self.source, self.defines]

    def texts(self) -> dict[str, str | bytes]:
        if self.files is None:
            entry = self.cache.load(self.key) if self.cache is not None else None
            if entry is None:
                raise Damaged(self)
            self.files = entry.files
        return self.files


class Damaged(Exception):
    """A variant's cache entry went bad after the build decided not to rebuild it."""


def variant_order(surface: str, pass_name: str, mesh: str) -> tuple:
    """The manifest's order; the static variant comes first and owns a program it shares.

    Surfaces sort as their folders (`name/`), so the manifest's sorted file list is
    the surfaces' own lists one after the other.
    """
    rank = MESH_TYPE_NAMES.index(mesh) if mesh in MESH_TYPE_NAMES else 99
    return (surface + "/", pass_name, rank, mesh)
