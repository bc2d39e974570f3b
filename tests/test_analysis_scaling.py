"""The liveness analysis costs what the program is, not 2^nesting: growth rates, not times.

Generated surfaces vary one dimension at a time — loop nesting, statements per
body, the length of a chain of helpers, the number of call sites that demand
different fields of a helper's result — and the test counts the statements the
analysis visits (`Dataflow.stmt` calls), a number independent of the machine.
Before loops remembered their fixpoint, each level of nesting doubled the count
(an inner loop re-iterated to its fixpoint on every iteration of the outer one).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from shadergen.analysis import dataflow
from shadergen.codegen.generator import SurfaceProgram
from shadergen.codegen.mesh_types import MESH_TYPES
from shadergen.codegen.passes import discover_passes
from shadergen.semantics.check import check

PASSES = discover_passes()

HEAD = """RenderType { opaque; };
ShaderConstant { float gloss : ui_slider_0_255_Gloss; };
TextureResource { Texture2D diffuseTex; };
struct Pair { float3 a; float b; float c; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = input.normal;
    output.uv0 = input.uv0;
    return output;
}
"""


def surface(depth: int = 4, statements: int = 50, helpers: int = 10, sites: int = 0) -> str:
    """A surface whose sufFunc runs `statements` statements inside `depth` nested loops,
    calling a chain of `helpers` helpers and, at `sites` extra call sites, a struct-valued
    helper of which each site reads a different field."""
    lines = [HEAD, "float h0(float x) { return x * 0.5f; }"]
    lines += [f"float h{i}(float x) {{ float y = h{i - 1}(x) + {i}.0f; return y * y; }}"
              for i in range(1, helpers)]
    lines.append("Pair mk(float3 v, float s) { Pair p; p.a = v * s; p.b = s + h0(s); "
                 "p.c = s * s; return p; }")
    lines += ["SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)", "{", "SUF_FUNC_OUTPUT output;",
              "float3 acc = float3(0, 0, 0); float w = 0.0f; float dead = 0.0f; float t = gloss;"]
    lines += [f"for (int i{d} = 0; i{d} < 2; ++i{d}) {{" for d in range(depth)]
    top = f"h{helpers - 1}"
    kinds = [f"t = {top}(t + w);", "acc += mk(acc, t).a;", "w = w + mk(acc, w).b;",
             f"dead = dead + {top}(t);", "if (w > 3.0f) { t = t * 0.5f; }"]
    lines += [kinds[s % len(kinds)] for s in range(statements)]
    fields = ["a.x", "a.y", "a.z", "b", "c"]
    lines += [f"w = w + mk(acc * {s + 1}.0f, t).{fields[s % len(fields)]};"
              for s in range(sites)]
    lines.append("}" * depth)
    lines += ["output.normal = input.normal;",
              "output.diffuse = diffuseTex.Sample(samplerLinear, input.uv0).rgb * acc + w;",
              "output.glossiness = t;", "return output;", "}"]
    return "\n".join(lines) + "\n"


def _visits(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, text: str) -> tuple[int, str]:
    """Statements the analysis visits for the gbuffer/static variant, and its pixel shader."""
    path = tmp_path / "scale.surf.hlsl"
    path.write_text(text)
    checked = check(path)
    assert not checked.errors, [d.message for d in checked.errors]
    count = 0
    visit = dataflow.Dataflow.stmt

    def counted(self, f, node, live):
        nonlocal count
        count += 1
        return visit(self, f, node, live)

    monkeypatch.setattr(dataflow.Dataflow, "stmt", counted)
    variant = SurfaceProgram(checked, str(path)).variant(PASSES["gbuffer"], MESH_TYPES["static"])
    monkeypatch.setattr(dataflow.Dataflow, "stmt", visit)
    pixel = next(s.text for s in variant.stages if s.stage == "pixel")
    return count, pixel


def test_nesting_depth_costs_linearly(tmp_path, monkeypatch):
    """12 nested loops cost at most 3x what 4 do (the issue's goal); per level, the
    growth is at most linear (it doubled per level before)."""
    counts = {d: _visits(tmp_path, monkeypatch, surface(depth=d))[0] for d in (2, 4, 8, 12)}
    assert counts[12] <= 3 * counts[4], counts
    per_level = (counts[12] - counts[4]) / 8
    assert per_level <= (counts[4] - counts[2]) / 2 * 2 + 50, counts  # no acceleration


def test_nested_loops_still_prune(tmp_path, monkeypatch):
    """Deep nesting keeps the analysis exact: the dead accumulators go, the rest stays.
    `acc` feeds only the diffuse (which gbuffer does not consume) and `mk`'s `v`, which
    the `.b` gbuffer reads never uses: the parameter goes, and `acc` with it."""
    _, pixel = _visits(tmp_path, monkeypatch, surface(depth=12, statements=10))
    assert "dead" not in pixel and "acc" not in pixel
    assert "Pair mk(float s)" in pixel and "w = w + mk(w).b;" in pixel and "i11" in pixel


def test_statements_per_body_cost_linearly(tmp_path, monkeypatch):
    small = _visits(tmp_path, monkeypatch, surface(depth=6, statements=25))[0]
    large = _visits(tmp_path, monkeypatch, surface(depth=6, statements=200))[0]
    assert large <= 8 * small * 1.5, (small, large)


def test_helper_chains_cost_linearly(tmp_path, monkeypatch):
    """A chain of helpers is summarised once per demand, not re-walked per call."""
    short = _visits(tmp_path, monkeypatch, surface(depth=3, statements=20, helpers=5))[0]
    long = _visits(tmp_path, monkeypatch, surface(depth=3, statements=20, helpers=40))[0]
    assert long - short <= (40 - 5) * 10, (short, long)


def test_call_sites_with_different_demands_cost_linearly(tmp_path, monkeypatch):
    """Each distinct demand of `mk` gets one summary; more call sites add only their own
    statements."""
    few = _visits(tmp_path, monkeypatch, surface(depth=3, statements=5, sites=10))[0]
    many = _visits(tmp_path, monkeypatch, surface(depth=3, statements=5, sites=80))[0]
    assert many <= 8 * few * 1.5, (few, many)
