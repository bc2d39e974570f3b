"""The one stage table: every programmable stage and what each part of shadergen calls it.

Everything that names a stage reads this table: file suffixes (`<pass>.<mesh>.vs.hlsl`),
HLSL profiles, glslang's `-S` stage names, the frame templates per language, the render
harness's program slot (moderngl's keyword), and the order liveness flows in (backwards,
pixel → geometry → domain → hull → vertex).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Stage:
    """One row of the table."""

    name: str           # "vertex", ...: the key of stage plans, reflection `stages`, files
    suffix: str         # file suffix: vs hs ds gs ps cs
    profile: str        # HLSL profile, shader model 5
    glslang: str        # glslangValidator -S
    harness: str | None  # moderngl program keyword; None: not a draw stage
    frames: dict[str, str]  # language -> default frame template

    def frame(self, language: str) -> str:
        return self.frames[language]


def _frames(suffix: str) -> dict[str, str]:
    return {"hlsl": f"frame/{suffix}.hlsl.j2", "glsl": f"frame/{suffix}.glsl.j2"}


STAGES: tuple[Stage, ...] = (
    Stage("vertex", "vs", "vs_5_0", "vert", "vertex_shader", _frames("vs")),
    Stage("hull", "hs", "hs_5_0", "tesc", "tess_control_shader", _frames("hs")),
    Stage("domain", "ds", "ds_5_0", "tese", "tess_evaluation_shader", _frames("ds")),
    Stage("geometry", "gs", "gs_5_0", "geom", "geometry_shader", _frames("gs")),
    Stage("pixel", "ps", "ps_5_0", "frag", "fragment_shader", _frames("ps")),
    Stage("compute", "cs", "cs_5_0", "comp", None, _frames("cs")),
)
BY_NAME: dict[str, Stage] = {s.name: s for s in STAGES}
BY_SUFFIX: dict[str, Stage] = {s.suffix: s for s in STAGES}
DRAW_STAGES: tuple[Stage, ...] = tuple(s for s in STAGES if s.harness is not None)
STAGE_NAMES: tuple[str, ...] = tuple(s.name for s in STAGES)


def stage(name: str) -> Stage:
    """A stage by name (`vertex`) or file suffix (`vs`)."""
    found = BY_NAME.get(name) or BY_SUFFIX.get(name)
    if found is None:
        raise KeyError(f"unknown stage '{name}'; known: {', '.join(STAGE_NAMES)}")
    return found


def pipeline_order(names: Iterable[str]) -> list[Stage]:
    """The given stages in pipeline order (vertex first)."""
    wanted = set(names)
    return [s for s in STAGES if s.name in wanted]


def liveness_order(names: Iterable[str]) -> list[Stage]:
    """The given stages in the order liveness is computed: the last stage first."""
    return list(reversed(pipeline_order(names)))


def stage_of_file(filename: str) -> Stage | None:
    """The stage of a generated file `<pass>.<mesh>.<suffix>.<language>`, if it is one."""
    parts = filename.rsplit(".", 2)
    return BY_SUFFIX.get(parts[-2]) if len(parts) == 3 else None
