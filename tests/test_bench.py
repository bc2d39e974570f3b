"""`shadergen bench`: the registry in the issue's order, every benchmark with a plot, and
the `generate` and `prune` benchmarks measured on one small surface (JSON, plot, device)."""

from __future__ import annotations

import argparse
import json

import pytest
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


def test_a_named_benchmark_without_its_input_is_an_error_not_a_traceback(
        tmp_path, monkeypatch, capsys):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "crosstl" else real(name, *a))
    assert main(["bench", "translate", "--corpus", str(tmp_path / "none.json")]) == 1
    assert "error: crosstl is not installed" in capsys.readouterr().err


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


def _script(name: str):
    """A module of scripts/ (not a package: the figures script imports its sibling)."""
    import importlib
    import sys

    folder = str(ROOT / "scripts")
    if folder not in sys.path:
        sys.path.insert(0, folder)
    return importlib.import_module(name)


def test_every_registered_benchmark_takes_json_and_plot():
    from shadergen.cli.main import _build_parser

    parser = _build_parser()
    for bench in all_benchmarks():
        assert bench.plot is not None, bench.name
        args = parser.parse_args(["bench", bench.name, "--json", "r.json", "--plot", "r.png"])
        assert (args.what, str(args.json), str(args.plot)) == (bench.name, "r.json", "r.png")


def test_lightmap_render_and_image_plots_draw_from_their_json(tmp_path):
    """The two plots added last, drawn from a result read back from JSON (what
    `regenerate_figures.py --from-json` does)."""
    from shadergen.bench import lightmap_image, lightmap_render
    from shadergen.bench.base import BenchResult

    rows = [{"pass": "material", "reconstruction": None, "material_ms": 40.0,
             "ratio_vs_material": 1.0, "ratio_vs_linear": 0.5, "mean_indirect": None,
             "rel_diff_vs_linear": None}]
    rows += [{"pass": "material-lightmap", "reconstruction": m, "material_ms": 80.0 + i,
              "ratio_vs_material": 2.0, "ratio_vs_linear": 1.0, "mean_indirect": 0.015,
              "rel_diff_vs_linear": 0.01 * i} for i, m in enumerate(("linear", "zh3"))]
    made = BenchResult("lightmap-render", lightmap_render.COLUMNS, rows, {"gl": "x"}, [],
                       {"size": [64, 48]})
    again = BenchResult.from_json(json.loads(json.dumps(made.to_json())))
    assert again == made
    lightmap_render.BENCHMARK.plot(again, tmp_path / "render.png")
    rows = [{"gi": "none", "reconstruction": None, "rel_rmse": 0.33, "rel_bias": -0.24,
             "pixels": 100, "bake_s": None},
            {"gi": "lightmap", "reconstruction": "linear", "rel_rmse": 0.1, "rel_bias": 0.02,
             "pixels": 100, "bake_s": 2.0}]
    image = BenchResult("lightmap-image", lightmap_image.COLUMNS, rows, {}, [],
                        {"size": [48, 36], "reference_noise": 0.014})
    lightmap_image.BENCHMARK.plot(image, tmp_path / "image.png")
    for name in ("render.png", "image.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_figure_the_readme_names_is_made_by_the_figures_script():
    """scripts/regenerate_figures.py: each row's options (full and --quick) parse with its
    benchmark's own parser, every docs/figures file the README names is one the script
    writes, and every image the README shows from docs/figures is committed."""
    import re

    figures = _script("regenerate_figures")
    from shadergen.bench.registry import benchmark

    for name, figure in figures.FIGURES.items():
        assert figure.argv[0] == figure.quick[0], name
        for argv in (figure.argv, figure.quick):
            parser = argparse.ArgumentParser()
            benchmark(argv[0]).add_arguments(parser)
            parser.parse_args(argv[1:])   # exits (fails the test) on an unknown option
        assert name.replace("_", "-").startswith(argv[0]) or argv[0] in name
    for full, quick in figures.SCRIPTS.values():
        assert (ROOT / full[0]).is_file() and quick[0] == full[0]
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    named = set(re.findall(r"docs/figures/([\w*]+)\.(?:png|json|txt)", readme))
    made = {*figures.FIGURES, *figures.SCRIPTS}
    for name in named:
        pattern = re.compile(name.replace("*", r"\w+") + "$")
        assert any(pattern.match(m) for m in made), name
    for image in re.findall(r"!\[[^]]*\]\((docs/figures/[\w.]+\.png)\)", readme):
        assert (ROOT / image).is_file(), image


def test_the_readme_tables_are_the_committed_figures():
    """Every generated block of the README is known, reads figures the script makes, and
    is exactly what docs/figures' JSON gives (a hand edit or a stale table fails)."""
    tables = _script("readme_tables")
    figures = _script("regenerate_figures")
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = {m["name"]: m["body"] for m in tables.BLOCK.finditer(readme)}
    assert blocks, "no generated blocks in README.md"
    for name, body in blocks.items():
        assert name in tables.TABLES, name
        assert set(tables.TABLES[name][0]) <= set(figures.FIGURES), name
        made = tables.block(name, ROOT / "docs" / "figures")
        assert made is None or body == made, f"README block {name} is not docs/figures'"


def test_quick_figure_end_to_end_rewrites_its_readme_block(tmp_path):
    """`--quick --only front_end` into a folder of its own: the benchmark runs, its JSON,
    plot and table land there with the run record, and a README's block is rewritten
    from them while a block whose JSON is absent is left alone."""
    figures = _script("regenerate_figures")
    readme = tmp_path / "README.md"
    untouched = "<!-- figure:build -->\nold build table\n<!-- /figure:build -->\n"
    readme.write_text("# x\n<!-- figure:front_end -->\nstale\n<!-- /figure:front_end -->\n"
                      + untouched)
    out = tmp_path / "figures"
    assert figures.main(["--quick", "--only", "front_end", "--out", str(out), "--readme",
                         str(readme)]) == 0
    data = json.loads((out / "front_end.json").read_text())
    assert data["benchmark"] == "front-end"
    assert data["run"]["command"] == "shadergen bench front-end --lines 600 --repeat 1"
    assert len(data["run"]["load_average"]) == 2
    assert (out / "front_end.png").stat().st_size > 0
    assert "x glslang" in (out / "front_end.txt").read_text()
    text = readme.read_text()
    assert "stale" not in text and untouched in text
    assert "| stage | CPU s | × glslang |" in text
    glslang = next(r for r in data["rows"] if r["stage"].startswith("glslangValidator"))
    assert f"| {glslang['stage']} | " in text
    assert "front-end --lines 600 --repeat 1" in text
    readme.write_text("<!-- figure:nonesuch -->\n<!-- /figure:nonesuch -->\n")
    with pytest.raises(SystemExit, match=r"unknown figure block\(s\): nonesuch"):
        _script("readme_tables").rewrite(readme, out)


def test_readme_table_numbers_read_as_the_prose_writes_them():
    tables = _script("readme_tables")
    assert [tables.sig(v) for v in (0.1095, 1379.2, 52.5, 7, None)] == [
        "0.110", "1,379", "52.5", "7", "–"]
    assert tables.fixed(-0.244, 3, sign=True) == "−0.244"
    assert [tables.count(n) for n in (1_000_000, 300_000, 1234)] == ["1M", "300k", "1,234"]
    assert tables.markdown(["a", "n"], [["x", "1"]], [False, True]) == (
        "| a | n |\n| --- | ---: |\n| x | 1 |\n")
