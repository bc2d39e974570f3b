"""The README's recipes, each done once here with a toy: add a pass with its own stage,
add a stage to the table, add a backend.  (Adding a pass: tests/test_build.py builds the
example `unlit` pass; adding a renderer: tests/test_render_registry.py.)"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from conftest import ROOT

from shadergen.build.driver import BuildOptions, build, generate
from shadergen.codegen import passes as passes_module
from shadergen.codegen import stages as stage_table
from shadergen.codegen import targets as target_table
from shadergen.codegen.backend import Backend, StageRequest
from shadergen.codegen.hlsl.backend import HlslBackend
from shadergen.codegen.passes import discover_passes
from shadergen.codegen.program import StageProgram, SurfaceView
from shadergen.codegen.stages import Stage
from shadergen.tools.validate import ValidationResult, validate_hlsl
from shadergen.util.hashing import program_hash

EXAMPLES = ROOT / "examples" / "templates"
SEED = ROOT / "samples" / "seed.surf.hlsl"


def test_a_pass_with_its_own_geometry_stage(tmp_path):
    """examples/templates/passes/shrink: `stages = ["geometry"]` and gs.{hlsl,glsl}.j2."""
    options = BuildOptions(out=tmp_path / "out", passes=["shrink"], meshes=["static"],
                           include_dirs=[ROOT / "samples"], template_dirs=[EXAMPLES],
                           targets=("hlsl", "glsl"), jobs=1, use_cache=False)
    result = build([SEED], options)  # validates every stage with glslang, GLSL too
    assert not result.has_errors and not result.internal_errors, result.diagnostics
    reflection = json.loads((tmp_path / "out" / "seed" / "shrink.static.json").read_text())
    assert list(reflection["stages"]) == ["vertex", "hull", "domain", "geometry", "pixel"]
    assert reflection["stages"]["hull"] is None and reflection["glsl"]["domain"] is None
    assert reflection["stages"]["geometry"]["profile"] == "gs_5_0"
    assert reflection["glsl"]["geometry"]["file"] == "seed/shrink.static.gs.glsl"
    gs = (tmp_path / "out" / "seed" / "shrink.static.gs.hlsl").read_text()
    assert "void main(triangle VTX_FUNC_OUTPUT input[3]" in gs
    # liveness passes through the geometry stage: the pixel stage's uv0 is still carried
    assert "float2 uv0 : TEXCOORD0;" in gs
    manifest = json.loads((tmp_path / "out" / "shadergen-manifest.json").read_text())
    assert manifest["variants"][0]["geometry"] == "seed/shrink.static.gs.hlsl"


def test_a_new_row_of_the_stage_table(monkeypatch, tmp_path):
    """A toy stage: a second geometry-like stage with its own suffix, named by a pass.
    File names, profiles, validation and pipeline order all come from the table."""
    toy = Stage("outline", "os", "gs_5_0", "geom", "geometry_shader",
                {"hlsl": "frame/os.hlsl.j2", "glsl": "frame/os.glsl.j2"})
    rows = (*stage_table.STAGES[:4], toy, *stage_table.STAGES[4:])
    monkeypatch.setattr(stage_table, "STAGES", rows)
    monkeypatch.setitem(stage_table.BY_NAME, "outline", toy)
    monkeypatch.setitem(stage_table.BY_SUFFIX, "os", toy)
    monkeypatch.setattr(passes_module, "EXTRA_STAGES", ("geometry", "outline"))
    folder = tmp_path / "templates" / "passes" / "outlined"
    folder.mkdir(parents=True)
    shrink = EXAMPLES / "passes" / "shrink"
    (folder / "pass.toml").write_text(
        (shrink / "pass.toml").read_text().replace('"geometry"', '"outline"'))
    for name in ("ps.hlsl.j2",):
        (folder / name).write_text((shrink / name).read_text())
    (folder / "os.hlsl.j2").write_text((shrink / "gs.hlsl.j2").read_text())
    spec = discover_passes([tmp_path / "templates"])["outlined"]
    assert spec.stages == ("vertex", "outline", "pixel")
    variants, diagnostics = generate(SEED, [spec], ["static"], [ROOT / "samples"],
                                     template_dirs=[tmp_path / "templates"])
    assert not [d for d in diagnostics if d.severity.value == "error"]
    files = variants[0].files
    assert "outlined.static.os.hlsl" in files
    assert variants[0].reflection["stages"]["outline"]["profile"] == "gs_5_0"
    shader = tmp_path / "outlined.static.os.hlsl"
    shader.write_text(files["outlined.static.os.hlsl"])
    assert validate_hlsl(shader, toy.glslang).ok


class StrippedHlsl(Backend):
    """A toy backend: the HLSL programs without comments and `#line` (what `program_hash`
    hashes), as `<pass>.<mesh>.<suffix>.min.hlsl`, validated by glslang's HLSL front end."""

    target = target_table.Target("stripped", "min.hlsl", "stripped",
                                 "test_recipes:StrippedHlsl")

    def stage(self, surface: SurfaceView, request: StageRequest,
              context: Mapping[str, Any]) -> StageProgram:
        full = HlslBackend().stage(surface, request, context)
        lines = [ln for ln in full.text.splitlines()
                 if ln.strip() and not ln.startswith(("#line ", "//"))]
        return StageProgram(self.filename(request), request.stage.name, "\n".join(lines) + "\n",
                            request.selection, full.globals_read, language=self.name)

    def reflection_section(self, surface: SurfaceView, programs: list[StageProgram],
                           stage_names) -> dict[str, Any]:
        files = {p.stage: f"{surface.name}/{p.filename}" for p in programs}
        return {name: ({"file": files[name]} if name in files else None)
                for name in stage_names}

    def validate(self, path: Path, stage: Stage) -> ValidationResult:
        return validate_hlsl(path, stage.glslang)


def test_a_new_backend(monkeypatch, tmp_path):
    monkeypatch.setitem(target_table.TARGETS, "stripped", StrippedHlsl.target)
    options = BuildOptions(out=tmp_path / "out", passes=["gbuffer"], meshes=["static"],
                           include_dirs=[ROOT / "samples"], targets=("hlsl", "stripped"),
                           jobs=1, use_cache=False)
    result = build([SEED], options)
    assert not result.has_errors and not result.internal_errors, result.internal_errors
    out = tmp_path / "out" / "seed"
    stripped = (out / "gbuffer.static.ps.min.hlsl").read_text()
    full = (out / "gbuffer.static.ps.hlsl").read_text()
    assert "#line" not in stripped and "#line" in full
    assert program_hash(stripped) == program_hash(full)
    reflection = json.loads((out / "gbuffer.static.json").read_text())
    assert reflection["stripped"]["pixel"] == {"file": "seed/gbuffer.static.ps.min.hlsl"}
