"""The output languages (`--target` names): a light table the build reads without loading
any backend, and the backend implementing each, imported on first use.

HLSL is always generated: its programs are what the reflection's `stages` describe
(profiles, program hashes); SPIR-V is glslang's compile of that HLSL, a binary file.
Adding a language: a row here and a `Backend` subclass (codegen/backend.py) in the
module it names.
"""

from __future__ import annotations

import functools
import importlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Target:
    name: str             # the `--target` name
    extension: str        # file extension of its stage files
    reflection_key: str   # where a variant's reflection names its stage files
    implementation: str   # "module:Class" of its Backend

    def backend(self) -> Any:
        """The `codegen.backend.Backend` writing this language (imported on first use)."""
        return _load(self.implementation)

    def stage_files(self, reflection: Mapping[str, Any]) -> dict[str, dict[str, Any] | None]:
        """Stage name -> the reflection entry naming its file (None: no such stage)."""
        section = reflection.get(self.reflection_key) or {}
        return {name: entry for name, entry in section.items()
                if entry is None or (isinstance(entry, dict) and "file" in entry)}


TARGETS: dict[str, Target] = {t.name: t for t in (
    Target("hlsl", "hlsl", "stages", "shadergen.codegen.hlsl.backend:HlslBackend"),
    Target("glsl", "glsl", "glsl", "shadergen.codegen.glsl.backend:GlslBackend"),
    Target("spirv", "spv", "spirv", "shadergen.codegen.spirv.backend:SpirvBackend"),
)}


def target(name: str) -> Target:
    if name not in TARGETS:
        raise KeyError(f"unknown target '{name}'; known: {', '.join(TARGETS)}")
    return TARGETS[name]


@functools.cache
def _load(implementation: str) -> Any:
    module, _, name = implementation.partition(":")
    return getattr(importlib.import_module(module), name)()
