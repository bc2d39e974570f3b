"""`shadergen translate --batch`: many translations in one process, each as if run alone."""

from __future__ import annotations

import json

import pytest
from conftest import ROOT

from shadergen.cli.main import main

FIXTURES = ROOT / "tests" / "hlsl" / "translate"


def _run(capsys, *args: str) -> tuple[int, str]:
    capsys.readouterr()
    try:
        code = main(["translate", *args])
    except SystemExit as error:  # argparse's usage errors
        code = int(error.code or 0)
    return code, capsys.readouterr().err


def _jobs(tmp_path, jobs: list) -> str:
    path = tmp_path / "jobs.json"
    path.write_text(json.dumps(jobs))
    return str(path)


def test_a_batch_writes_what_each_job_alone_writes(tmp_path, capsys):
    jobs = [
        {"path": str(FIXTURES / "blur.cs.hlsl"), "stage": "cs", "entry": "main",
         "output": str(tmp_path / "blur.comp"), "bindings": str(tmp_path / "blur.json")},
        {"path": str(FIXTURES / "skin.vs.hlsl"), "stage": "vs", "entry": "main",
         "output": str(tmp_path / "skin.hlsl"), "target": "hlsl"},
        {"path": str(FIXTURES / "edges.gs.hlsl"), "stage": "gs", "entry": "edges",
         "output": str(tmp_path / "edges.geom"), "defines": {"UNUSED": "1"}},
    ]
    assert _run(capsys, "--batch", _jobs(tmp_path, jobs)) == (0, "")
    for job in jobs:
        alone = tmp_path / ("alone-" + job["output"].rsplit("/", 1)[1])
        args = ["--stage", job["stage"], "--entry", job["entry"], "-o", str(alone),
                "--target", job.get("target", "glsl"), job["path"]]
        assert _run(capsys, *args)[0] == 0
        assert (tmp_path / job["output"]).read_text() == alone.read_text()
    assert json.loads((tmp_path / "blur.json").read_text())["numthreads"] == [8, 8, 1]


def test_a_failing_job_is_reported_and_the_others_still_written(tmp_path, capsys):
    bad = tmp_path / "bad.hlsl"
    bad.write_text("float4 main() : SV_Target { return undeclared; }\n")
    jobs = [{"path": str(bad), "stage": "ps", "entry": "main", "output": str(tmp_path / "a")},
            {"path": str(FIXTURES / "blur.cs.hlsl"), "stage": "cs", "entry": "main",
             "output": str(tmp_path / "b")}]
    code, err = _run(capsys, "--batch", _jobs(tmp_path, jobs), "--no-validate")
    assert code == 1 and "bad.hlsl:1:" in err and "undeclared" in err
    assert not (tmp_path / "a").exists() and "void main_hlsl(" in (tmp_path / "b").read_text()


def test_no_validate_skips_glslang(tmp_path, capsys, monkeypatch):
    import shadergen.build.translate as translate_module

    def refuse(*_):
        raise AssertionError("glslang was run")

    monkeypatch.setattr(translate_module, "check_glsl", refuse)
    args = ["--stage", "cs", "--entry", "main", "-o", str(tmp_path / "o"),
            str(FIXTURES / "blur.cs.hlsl")]
    assert _run(capsys, *args, "--no-validate")[0] == 0
    code, err = _run(capsys, *args)
    assert code == 3 and "glslang was run" in err


@pytest.mark.parametrize(("jobs", "message"), [
    ("[{", "cannot read the batch file"),
    ('{"path": "x"}', "expected a JSON list of jobs"),
    ('[{"path": "x", "stage": "ps", "entry": "main"}]', "job 1: 'output' must be a string"),
    ('[{"path": "x", "stage": "ps", "entry": "m", "output": "o", "colour": 1}]',
     "job 1: unknown key 'colour'"),
    ('[{"path": "x", "stage": "ts", "entry": "m", "output": "o"}]', "stage 'ts'"),
    ('[{"path": "x", "stage": "ps", "entry": "m", "output": "o", "defines": {"A": 1}}]',
     "'defines' an object of strings"),
])
def test_a_bad_batch_file_is_a_usage_error(jobs, message, tmp_path, capsys):
    path = tmp_path / "jobs.json"
    path.write_text(jobs)
    code, err = _run(capsys, "--batch", str(path))
    assert code == 2 and message in err, err


def test_batch_and_single_file_options_do_not_mix(tmp_path, capsys):
    code, err = _run(capsys, "--batch", _jobs(tmp_path, []), "--stage", "ps", "x.hlsl")
    assert code == 2 and "no PATH, --stage" in err
    code, err = _run(capsys, "--stage", "ps", "--entry", "main", "x.hlsl")
    assert code == 2 and "needs --stage, --entry, -o and PATH" in err


def test_the_benchmarks_batch_process_translates_every_shader(tmp_path):
    """`bench translate` times `python -m shadergen translate --batch` as a user runs it."""
    from shadergen.bench.translate import _batch

    entries = [{"path": "blur.cs.hlsl", "stage": "comp", "entry": "main", "include_dirs": [],
                "defines": {}},
               {"path": "edges.gs.hlsl", "stage": "geom", "entry": "edges",
                "include_dirs": ["."], "defines": {"X": "1"}}]
    measured = _batch(entries, FIXTURES)
    assert measured is not None and measured["exit"] == 0
    assert measured["shaders"] == measured["written"] == 2
    assert measured["cpu"] > 0 and measured["seconds"] > 0
    assert _batch([], FIXTURES) is None
