"""The build step: content-hash cache, scenes, depfiles, -j, interrupted builds."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, SAMPLES

from shadergen.cli.main import main
from shadergen.codegen import mesh_types
from shadergen.util import naming

SEED = (SAMPLES / "seed.surf.hlsl").read_text()


@pytest.fixture
def work(tmp_path, monkeypatch) -> Path:
    """Two surfaces, one with an include, in a scratch folder that is the working directory."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "include").mkdir()
    (tmp_path / "include" / "surface_common.hlsli").write_text(
        (SAMPLES / "include" / "surface_common.hlsli").read_text())
    (tmp_path / "seed.surf.hlsl").write_text(SEED)
    (tmp_path / "bumpy.surf.hlsl").write_text((SAMPLES / "normal_mapped.surf.hlsl").read_text())
    return tmp_path


def _build(*args: str) -> int:
    return main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out", "-q", *args])


def _snapshot(folder: Path) -> dict[str, tuple[bytes, int]]:
    return {str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*")) if p.is_file() and ".shadergen-cache" not in p.parts}


def _summary(capsys) -> str:
    return capsys.readouterr().err.strip().splitlines()[-1]


def test_mesh_type_names_match_the_table():
    assert tuple(mesh_types.MESH_TYPES) == naming.MESH_TYPE_NAMES


def test_a_no_op_rebuild_parses_nothing_and_writes_nothing(work, monkeypatch, capsys):
    assert _build() == 0
    before = _snapshot(work / "out")
    from shadergen.frontend import parse as parse_module
    from shadergen.semantics import check as check_module

    def refuse(*args, **kwargs):
        raise AssertionError("a no-op rebuild must not parse")

    monkeypatch.setattr(check_module, "check", refuse)
    monkeypatch.setattr(parse_module, "parse", refuse)
    assert main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out"]) == 0
    assert "0 built, 24 from cache" in _summary(capsys)
    assert _snapshot(work / "out") == before  # same bytes, same mtimes


def test_touching_one_include_rebuilds_only_its_surface(work, capsys):
    assert _build() == 0
    seed_before = _snapshot(work / "out" / "seed")
    include = work / "include" / "surface_common.hlsli"
    include.write_text(include.read_text() + "\n// edited\n")
    assert main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out"]) == 0
    assert "12 built, 12 from cache" in _summary(capsys)
    assert _snapshot(work / "out" / "seed") == seed_before


def test_options_and_templates_are_part_of_the_key(work, capsys):
    assert _build() == 0
    assert main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out", "-D", "X=1"]) == 0
    assert "24 built" in _summary(capsys)
    templates = work / "templates" / "passes" / "mine"
    templates.mkdir(parents=True)
    (templates / "pass.toml").write_text('[[targets]]\nname = "c"\nsemantic = "SV_Target0"\n'
                                         'type = "float4"\n')
    (templates / "ps.hlsl.j2").write_text('{% extends frame %}\n')
    assert main(["build", "seed.surf.hlsl", "-o", "out", "--pass", "gbuffer",
                 "--template-dir", "templates"]) == 0
    assert "3 built" in _summary(capsys)


@pytest.mark.parametrize("damage", ["truncate", "corrupt", "foreign", "delete-meta"])
def test_a_damaged_cache_entry_is_rebuilt_not_trusted(work, capsys, damage):
    assert _build() == 0
    entries = sorted((work / "out" / ".shadergen-cache" / "entries").iterdir())
    victim = entries[0]
    shader = next(p for p in victim.iterdir() if p.suffix == ".hlsl")
    if damage == "truncate":
        shader.write_bytes(shader.read_bytes()[:40])
    elif damage == "corrupt":
        shader.write_text(shader.read_text().replace("main", "mian"))
    elif damage == "foreign":
        meta = json.loads((victim / "entry.json").read_text())
        meta["key"] = "0" * 64
        (victim / "entry.json").write_text(json.dumps(meta))
    else:
        (victim / "entry.json").unlink()
    (work / "out" / "seed").rename(work / "out" / "seed.old")  # outputs must come back whole
    (work / "out" / "bumpy").rename(work / "out" / "bumpy.old")
    assert main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out"]) == 0
    summary = _summary(capsys)
    assert "12 built, 12 from cache" in summary  # only the damaged surface is rebuilt
    for name in ("seed", "bumpy"):
        old = {p.name: p.read_bytes() for p in (work / "out" / f"{name}.old").iterdir()}
        new = {p.name: p.read_bytes() for p in (work / "out" / name).iterdir()}
        assert new == old


def test_output_is_identical_for_any_jobs(work):
    assert _build("-j", "1", "--no-cache") == 0
    first = {k: v[0] for k, v in _snapshot(work / "out").items()}
    (work / "out").rename(work / "out1")
    assert _build("-j", "2", "--no-cache") == 0
    assert {k: v[0] for k, v in _snapshot(work / "out").items()} == first


def test_depfile_lists_every_input(work):
    assert _build("--depfile", "out/shadergen.d") == 0
    text = (work / "out" / "shadergen.d").read_text()
    target, _, rest = text.partition(":")
    assert target == "out/shadergen-manifest.json"
    inputs = [i.strip() for i in rest.replace("\\\n", " ").split()]
    assert str((work / "include" / "surface_common.hlsli").resolve()) in inputs
    assert str((work / "seed.surf.hlsl").resolve()) in inputs
    assert any(i.endswith("templates/frame/ps.hlsl.j2") for i in inputs)
    assert all(Path(i).is_file() for i in inputs)


def test_stale_outputs_are_removed_and_only_under_out(work):
    assert _build() == 0
    assert (work / "out" / "bumpy" / "depth.static.vs.hlsl").is_file()
    assert main(["build", "seed.surf.hlsl", "bumpy.surf.hlsl", "-o", "out", "-q",
                 "--pass", "gbuffer"]) == 0
    assert not (work / "out" / "bumpy" / "depth.static.vs.hlsl").exists()
    assert (work / "out" / "bumpy" / "gbuffer.static.ps.hlsl").is_file()
    outside = {p.name for p in work.iterdir()}
    assert outside == {"include", "seed.surf.hlsl", "bumpy.surf.hlsl", "out"}


SCENE = """
renderer = "light-pre-pass"
shadows = false
include_dirs = ["."]

[[object]]
surface = "seed.surf.hlsl"
mesh = "static"

[[object]]
surface = "bumpy.surf.hlsl"
mesh = "instanced"

[[object]]
surface = "glass.surf.hlsl"
mesh = "static"
"""


def test_a_scene_builds_only_what_it_draws(work, capsys):
    (work / "glass.surf.hlsl").write_text((SAMPLES / "glass.surf.hlsl").read_text())
    (work / "scene.toml").write_text(SCENE)
    assert main(["build", "--scene", "scene.toml", "-o", "out", "-q"]) == 0
    manifest = json.loads((work / "out" / "shadergen-manifest.json").read_text())
    variants = {(v["surface"], v["pass"], v["mesh"]) for v in manifest["variants"]}
    assert variants == {("seed", "gbuffer", "static"), ("seed", "material", "static"),
                        ("bumpy", "gbuffer", "instanced"), ("bumpy", "material", "instanced"),
                        ("glass", "forward", "static")}  # no skinned, no depth without shadows
    (work / "scene.toml").write_text(SCENE.replace("shadows = false", "shadows = true"))
    assert main(["build", "--scene", "scene.toml", "-o", "out", "-q"]) == 0
    manifest = json.loads((work / "out" / "shadergen-manifest.json").read_text())
    passes = {(v["surface"], v["pass"]) for v in manifest["variants"]}
    assert ("seed", "depth") in passes and ("glass", "depth") not in passes  # transparent


def test_scene_errors_point_at_the_line(work, capsys):
    (work / "scene.toml").write_text('renderer = "deferred"\n')
    assert main(["build", "--scene", "scene.toml", "-o", "out"]) == 1
    assert capsys.readouterr().err.startswith(
        "scene.toml:1:1: error: 'renderer' must be one of: light-pre-pass, forward")


def test_a_failed_build_writes_no_manifest(work, capsys):
    assert _build() == 0
    (work / "seed.surf.hlsl").write_text(SEED.replace("output.uv0 = input.uv0;",
                                                      "output.uv0 = input.uv9;"))
    assert _build() == 1
    manifest = work / "out" / "shadergen-manifest.json"
    stamp = manifest.stat().st_mtime_ns
    assert _build() == 1
    assert manifest.stat().st_mtime_ns == stamp  # untouched: a build system reruns it


def _slow_build(work: Path, jobs: str) -> tuple[subprocess.Popen, list[str]]:
    """A build long enough to interrupt in the middle: every sample surface."""
    for sample in SAMPLES.glob("*.surf.hlsl"):
        if not (work / sample.name).exists():
            (work / sample.name).write_text(sample.read_text())
    surfaces = sorted(p.name for p in work.glob("*.surf.hlsl"))
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen([sys.executable, "-m", "shadergen", "build", *surfaces, "-o",
                                "out", "-q", "-j", jobs], cwd=work, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               preexec_fn=_ctrl_c_by_default)
    return process, surfaces


def _ctrl_c_by_default() -> None:
    """The build as started from a terminal: a test run started in the background (a
    non-interactive shell's `&`, nohup) ignores SIGINT, its children inherit that, and
    Python then leaves SIGINT ignored, as a background job should; the build would not
    stop, and finish with exit 0."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize(("sig", "jobs"), [(signal.SIGINT, "1"), (signal.SIGKILL, "1"),
                                           (signal.SIGINT, "2"), (signal.SIGKILL, "2")])
def test_an_interrupted_build_leaves_nothing_a_later_build_trusts(work, sig, jobs):
    process, surfaces = _slow_build(work, jobs)
    deadline = time.monotonic() + 20
    entries = work / "out" / ".shadergen-cache" / "entries"
    while time.monotonic() < deadline and process.poll() is None:
        if entries.is_dir() and any(entries.iterdir()):
            break  # mid-build: some variants stored, others not yet
        time.sleep(0.01)
    process.send_signal(sig)
    process.wait(timeout=30)
    if sig == signal.SIGINT:  # a clean stop: exit 3, nothing written after the signal
        assert process.returncode == 3, process.stderr.read().decode()
        assert b"interrupted" in process.stderr.read()
    assert not (work / "out" / "shadergen-manifest.json").exists()
    assert main(["build", *surfaces, "-o", "out", "-q"]) == 0
    manifest = json.loads((work / "out" / "shadergen-manifest.json").read_text())
    assert len(manifest["variants"]) == 12 * (len(surfaces) - 1) + 3  # glass: forward only
    for relative in manifest["files"]:
        text = (work / "out" / relative).read_text()
        assert text.endswith("\n") and len(text) > 100
    leftovers = [p for p in (work / "out").rglob("*.tmp")]
    assert not leftovers or sig == signal.SIGKILL  # SIGKILL cannot clean, but nothing trusts it


def test_summary_and_progress(work, capsys, monkeypatch):
    assert main(["build", "seed.surf.hlsl", "-o", "out"]) == 0
    summary = _summary(capsys)
    assert summary.startswith("shadergen: 12 variants: 12 built, 0 from cache, ")
    assert summary.endswith(" s") and " failed in " in summary
    assert main(["build", "seed.surf.hlsl", "-o", "out", "-q"]) == 0
    assert capsys.readouterr().err == ""


def test_outputs_have_ordinary_permissions(work):
    previous = os.umask(0o022)
    try:
        assert _build("--depfile", "out/shadergen.d") == 0
    finally:
        os.umask(previous)
    for path in [work / "out" / "shadergen-manifest.json", work / "out" / "shadergen.d",
                 work / "out" / "seed" / "gbuffer.static.ps.hlsl"]:
        assert path.stat().st_mode & 0o777 == 0o644, path


def test_the_example_scene(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "out"
    assert main(["build", "--scene", "examples/scene.toml", "-o", str(out), "-q",
                 "--no-validate"]) == 0
    manifest = json.loads((out / "shadergen-manifest.json").read_text())
    assert {(v["surface"], v["pass"], v["mesh"]) for v in manifest["variants"]} == {
        ("seed", p, "static") for p in ("gbuffer", "material", "depth")} | {
        ("foliage_alphatest", p, "instanced") for p in ("gbuffer", "material", "depth")} | {
        ("normal_mapped", p, "skinned") for p in ("gbuffer", "material", "depth")} | {
        ("glass", "forward", "static")}
