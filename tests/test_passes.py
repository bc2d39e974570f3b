"""Pass manifests: the built-in passes load; a bad manifest is a diagnostic at its line."""

from __future__ import annotations

from pathlib import Path

import pytest

from shadergen.codegen.passes import BUILTIN_PASSES, discover_passes, load_pass
from shadergen.util.diagnostics import CompileError, render_text

TARGET = '[[targets]]\nname = "color"\nsemantic = "SV_Target0"\ntype = "float4"\n'


def _pass(tmp_path: Path, manifest: str, name: str = "mine", ps: bool = True) -> Path:
    folder = tmp_path / "passes" / name
    folder.mkdir(parents=True)
    (folder / "pass.toml").write_text(manifest)
    if ps:
        (folder / "ps.hlsl.j2").write_text('{% extends frame %}\n')
    return folder


def _error(folder: Path) -> str:
    with pytest.raises(CompileError) as caught:
        load_pass(folder)
    return render_text(caught.value.diagnostics)


def test_builtin_passes():
    passes = discover_passes()
    assert tuple(passes) == tuple(sorted(BUILTIN_PASSES))
    assert passes["gbuffer"].surface_outputs == ("normal", "glossiness")
    assert passes["material"].light_function == "lightFuncLPP"
    assert passes["material"].offers == {"lightBuffer"}
    assert passes["depth"].targets == () and passes["depth"].pixel_shader == "side-effects"
    assert not passes["gbuffer"].applies_to("transparent")
    assert passes["forward"].applies_to("transparent")
    assert passes["forward"].stage_templates("vertex") == {"hlsl": "frame/vs.hlsl.j2",
                                                          "glsl": "frame/vs.glsl.j2"}


def test_user_pass_is_found_and_may_replace_a_builtin(tmp_path):
    _pass(tmp_path, 'description = "mine"\n' + TARGET)
    _pass(tmp_path, 'description = "my gbuffer"\n' + TARGET, name="gbuffer")
    passes = discover_passes([tmp_path])
    assert passes["mine"].description == "mine"
    assert passes["gbuffer"].description == "my gbuffer"
    assert passes["gbuffer"].stage_templates("pixel") == {"hlsl": "passes/gbuffer/ps.hlsl.j2",
                                                         "glsl": "passes/gbuffer/ps.hlsl.j2"}


@pytest.mark.parametrize(("manifest", "line", "message"), [
    ('description = "x"\nsurface_outputs = ["normal", "albedo"]\n' + TARGET, 2,
     "'surface_outputs' has an invalid entry 'albedo'; expected one of: normal, diffuse"),
    ('render_types = "opaque"\n' + TARGET, 1, "'render_types' must be a list"),
    ('light_function = "lightFuncDeferred"\n' + TARGET, 1,
     "'light_function' must be one of: lightFuncLPP, lightFuncForward"),
    ('offers = ["lightBuffer", "shadowMap"]\n' + TARGET, 1,
     "'offers' has an invalid entry 'shadowMap'"),
    ('pixel_shader = "sometimes"\n' + TARGET, 1, "'pixel_shader' must be one of"),
    ('description = "no targets"\n', 1, "a pass with no render targets must set"),
    ('description = "x"\n[[targets]]\nname = "c"\nsemantic = "COLOR0"\ntype = "float4"\n', 2,
     "render target semantic 'COLOR0' must be SV_Target0..7 or SV_Depth"),
    ('default_lighting = "lighting.hlsl"\n' + TARGET, 1, "'default_lighting' needs a"),
    ('description = "x\n' + TARGET, 1, "invalid pass manifest: "),
])
def test_manifest_errors(tmp_path, manifest, line, message):
    folder = _pass(tmp_path, manifest)
    text = _error(folder)
    assert text.startswith(f"{folder / 'pass.toml'}:{line}:"), text
    assert message in text, text


def test_missing_pixel_template(tmp_path):
    folder = _pass(tmp_path, TARGET, ps=False)
    assert "has no pixel-shader template 'ps.hlsl.j2'" in _error(folder)
