"""Builds that cost what changed (stat index, placement records) and builds that share OUT
(the lock): no-op work, byte-identity with a cold build, two builds racing, one killed."""

from __future__ import annotations

import errno
import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import ROOT, SAMPLES

from shadergen.build import cache as cache_module
from shadergen.build import place as place_module
from shadergen.build.lock import lock_path
from shadergen.cli.main import main
from shadergen.util import hashing

SURFACES = ("seed.surf.hlsl", "bumpy.surf.hlsl")


@pytest.fixture
def work(tmp_path, monkeypatch) -> Path:
    """Two surfaces and an include, all last modified a minute ago (not "racy")."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "include").mkdir()
    shutil.copy(SAMPLES / "include" / "surface_common.hlsli", tmp_path / "include")
    shutil.copy(SAMPLES / "seed.surf.hlsl", tmp_path / "seed.surf.hlsl")
    shutil.copy(SAMPLES / "normal_mapped.surf.hlsl", tmp_path / "bumpy.surf.hlsl")
    for path in tmp_path.rglob("*.hlsl*"):
        _age(path)
    return tmp_path


def _age(path: Path, seconds: float = 60) -> None:
    stamp = time.time() - seconds
    os.utime(path, (stamp, stamp))


def _build(*args: str, out: str = "out") -> int:
    return main(["build", *args, "-o", out, "-q", "--no-validate"])


def _outputs(folder: Path) -> dict[str, bytes]:
    """Everything a build wrote under OUT, but its cache and lock."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and ".shadergen-cache" not in p.parts and not p.name.endswith(".lock")}


def _mtimes(folder: Path) -> dict[str, int]:
    return {str(p.relative_to(folder)): p.stat().st_mtime_ns for p in folder.rglob("*")
            if p.is_file() and ".shadergen-cache" not in p.parts}


def _cold(work: Path, *surfaces: str) -> dict[str, bytes]:
    """What a build from nothing writes."""
    assert main(["build", *surfaces, "-o", "cold", "-q", "--no-validate", "--no-cache"]) == 0
    out = _outputs(work / "cold")
    shutil.rmtree(work / "cold")
    return out


class _Counter:
    """Counts calls of a module function, still calling it."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> None:
        self.calls = 0
        original = getattr(module, name)

        def counted(*args, **kwargs):
            self.calls += 1
            return original(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)


def test_a_no_op_reads_no_file_and_encodes_nothing(work, monkeypatch):
    """Stat data answers for every input and output: no source file or cache entry is
    read, no reflection decoded or encoded, nothing written (mtimes included)."""
    assert _build(*SURFACES) == 0
    assert _build(*SURFACES) == 0  # the outputs of the first build are now indexed too
    before = _mtimes(work / "out")
    reads = _Counter(monkeypatch, hashing, "file_hash")
    loads = _Counter(monkeypatch, cache_module.Cache, "load")
    renders = _Counter(monkeypatch, place_module, "_reflection")
    writes = _Counter(monkeypatch, place_module, "write_atomically")
    assert _build(*SURFACES) == 0
    assert (reads.calls, loads.calls, renders.calls, writes.calls) == (0, 0, 0, 0)
    assert _mtimes(work / "out") == before


def test_stat_data_alone_never_decides(work, monkeypatch, capsys):
    """A touch (new mtime, same bytes) rebuilds nothing; an edit that keeps the size and
    restores the mtime is still seen (ctime changed) and rebuilt."""
    assert _build(*SURFACES) == 0
    seed = work / "seed.surf.hlsl"
    seed.touch()
    _age(seed, 30)
    assert main(["build", *SURFACES, "-o", "out", "--no-validate"]) == 0
    assert " 0 built," in capsys.readouterr().err
    stat = seed.stat()
    text = seed.read_text()
    seed.write_text(text.replace("glossiness;\n    return", "glossinesz;\n    return", 1)
                    .replace("float glossiness :", "float glossinesz :", 1))
    assert seed.stat().st_size == stat.st_size
    os.utime(seed, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert main(["build", *SURFACES, "-o", "out", "--no-validate"]) == 0
    assert " 12 built, 12 from cache" in capsys.readouterr().err
    assert b"glossinesz" in (work / "out" / "seed" / "gbuffer.static.ps.hlsl").read_bytes()


def test_incremental_output_is_byte_identical_to_a_cold_build(work):
    assert _build(*SURFACES) == 0
    include = work / "include" / "surface_common.hlsli"
    include.write_text(include.read_text() + "\n// edited\n")
    assert _build(*SURFACES) == 0
    (work / "out" / "seed" / "gbuffer.static.json").unlink()   # a damaged output comes back
    (work / "out" / "bumpy" / "depth.static.vs.hlsl").write_text("damaged\n")
    assert _build(*SURFACES) == 0
    assert _outputs(work / "out") == _cold(work, *SURFACES)


def test_sharing_across_surfaces_follows_the_owner(work):
    """`twin` is `seed` under another name: its reflection names seed's shaders.  Without
    seed, twin owns them, from cache entries it had never needed to place."""
    shutil.copy(work / "seed.surf.hlsl", work / "twin.surf.hlsl")
    assert _build("seed.surf.hlsl", "twin.surf.hlsl") == 0
    assert b'"seed/gbuffer.static.ps.hlsl"' in (work / "out" / "twin" / "gbuffer.static.json"
                                                ).read_bytes()
    assert not (work / "out" / "twin" / "gbuffer.static.ps.hlsl").exists()
    assert _build("twin.surf.hlsl") == 0
    assert _outputs(work / "out") == _cold(work, "twin.surf.hlsl")


# ------------------------------------------------------------------------ the lock

def _spawn(work: Path, *args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "shadergen", "build", *args, "-o", "out",
                             "-q"], cwd=work, env={**os.environ, "PYTHONPATH": str(ROOT)},
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _hold(path: Path) -> int:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle = os.open(path, os.O_RDWR | os.O_CREAT)
    fcntl.lockf(handle, fcntl.LOCK_EX)
    return handle


def _held_by_another(path: Path) -> bool:
    if not path.exists():
        return False
    handle = os.open(path, os.O_RDWR)
    try:
        fcntl.lockf(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as error:
        assert error.errno in (errno.EACCES, errno.EAGAIN)
        return True
    finally:
        os.close(handle)  # (releases it again when it was free)
    return False


def test_a_second_build_waits_or_with_no_wait_fails(work):
    lock = lock_path(work / "out" / "shadergen-manifest.json")
    handle = _hold(lock)
    try:
        refused = _spawn(work, *SURFACES, "--no-validate", "--no-wait")
        _, err = refused.communicate(timeout=60)
        assert refused.returncode == 3 and "another shadergen build is writing" in err
        assert "Traceback" not in err and not (work / "out" / "seed").exists()
        waiting = _spawn(work, *SURFACES, "--no-validate")
        line = waiting.stderr.readline()
        assert "waiting for another build" in line
        time.sleep(0.3)
        assert waiting.poll() is None and not (work / "out" / "seed").exists()
    finally:
        os.close(handle)
    assert waiting.wait(timeout=120) == 0


def test_two_racing_builds_leave_what_one_build_leaves(work):
    """Two builds with different options (a define shows in every shader's header) race
    for OUT: it ends up exactly as a cold build with the options of one of them."""
    first = _spawn(work, *SURFACES, "--no-validate")
    second = _spawn(work, *SURFACES, "--no-validate", "-D", "RACE=1")
    assert first.wait(timeout=180) == 0, first.stderr.read()
    assert second.wait(timeout=180) == 0, second.stderr.read()
    assert not list((work / "out").rglob("*.tmp"))
    built = _outputs(work / "out")
    plain, defined = _cold(work, *SURFACES), _cold(work, *SURFACES, "-D", "RACE=1")
    assert plain != defined
    assert built in (plain, defined)


def test_a_killed_build_does_not_block_the_next(work):
    for sample in ("glass", "helpers_loops", "two_layer_blend", "emissive"):
        shutil.copy(SAMPLES / f"{sample}.surf.hlsl", work)
    surfaces = sorted(p.name for p in work.glob("*.surf.hlsl"))
    victim = _spawn(work, *surfaces, "-j", "2", "--no-validate")
    lock = lock_path(work / "out" / "shadergen-manifest.json")
    deadline = time.monotonic() + 60
    while not _held_by_another(lock) and time.monotonic() < deadline:
        time.sleep(0.02)
    time.sleep(0.5)
    victim.send_signal(signal.SIGKILL)
    victim.wait(timeout=30)
    started = time.monotonic()
    assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate", "--no-wait"]) == 0
    assert time.monotonic() - started < 120
    assert _outputs(work / "out") == _cold(work, *surfaces)


def test_a_manifest_half_written_by_a_killed_build_is_removed_by_the_next(work):
    """SIGKILL while the manifest is written leaves `util/atomic`'s temporary file; the
    next build, holding the lock, removes it (found by the kill test above)."""
    surfaces = sorted(p.name for p in work.glob("*.surf.hlsl"))
    assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate"]) == 0
    stale = work / "out" / ".shadergen-manifest.json.k1lled00.tmp"
    stale.write_text('{\n  "format": "shadergen-manif')
    assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate"]) == 0
    assert not stale.exists()
    assert _outputs(work / "out") == _cold(work, *surfaces)


def test_a_shader_half_written_by_a_killed_build_is_removed_by_the_next(work):
    """SIGKILL while a shader is written leaves its temporary file and not the shader (the
    kill test above, now and then); the next build, writing that shader, removes it."""
    surfaces = sorted(p.name for p in work.glob("*.surf.hlsl"))
    assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate"]) == 0
    shader = work / "out" / next(name for name in _outputs(work / "out") if name.endswith(".hlsl"))
    stale = shader.with_name(f".{shader.name}.k1lled00.tmp")
    stale.write_text("// Generated by shadergen from")
    shader.unlink()
    assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate"]) == 0
    assert not stale.exists()
    assert _outputs(work / "out") == _cold(work, *surfaces)


# ------------------------------------------------------------------------ parts and merge

def _part(surface: str, *args: str) -> int:
    name = surface.split(".")[0]
    return main(["build", surface, "-o", "out", "-q", "--no-validate", "--pass", "gbuffer",
                 "--manifest", f"out/parts/{name}.json", *args])


def test_merged_parts_list_every_part_and_drop_a_removed_one(work, capsys):
    assert _part("seed.surf.hlsl") == 0 and _part("bumpy.surf.hlsl") == 0
    assert main(["merge", "out/parts/seed.json", "out/parts/bumpy.json",
                 "-o", "out/shadergen-manifest.json"]) == 0
    assert "merged 2 parts" in capsys.readouterr().err
    merged = json.loads((work / "out" / "shadergen-manifest.json").read_text())
    assert [v["surface"] for v in merged["variants"]] == ["bumpy"] * 3 + ["seed"] * 3
    assert all((work / "out" / name).is_file() for name in merged["files"])
    assert main(["merge", "out/parts/seed.json", "out/parts/bumpy.json",
                 "-o", "out/shadergen-manifest.json"]) == 0
    assert "(unchanged)" in capsys.readouterr().err
    assert main(["merge", "out/parts/seed.json", "-o", "out/shadergen-manifest.json",
                 "-q"]) == 0
    assert not (work / "out" / "bumpy" / "gbuffer.static.ps.hlsl").exists()
    assert (work / "out" / "seed" / "gbuffer.static.ps.hlsl").is_file()


def test_merge_refuses_conflicting_or_foreign_parts(work, capsys):
    assert _part("seed.surf.hlsl") == 0
    shutil.copy(work / "out" / "parts" / "seed.json", work / "out" / "parts" / "copy.json")
    assert main(["merge", "out/parts/seed.json", "out/parts/copy.json",
                 "-o", "out/shadergen-manifest.json"]) == 1
    err = capsys.readouterr().err
    assert "variant seed/gbuffer/static is also in out/parts/seed.json" in err
    assert main(["merge", "out/parts/seed.json", "-o", "elsewhere/m.json"]) == 1
    assert "build each part with -o elsewhere" in capsys.readouterr().err
    (work / "out" / "parts" / "bad.json").write_text("{}")
    assert main(["merge", "out/parts/bad.json", "out/parts/none.json",
                 "-o", "out/shadergen-manifest.json"]) == 1
    err = capsys.readouterr().err
    assert "not a shadergen-manifest/1 manifest" in err and "cannot read part manifest" in err
    assert "Traceback" not in err and not (work / "out" / "shadergen-manifest.json").exists()


# ------------------------------------------------------------------------ per-surface state

def _manifest(work: Path) -> str:
    return (work / "out" / "shadergen-manifest.json").read_text()


def test_one_touched_surface_is_the_only_one_encoded(work, monkeypatch):
    """The manifest is patched: the untouched surface's entries are copied from the last
    manifest, the touched one's encoded; the bytes are those of one json.dumps."""
    from shadergen.build import manifest as manifest_module

    shutil.copy(work / "seed.surf.hlsl", work / "third.surf.hlsl")
    _age(work / "third.surf.hlsl")
    surfaces = (*SURFACES, "third.surf.hlsl")
    assert _build(*surfaces) == 0
    encoded = _Counter(monkeypatch, manifest_module, "entry_block")
    third = work / "third.surf.hlsl"
    third.write_text(third.read_text() + "\n// touched\n")
    assert _build(*surfaces) == 0
    assert encoded.calls == 1
    text = _manifest(work)
    assert text == json.dumps(json.loads(text), indent=2) + "\n"
    assert _outputs(work / "out") == _cold(work, *surfaces)


def test_a_dropped_surface_goes_with_or_without_the_state(work):
    """Outputs of a surface no longer built are removed, from its part of the state or,
    with the state gone, from the last manifest."""
    assert _build(*SURFACES) == 0
    assert _build("seed.surf.hlsl") == 0
    assert _outputs(work / "out") == _cold(work, "seed.surf.hlsl")
    assert _build(*SURFACES) == 0
    shutil.rmtree(work / "out" / ".shadergen-cache" / "state")
    assert _build("bumpy.surf.hlsl") == 0
    assert _outputs(work / "out") == _cold(work, "bumpy.surf.hlsl")


def test_names_that_sort_before_a_slash_keep_the_file_list_sorted(work):
    """`seed-b` sorts before `seed/`: surfaces are ordered as their folders are."""
    shutil.copy(work / "bumpy.surf.hlsl", work / "seed-b.surf.hlsl")
    assert _build("seed.surf.hlsl", "seed-b.surf.hlsl") == 0
    manifest = json.loads(_manifest(work))
    assert manifest["files"] == sorted(manifest["files"])
    assert [v["surface"] for v in manifest["variants"]][0] == "seed-b"


def test_a_build_with_no_variant_writes_an_empty_manifest(work):
    """A transparent surface has no gbuffer variant: the manifest lists nothing (and is
    still what json.dumps writes); building the opaque one afterwards fills it."""
    shutil.copy(SAMPLES / "glass.surf.hlsl", work)
    for surfaces in (["glass.surf.hlsl"], ["glass.surf.hlsl", "seed.surf.hlsl"]):
        assert main(["build", *surfaces, "-o", "out", "-q", "--no-validate",
                     "--pass", "gbuffer", "--mesh", "static"]) == 0
        text = _manifest(work)
        assert text == json.dumps(json.loads(text), indent=2) + "\n"
    assert json.loads(text)["variants"] and _outputs(work / "out") == _cold(
        work, "glass.surf.hlsl", "seed.surf.hlsl", "--pass", "gbuffer", "--mesh", "static")
    assert main(["build", "glass.surf.hlsl", "-o", "out", "-q", "--no-validate",
                 "--pass", "gbuffer", "--mesh", "static"]) == 0
    assert json.loads(_manifest(work)) == {**json.loads(text), "variants": [], "files": []}


def test_merge_copies_entries_as_text_or_encodes_a_part_written_otherwise(work):
    """Entries come over from the parts as text; a part re-encoded by hand (another
    indent) is parsed and encoded instead: both merges give the same bytes."""
    assert _part("seed.surf.hlsl") == 0 and _part("bumpy.surf.hlsl") == 0
    parts = ["out/parts/seed.json", "out/parts/bumpy.json"]
    assert main(["merge", *parts, "-o", "out/shadergen-manifest.json", "-q"]) == 0
    merged = _manifest(work)
    assert merged == json.dumps(json.loads(merged), indent=2) + "\n"
    seed = work / "out" / "parts" / "seed.json"
    seed.write_text(json.dumps(json.loads(seed.read_text()), indent=1))
    (work / "out" / "shadergen-manifest.json").unlink()
    assert main(["merge", *parts, "-o", "out/shadergen-manifest.json", "-q"]) == 0
    assert _manifest(work) == merged


# ------------------------------------------------------------------------ stamps

def _state(work: Path):
    from shadergen.build.state import BuildState

    return BuildState.load(work / "out" / ".shadergen-cache",
                           work / "out" / "shadergen-manifest.json")


def test_an_unchanged_surface_is_decided_by_its_stamp(work, monkeypatch):
    """Every surface has a stamp after a build from aged inputs; the next build loads no
    part, hashes nothing and lists no cache entry."""
    from shadergen.build.state import BuildState

    assert _build(*SURFACES) == 0
    assert sorted(_state(work).stamps) == ["bumpy", "seed"]
    parts = _Counter(monkeypatch, BuildState, "part")
    hashed = _Counter(monkeypatch, hashing, "file_hash")
    listed = _Counter(monkeypatch, cache_module.Cache, "has")
    before = _mtimes(work / "out")
    assert _build(*SURFACES) == 0
    assert (parts.calls, hashed.calls, listed.calls) == (0, 0, 0)
    assert _mtimes(work / "out") == before


def test_a_surface_whose_stat_data_differs_loads_its_part_once(work, monkeypatch, capsys):
    """A rewrite with the same bytes and the same mtime still changes the ctime: the
    surface goes through its part (once: the lookup's part is the one placed), its content
    hash says nothing changed, and the build after it is decided by the new stamp."""
    from shadergen.build.state import BuildState

    assert _build(*SURFACES) == 0
    seed = work / "seed.surf.hlsl"
    stat = seed.stat()
    seed.write_bytes(seed.read_bytes())
    os.utime(seed, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert seed.stat().st_mtime_ns == stat.st_mtime_ns
    parts = _Counter(monkeypatch, BuildState, "part")
    assert main(["build", *SURFACES, "-o", "out", "--no-validate"]) == 0
    assert " 0 built," in capsys.readouterr().err
    assert parts.calls == 1
    assert _build(*SURFACES) == 0
    assert parts.calls == 1


def test_a_racy_input_is_hashed_by_every_build_and_never_stamped(work, monkeypatch):
    """An input modified within RACY_NS of a build could change again without its stat
    data changing: its surface gets no stamp and each build hashes the file."""
    assert hashing.RACY_NS >= 1_000_000_000
    seed = work / "seed.surf.hlsl"
    seed.write_text(seed.read_text() + "\n// just now\n")
    assert _build(*SURFACES) == 0
    assert sorted(_state(work).stamps) == ["bumpy"]
    hashed: list[str] = []
    original = hashing.file_hash
    monkeypatch.setattr(hashing, "file_hash", lambda p: hashed.append(str(p)) or original(p))
    assert _build(*SURFACES) == 0
    assert str(seed) in hashed
    assert sorted(_state(work).stamps) == ["bumpy"]


def test_outputs_damaged_under_a_stamp_come_back(work):
    """A deleted output, and one overwritten with as many bytes and its old mtime, differ
    from the stamp (existence, ctime and inode): both are rewritten."""
    assert _build(*SURFACES) == 0
    (work / "out" / "seed" / "gbuffer.static.json").unlink()
    damaged = work / "out" / "bumpy" / "depth.static.vs.hlsl"
    stat = damaged.stat()
    damaged.write_bytes(b"x" * stat.st_size)
    os.utime(damaged, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert _build(*SURFACES) == 0
    assert _outputs(work / "out") == _cold(work, *SURFACES)


def test_sharing_that_moves_onto_or_off_a_stamped_surface(work):
    """`alpha` sorts before `seed`.  When alpha becomes a copy of seed it owns the shared
    programs, so the stamped seed is placed again (its reflection names alpha's files,
    its own shaders go); when alpha changes back, seed owns them again."""
    alpha = work / "alpha.surf.hlsl"
    shutil.copy(work / "bumpy.surf.hlsl", alpha)
    _age(alpha)
    surfaces = ("alpha.surf.hlsl", "seed.surf.hlsl")
    assert _build(*surfaces) == 0
    for source in ("seed.surf.hlsl", "bumpy.surf.hlsl"):
        shutil.copy(work / source, alpha)
        _age(alpha, 30)
        assert _build(*surfaces) == 0
        assert _outputs(work / "out") == _cold(work, *surfaces)
    assert _build(*surfaces) == 0
    assert _outputs(work / "out") == _cold(work, *surfaces)


def test_a_surface_added_before_the_others_leaves_their_blocks_copied(work, monkeypatch):
    """Adding a surface that sorts first moves every other surface's manifest blocks:
    they are copied from the last manifest wherever they were, only the new one is
    encoded, and the others are not placed again."""
    from shadergen.build import manifest as manifest_module

    assert _build(*SURFACES) == 0
    distinct = (work / "seed.surf.hlsl").read_text().replace(  # shares no program with seed
        "output.position = mul(", "output.position = 2 * mul(").replace(
        "output.glossiness = glossiness;", "output.glossiness = 2 * glossiness;").replace(
        "output.diffuse = ", "output.diffuse = 2 * ")
    (work / "aaa.surf.hlsl").write_text(distinct)
    _age(work / "aaa.surf.hlsl")
    encoded = _Counter(monkeypatch, manifest_module, "entry_block")
    placed = _Counter(monkeypatch, place_module, "_placement")
    assert _build("aaa.surf.hlsl", *SURFACES) == 0
    assert encoded.calls == 1
    variants = [v["surface"] for v in json.loads(_manifest(work))["variants"]]
    assert placed.calls == variants.count("aaa") > 0
    assert _outputs(work / "out") == _cold(work, "aaa.surf.hlsl", *SURFACES)


def test_a_cache_entry_gone_under_a_stamp_is_rebuilt_by_the_next_build(work, capsys):
    """Deleting the cache entries of a stamped surface goes unseen while its outputs are
    intact; when sharing then moves onto it (its twin is dropped) the build says so, and
    the next one, without its stamp, rebuilds it."""
    shutil.copy(work / "seed.surf.hlsl", work / "twin.surf.hlsl")
    _age(work / "twin.surf.hlsl")
    assert _build("seed.surf.hlsl", "twin.surf.hlsl") == 0
    for variant in json.loads(_manifest(work))["variants"]:
        if variant["surface"] == "twin":
            shutil.rmtree(work / "out" / ".shadergen-cache" / "entries" / variant["key"])
    assert _build("seed.surf.hlsl", "twin.surf.hlsl") == 0
    assert _build("twin.surf.hlsl") == 1
    assert "run the build again" in capsys.readouterr().err
    assert _build("twin.surf.hlsl") == 0
    assert _outputs(work / "out") == _cold(work, "twin.surf.hlsl")
