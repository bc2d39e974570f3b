"""What the generator produces and what its backends and reflection read: stage programs,
variants, and the surface-wide facts a stage is printed from (`SurfaceView`)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from shadergen.analysis.selection import Selection
from shadergen.analysis.stage_plan import Plan, StagePlan
from shadergen.codegen.lowering import Lowering
from shadergen.semantics.check import CheckedUnit
from shadergen.semantics.material_params import MaterialParam, RenderState
from shadergen.util.diagnostics import Diagnostic
from shadergen.util.hashing import program_hash


class SurfaceView(Protocol):
    """A checked, lowered surface as backends and the reflection see it."""

    name: str
    path: str
    defines: Mapping[str, str]
    template_dirs: Sequence[Path]
    checked: CheckedUnit
    lowering: Lowering
    params: list[MaterialParam]
    render_state: RenderState
    sampler_states: dict[str, dict[str, Any]]  # a surface sampler's FX block, as reflected

    def globals_read(self, selection: Selection, plan: StagePlan) -> set[str]: ...


@dataclass(frozen=True)
class StageProgram:
    """One generated shader: its file name, stage, text and what it selected."""

    filename: str
    stage: str  # a stage-table name: "vertex", "pixel", ...
    text: str | bytes  # bytes: a binary target's (SPIR-V)
    selection: Selection
    globals_read: set[str] = field(default_factory=set)
    language: str = "hlsl"  # the backend that wrote it
    bindings: dict[str, Any] | None = None  # backend facts for its reflection section

    @property
    def program_hash(self) -> str:
        """The program without comments and `#line`: equal hashes, interchangeable shaders."""
        return program_hash(self.text)


@dataclass
class Variant:
    """(surface, pass, mesh type, defines): the files to write and the reflection."""

    surface: str
    pass_name: str
    mesh: str
    stages: list[StageProgram]
    reflection: dict[str, Any]
    omitted_pixel_reason: str | None = None
    plan: Plan | None = None
    unpruned: dict[str, Selection] | None = None  # stage -> the whole (unpruned) selection
    interface: Any = None  # the synthesized structs (codegen.interface.Interface)

    @property
    def warnings(self) -> list[Diagnostic]:
        return list(self.plan.warnings) if self.plan is not None else []

    @property
    def stem(self) -> str:
        return f"{self.pass_name}.{self.mesh}"

    def programs(self, language: str = "hlsl") -> dict[str, StageProgram]:
        """Stage name -> the stage program the backend `language` wrote."""
        return {s.stage: s for s in self.stages if s.language == language}

    @property
    def files(self) -> dict[str, str | bytes]:
        out = {s.filename: s.text for s in self.stages}
        out[f"{self.stem}.json"] = json.dumps(self.reflection, indent=2) + "\n"
        return out
