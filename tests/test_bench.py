"""`shadergen bench`: the registry in the issue's order, every benchmark with a plot, and
the `generate` and `prune` benchmarks measured on one small surface (JSON, plot, device)."""

from __future__ import annotations

import argparse
import json

from conftest import ROOT

from shadergen.bench.registry import MODULES, all_benchmarks
from shadergen.cli.main import main

SURFACE = ROOT / "tests" / "scenes" / "plain_lit.surf.hlsl"


def test_every_benchmark_the_issue_lists_is_registered_and_plots():
    names = [b.name for b in all_benchmarks()]
    assert names == list(MODULES)
    listed = {"front-end", "generate", "build", "prune", "translate", "ssao", "lightmap", "corpus"}
    assert listed <= set(names)
    assert all(b.plot is not None for b in all_benchmarks() if b.name in listed)


def test_bench_with_no_argument_skips_what_has_no_input(tmp_path, monkeypatch, capsys):
    """A benchmark whose input is outside the repository says so and is skipped."""
    from shadergen.bench import corpus

    parser = argparse.ArgumentParser()
    corpus.BENCHMARK.add_arguments(parser)
    options = parser.parse_args(["--manifest", str(tmp_path / "none.json")])
    assert corpus.BENCHMARK.missing(options) == f"no corpus manifest at {tmp_path / 'none.json'}"


def test_bench_generate_times_each_variant_beside_glslang(tmp_path, capsys):
    out, picture = tmp_path / "generate.json", tmp_path / "generate.png"
    assert main(["bench", "generate", "--repeat", "1", "--surfaces", str(SURFACE), "--json",
                 str(out), "--plot", str(picture)]) == 0
    data = json.loads(out.read_text())
    assert data["device"]["glslang"] and data["device"]["cpu"]
    variants = [r for r in data["rows"] if r["surface"] == "plain_lit"
                and not r["variant"].startswith("all ")]
    assert len(variants) == 12   # 4 passes x 3 mesh types
    assert all(r["shadergen ms"] > 0 and r["glslang ms"] > 0 for r in data["rows"])
    total = data["rows"][-1]
    assert total["x glslang"] == total["shadergen ms"] / total["glslang ms"]
    assert picture.stat().st_size > 0
    assert "x glslang" in capsys.readouterr().out


def test_bench_prune_counts_against_spirv_opt(tmp_path):
    out, picture = tmp_path / "prune.json", tmp_path / "prune.png"
    assert main(["bench", "prune", "--surfaces", str(SURFACE), "--json", str(out), "--plot",
                 str(picture)]) == 0
    data = json.loads(out.read_text())
    assert data["device"]["spirv-opt"].startswith("SPIRV-Tools")
    rows, total = data["rows"][:-1], data["rows"][-1]
    assert len(rows) == 12
    for row in rows:
        assert row["opt pruned"] <= row["opt unpruned"] <= row["unpruned"]
        assert row["pruned"] <= row["unpruned"]
        for count in ("outputs", "inputs", "resources"):
            assert row[f"{count} opt pruned"] <= row[f"{count} opt unpruned"]
    assert total["opt pruned"] < total["opt unpruned"]   # the depth pass drops the normal
    assert total["opt unpruned"] == sum(r["opt unpruned"] for r in rows)
    assert picture.stat().st_size > 0


def test_every_figure_the_readme_names_is_made_by_the_figures_script():
    """scripts/regenerate_figures.py: each row's options parse with its benchmark's own
    parser, and every docs/figures file the README names is one the script writes."""
    import importlib.util
    import re

    spec = importlib.util.spec_from_file_location("figures", ROOT / "scripts" /
                                                  "regenerate_figures.py")
    figures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(figures)
    from shadergen.bench.registry import benchmark

    for name, argv in figures.FIGURES.items():
        parser = argparse.ArgumentParser()
        benchmark(argv[0]).add_arguments(parser)
        parser.parse_args(argv[1:])   # exits (fails the test) on an unknown option
        assert name.replace("_", "-").startswith(argv[0]) or argv[0] in name
    for script, *_ in figures.SCRIPTS.values():
        assert (ROOT / script).is_file()
    named = set(re.findall(r"docs/figures/([\w*]+)\.(?:png|json|txt)",
                           (ROOT / "README.md").read_text(encoding="utf-8")))
    made = {*figures.FIGURES, *figures.SCRIPTS}
    for name in named:
        pattern = re.compile(name.replace("*", r"\w+") + "$")
        assert any(pattern.match(m) for m in made), name
