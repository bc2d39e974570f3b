"""The one interface every output language implements (HLSL, GLSL and SPIR-V).

The generator decides *what* each stage contains (selection, liveness plan,
interface); a backend decides how that is written: it prints the selected
declarations in its language into the stage's template (`stage`), contributes its
section of the reflection (`reflection_section`), says where its files are named in
a reflection (its `Target` row) and compiles its own output with the reference
compiler (`validate`).  Adding a language is one module with a `Backend` subclass
and its row in `codegen/targets.py`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from shadergen.analysis.selection import Selection
from shadergen.analysis.stage_plan import StagePlan
from shadergen.codegen.program import StageProgram, SurfaceView
from shadergen.codegen.stages import Stage
from shadergen.codegen.targets import Target
from shadergen.tools.validate import ValidationResult


@dataclass(frozen=True)
class StageRequest:
    """One stage of one variant, as the generator decided it."""

    stage: Stage
    stem: str                 # `<pass>.<mesh>`: files are `<stem>.<suffix>.<extension>`
    templates: Mapping[str, str]  # backend name -> the pass's template for this stage
    selection: Selection
    plan: StagePlan
    template_reads: frozenset[str]  # uniforms the template's own code reads
    trim: bool                # cbuffers keep only the members kept code reads


class Backend(ABC):
    """An output language: its row of codegen/targets.py and how it writes a stage."""

    target: Target

    @property
    def name(self) -> str:
        return self.target.name

    def filename(self, request: StageRequest) -> str:
        return f"{request.stem}.{request.stage.suffix}.{self.target.extension}"

    @abstractmethod
    def stage(self, surface: SurfaceView, request: StageRequest,
              context: Mapping[str, Any]) -> StageProgram:
        """The stage's file: the selected declarations printed into its template."""

    def stage_after(self, surface: SurfaceView, request: StageRequest,
                    context: Mapping[str, Any], hlsl: StageProgram) -> StageProgram:
        """The stage's file once the HLSL backend has written the same stage (it always
        runs first): a backend compiling that HLSL (SPIR-V) takes it from here."""
        return self.stage(surface, request, context)

    def reflection_section(self, surface: SurfaceView, programs: list[StageProgram],
                           stage_names: Sequence[str]) -> dict[str, Any] | None:
        """The backend's own part of the reflection, naming a file (or None) for each of the
        pass's `stage_names`; None: the common part says it all."""
        return None

    @abstractmethod
    def validate(self, path: Path, stage: Stage) -> ValidationResult:
        """Compile one written stage file with the reference compiler."""
