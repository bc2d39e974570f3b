"""shadergen's GLSL renders what glslang + SPIRV-Cross render from its HLSL, on every variant.

Also the pruning check the dataflow issue asked for once a renderer existed:
pruned and unpruned programs give bit-identical render targets on the same inputs.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

from shadergen.build.driver import generate
from shadergen.cli.main import main
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.render.core.context import gl_context
from shadergen.render.core.draw import render
from shadergen.render.core.program import variant_sources
from shadergen.render.core.scene_inputs import make_inputs
from shadergen.render.crosscheck import crosscheck, crosscheck_variant

SURFACES = sorted([*(p.relative_to(ROOT) for p in (ROOT / "samples").glob("*.surf.hlsl")),
                   *(p.relative_to(ROOT) for p in (ROOT / "tests" / "surfaces").glob(
                       "*.surf.hlsl"))])


@pytest.mark.parametrize("surface", SURFACES, ids=lambda p: p.name)
def test_every_variant_matches_spirv_cross(surface, monkeypatch):
    monkeypatch.chdir(ROOT)
    result, diagnostics = crosscheck([surface], [], [], ["samples"])
    assert not [d for d in diagnostics if d.severity.value == "error"]
    assert result.renderer  # recorded with every result
    assert len(result.rows) >= 3
    for row in result.rows:
        assert row.max_difference <= 1e-5, row
        assert row.covered > 100, row  # the test mesh really was drawn


@pytest.mark.parametrize("surface", SURFACES, ids=lambda p: p.name)
def test_pruned_and_unpruned_programs_render_identically(surface, monkeypatch):
    monkeypatch.chdir(ROOT)
    passes = list(discover_passes().values())
    pruned, _ = generate(surface, passes, list(MESH_TYPES), ["samples"], targets=("hlsl", "glsl"))
    whole, _ = generate(surface, passes, list(MESH_TYPES), ["samples"], targets=("hlsl", "glsl"),
                        prune=False)
    for small, big in zip(pruned, whole, strict=True):
        stem = small.stem
        inputs = make_inputs(big.reflection, seed=3, size=(40, 40))
        images = []
        for variant in (small, big):
            images.append(render(variant_sources(variant.files, stem), variant.reflection,
                                 inputs).targets)
        assert images[0].keys() == images[1].keys()
        for name in images[0]:
            assert np.array_equal(images[0][name], images[1][name]), (stem, name)


def test_a_translation_bug_is_caught(monkeypatch):
    """The oracle is not vacuous: a wrong GLSL program is reported."""
    monkeypatch.chdir(ROOT)
    spec = discover_passes()["forward"]
    [variant], _ = generate("samples/seed.surf.hlsl", [spec], ["static"], ["samples"],
                            targets=("hlsl", "glsl"))
    name = "forward.static.ps.glsl"
    variant.stages = [s for s in variant.stages if s.filename != name] + [
        type(variant.stages[0])(name, "pixel", variant.files[name].replace(
            "result.color = ", "result.color = 0.5 * "), variant.stages[0].selection)]
    rows, _, _ = crosscheck_variant(variant)
    assert rows[0].max_difference > 1e-3


def test_crosscheck_command(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["crosscheck", "samples/seed.surf.hlsl", "--pass", "gbuffer", "--mesh",
                 "skinned"]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"# {gl_context().info['GL_RENDERER']} · ")
    assert "seed/gbuffer.skinned" in out and "1 render targets, 0 over tolerance" in out


def test_float_outputs_compare_relative_above_one_and_absolute_below():
    """The issue's 1e-5 relative: two units in the last place of 135.76 (3e-5 absolute)
    agree, 2e-5 at 0.5 does not, and a finite value against an infinite one never does."""
    import numpy as np

    from shadergen.render.crosscheck import compare_written

    ours = {"big": np.array([135.76323, -2.0], np.float32),
            "small": np.array([0.5, 0.0], np.float32),
            "finite": np.array([1.0], np.float32), "count": np.array([3, 4], np.uint32)}
    theirs = {"big": np.array([135.76326, -2.00001], np.float32),
              "small": np.array([0.50002, 0.0], np.float32),
              "finite": np.array([np.inf], np.float32), "count": np.array([3, 5], np.uint32)}
    rows = {r.resource: r for r in compare_written(ours, theirs, {"big", "small", "finite"})}
    assert rows["big"].max_difference < 1e-5 < rows["small"].max_difference < 3e-5
    assert rows["finite"].max_difference == np.inf
    assert (rows["count"].kind, rows["count"].max_difference) == ("integer", 1.0)


def test_an_oracle_pair_the_translation_does_not_use_is_an_error(tmp_path):
    """Left unbound, the oracle's combined sampler read whatever texture unit 0 held, which
    may be the very texture ours read: a translation that sampled the wrong texture passed."""
    import pytest

    from shadergen.build.translate import translate
    from shadergen.render.core.compute import ComputeError, dispatch, seeded_resources

    path = tmp_path / "sample.cs.hlsl"
    path.write_text("Texture2D Tex : register(t0);\nSamplerState Lin : register(s0);\n"
                    "RWStructuredBuffer<float4> Out : register(u0);\n[numthreads(8, 1, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n"
                    "{ Out[id.x] = Tex.SampleLevel(Lin, float2(0.5, 0.5), 0); }\n")
    translation = translate(path, "cs", "main")
    oracle = ("#version 450\nlayout(local_size_x = 8) in;\n"
              "layout(binding = 0, std430) buffer Out { vec4 _data[]; } Out_1;\n"
              "uniform sampler2D SPIRV_Cross_CombinedTexLin;\n"
              "uniform sampler2D SPIRV_Cross_CombinedOtherLin;\n"
              "void main() { Out_1._data[gl_GlobalInvocationID.x] = "
              "textureLod(SPIRV_Cross_CombinedTexLin, vec2(0.5), 0.0) + "
              "textureLod(SPIRV_Cross_CombinedOtherLin, vec2(0.5), 0.0); }\n")
    resources = seeded_resources(translation.bindings)
    with pytest.raises(ComputeError, match="SPIRV_Cross_CombinedOtherLin"):
        dispatch(oracle, translation.bindings, resources, (1, 1, 1), oracle=True)
