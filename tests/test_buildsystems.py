"""Real CMake and Ninja builds: the manifest and depfile give correct incremental rebuilds.

These run the `cmake` and `ninja` programs (found next to the interpreter, where pip's
wheels put them, or on PATH).  CI installs both, so a missing one fails the tests rather
than skipping them: a skipped test here would hide broken build-system support.
"""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT, SAMPLES

MODULE = ROOT / "cmake" / "shadergen.cmake"
COMMENT = "shadergen: building shaders"
NO_WORK = "ninja: no work to do."


def _tool(name: str) -> str:
    """The pip wheel's copy next to the interpreter first (CI), then PATH."""
    beside = Path(sys.executable).parent / name
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    found = shutil.which(name)
    if found is None:
        pytest.fail(f"'{name}' is not installed: not next to {sys.executable} and not on "
                    f"PATH; install it (pip install {name}) to run the build-system tests",
                    pytrace=False)
    return found


@pytest.fixture(scope="module")
def cmake() -> str:
    return _tool("cmake")


@pytest.fixture(scope="module")
def ninja() -> str:
    return _tool("ninja")


@pytest.fixture
def bin_dir(tmp_path) -> Path:
    """A `shadergen` that runs this checkout, whether or not it is installed or on PATH."""
    folder = tmp_path / "bin"
    folder.mkdir()
    wrapper = folder / "shadergen"
    wrapper.write_text(
        "#!/bin/sh\n"
        f"PYTHONPATH={shlex.quote(str(ROOT))}${{PYTHONPATH:+:$PYTHONPATH}}\n"
        "export PYTHONPATH\n"
        f'exec {shlex.quote(sys.executable)} -m shadergen "$@"\n')
    wrapper.chmod(0o755)
    return folder


def _run(command: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    """Runs a build tool; its stdout and stderr together, failing with them on error."""
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=120)
    output = done.stdout + done.stderr
    if done.returncode != 0:
        pytest.fail(f"{shlex.join(command)} exited {done.returncode} in {cwd}:\n{output}",
                    pytrace=False)
    return output


def _edit(path: Path) -> None:
    """A real content change, as an editor would make."""
    path.write_text(path.read_text() + "\n// edited\n")


def _touch(path: Path) -> None:
    """A newer mtime and the same content: a rerun must change nothing."""
    path.touch()


def _copy_sources(folder: Path) -> None:
    """seed (no includes), normal_mapped and its include folder, and a decoy header."""
    (folder / "include").mkdir(parents=True)
    for name in ("seed.surf.hlsl", "normal_mapped.surf.hlsl"):
        shutil.copy(SAMPLES / name, folder / name)
    shutil.copy(SAMPLES / "include" / "surface_common.hlsli", folder / "include")
    (folder / "include" / "unused.hlsli").write_text("// included by nothing\n")
    (folder / "notes.txt").write_text("not an input\n")


def _configure(cmake: str, ninja: str, source: Path, build: Path, wrapper: Path) -> None:
    _run([cmake, "-S", str(source), "-B", str(build), "-G", "Ninja",
          f"-DCMAKE_MAKE_PROGRAM={ninja}", f"-DSHADERGEN_EXECUTABLE={wrapper}"], cwd=source)


# A space in the source folder checks the depfile's escaping end to end.
@pytest.mark.parametrize("folder", ["src", "src dir"])
def test_cmake_rebuilds_exactly_when_an_input_changes(tmp_path, cmake, ninja, bin_dir,
                                                       folder):
    """Builds once, then only for a real input: a surface's resolved #include, via DEPFILE."""
    source, build = tmp_path / folder, tmp_path / "build"
    _copy_sources(source)
    (source / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.20)\n"
        "project(shadergen_buildsystem_test NONE)\n"
        f'include("{MODULE.as_posix()}")\n'
        "shadergen_add_shaders(shaders\n"
        "  OUTPUT_DIR shaders\n"
        "  SURFACES seed.surf.hlsl normal_mapped.surf.hlsl\n"
        "  INCLUDE_DIRS .\n"
        "  PASSES gbuffer\n"
        "  MESHES static)\n")
    _configure(cmake, ninja, source, build, bin_dir / "shadergen")

    first = _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert COMMENT in first
    manifest = build / "shaders" / "shadergen-manifest.json"
    assert manifest.is_file()
    assert (build / "shaders" / "normal_mapped").is_dir()
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    _edit(source / "include" / "unused.hlsli")
    _edit(source / "notes.txt")
    assert NO_WORK in _run([ninja, "-C", str(build), "-n", "-d", "explain"], cwd=tmp_path)

    _edit(source / "include" / "surface_common.hlsli")
    explained = _run([ninja, "-C", str(build), "-n", "-d", "explain"], cwd=tmp_path)
    assert "surface_common.hlsli" in explained and "shadergen-manifest.json" in explained
    assert COMMENT in _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    # A touch reruns shadergen, which then leaves the manifest as it was; `restat` must
    # still make the next build a no-op instead of rerunning it forever.
    before = manifest.stat().st_mtime_ns
    _touch(source / "include" / "surface_common.hlsli")
    assert COMMENT in _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert manifest.stat().st_mtime_ns == before
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    _edit(source / "seed.surf.hlsl")
    assert COMMENT in _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)


def test_cmake_scene_tracks_the_surfaces_it_names(tmp_path, cmake, ninja, bin_dir):
    """SCENE alone: the surfaces come from the scene file, their dependencies from the depfile."""
    source, build = tmp_path / "src", tmp_path / "build"
    _copy_sources(source)
    (source / "scene.toml").write_text(
        'renderer = "forward"\nshadows = false\n\n'
        '[[object]]\nsurface = "seed.surf.hlsl"\nmesh = "static"\n\n'
        '[[object]]\nsurface = "normal_mapped.surf.hlsl"\nmesh = "static"\n')
    (source / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.20)\n"
        "project(shadergen_scene_test NONE)\n"
        f'include("{MODULE.as_posix()}")\n'
        "shadergen_add_shaders(shaders OUTPUT_DIR out/shaders SCENE scene.toml)\n")
    _configure(cmake, ninja, source, build, bin_dir / "shadergen")

    _run([ninja, "-C", str(build)], cwd=tmp_path)
    shaders = build / "out" / "shaders"
    assert (shaders / "shadergen-manifest.json").is_file()
    assert (shaders / "normal_mapped" / "forward.static.ps.hlsl").is_file()
    assert not (shaders / "normal_mapped" / "gbuffer.static.ps.hlsl").exists()
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    _edit(source / "normal_mapped.surf.hlsl")  # named only in the scene file
    assert "normal_mapped.surf.hlsl" in _run([ninja, "-C", str(build), "-n", "-d", "explain"],
                                             cwd=tmp_path)
    assert COMMENT in _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)


def test_cmake_example_configures_to_the_right_command(tmp_path, cmake, ninja, bin_dir):
    """examples/cmake as shipped: its ../../samples paths resolve (a dry run: building every
    sample is already the Ninja example's job, and slow)."""
    build = tmp_path / "build"
    _configure(cmake, ninja, ROOT / "examples" / "cmake", build, bin_dir / "shadergen")
    planned = _run([ninja, "-C", str(build), "-t", "commands", "sample_shaders"], cwd=tmp_path)
    command = next(line for line in planned.splitlines() if " build " in line)
    for surface in SAMPLES.glob("*.surf.hlsl"):
        assert str(surface) in command
    shaders = build / "shaders"
    assert f"-I {SAMPLES}" in command and f"-o {shaders} " in command
    assert f"--depfile {shaders / 'shadergen.d'} -q" in command


def test_hand_written_ninja_example(tmp_path, ninja, bin_dir):
    """examples/ninja/build.ninja, run as its README says, from a copy of the repo root."""
    shutil.copytree(SAMPLES, tmp_path / "samples")
    (tmp_path / "examples" / "ninja").mkdir(parents=True)
    shutil.copy(ROOT / "examples" / "ninja" / "build.ninja", tmp_path / "examples" / "ninja")
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    command = [ninja, "-f", "examples/ninja/build.ninja"]

    assert "SHADERGEN out" in _run(command, cwd=tmp_path, env=env)
    assert (tmp_path / "out" / "shadergen-manifest.json").is_file()
    assert (tmp_path / "out" / "normal_mapped").is_dir()
    assert NO_WORK in _run(command, cwd=tmp_path, env=env)

    (tmp_path / "samples" / "unrelated.txt").write_text("not an input\n")
    assert NO_WORK in _run(command, cwd=tmp_path, env=env)

    # Touched, not edited: this reruns the command but not the (slow) whole build.
    manifest = tmp_path / "out" / "shadergen-manifest.json"
    before = manifest.stat().st_mtime_ns
    _touch(tmp_path / "samples" / "include" / "surface_common.hlsli")
    explained = _run([*command, "-n", "-d", "explain"], cwd=tmp_path, env=env)
    assert "surface_common.hlsli" in explained
    assert "SHADERGEN out" in _run(command, cwd=tmp_path, env=env)
    assert manifest.stat().st_mtime_ns == before
    assert NO_WORK in _run(command, cwd=tmp_path, env=env)  # thanks to restat = 1


def test_cmake_per_surface_nodes_rebuild_one_surface_and_merge(tmp_path, cmake, ninja, bin_dir):
    """PER_SURFACE: one command, output and depfile per surface, then `shadergen merge`; an
    include used by one surface reruns that surface's node and the merge, nothing else."""
    source, build = tmp_path / "src", tmp_path / "build"
    _copy_sources(source)
    (source / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.20)\n"
        "project(shadergen_per_surface_test NONE)\n"
        f'include("{MODULE.as_posix()}")\n'
        "shadergen_add_shaders(shaders\n"
        "  OUTPUT_DIR shaders\n"
        "  SURFACES seed.surf.hlsl normal_mapped.surf.hlsl\n"
        "  INCLUDE_DIRS .\n"
        "  PASSES gbuffer depth\n"
        "  MESHES static\n"
        "  PER_SURFACE)\n")
    _configure(cmake, ninja, source, build, bin_dir / "shadergen")
    planned = _run([ninja, "-C", str(build), "-t", "commands", "shaders"], cwd=tmp_path)
    nodes = [line for line in planned.splitlines() if " build " in line]
    assert len(nodes) == 2 and all(line.count(".surf.hlsl") == 1 for line in nodes)
    assert " merge " in planned.splitlines()[-1]

    first = _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert "shadergen: building seed" in first and "shadergen: building normal_mapped" in first
    assert "shadergen: merging" in first
    shaders = build / "shaders"
    manifest = json.loads((shaders / "shadergen-manifest.json").read_text())
    assert sorted({v["surface"] for v in manifest["variants"]}) == ["normal_mapped", "seed"]
    assert len(manifest["variants"]) == 4
    assert all((shaders / name).is_file() for name in manifest["files"])
    parts = sorted(p.name for p in (shaders / ".shadergen-parts").glob("*.json"))
    assert parts == ["normal_mapped.json", "seed.json"]
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    seed_part = shaders / ".shadergen-parts" / "seed.json"
    seed_stamp = seed_part.stat().st_mtime_ns
    _edit(source / "include" / "surface_common.hlsli")  # normal_mapped includes it
    rebuilt = _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert "shadergen: building normal_mapped" in rebuilt
    assert "shadergen: building seed" not in rebuilt and "shadergen: merging" in rebuilt
    assert seed_part.stat().st_mtime_ns == seed_stamp
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)

    _touch(source / "seed.surf.hlsl")  # reruns seed's node; its part is unchanged: restat
    merged = shaders / "shadergen-manifest.json"
    before = merged.stat().st_mtime_ns
    again = _run([ninja, "-C", str(build)], cwd=tmp_path)
    assert "shadergen: building seed" in again and "shadergen: merging" not in again
    assert merged.stat().st_mtime_ns == before
    assert NO_WORK in _run([ninja, "-C", str(build)], cwd=tmp_path)


def test_hand_written_per_surface_ninja_example(tmp_path, ninja, bin_dir):
    """examples/ninja/per_surface.ninja: one node per sample and a merge; building one
    part builds one surface only, and the merge lists what the parts built."""
    shutil.copytree(SAMPLES, tmp_path / "samples")
    (tmp_path / "examples" / "ninja").mkdir(parents=True)
    shutil.copy(ROOT / "examples" / "ninja" / "per_surface.ninja",
                tmp_path / "examples" / "ninja")
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    command = [ninja, "-f", "examples/ninja/per_surface.ninja"]
    planned = _run([*command, "-t", "commands"], cwd=tmp_path, env=env).splitlines()
    assert len([line for line in planned if " build samples/" in line]) == len(
        list(SAMPLES.glob("*.surf.hlsl")))
    assert " merge " in planned[-1]

    part = "out/.shadergen-parts/seed.json"
    output = _run([*command, part], cwd=tmp_path, env=env)
    assert "SHADERGEN samples/seed.surf.hlsl" in output and "normal_mapped" not in output
    assert sorted(p.name for p in (tmp_path / "out").iterdir() if not p.name.startswith(".")
                  ) == ["seed"]
    assert NO_WORK in _run([*command, part], cwd=tmp_path, env=env)
