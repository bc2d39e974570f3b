"""Reading source files: a file read before is not read again while its stat data stays the
same, except one modified within RACY_NS of its read (its next edit could keep the stat
data); every edit is seen, also one in the same second that keeps the size and mtime."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from shadergen.frontend import preprocessor
from shadergen.util import source
from shadergen.util.hashing import RACY_NS
from shadergen.util.source import SourceFile


class _Reads:
    """Counts the bytes reads the source reader makes."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls = 0
        real = os.read

        def counted(fd: int, size: int) -> bytes:
            self.calls += 1
            return real(fd, size)
        monkeypatch.setattr(source.os, "read", counted)


def _settled(monkeypatch: pytest.MonkeyPatch) -> None:
    """Reads judged as if made long after every write of the test (its files settled)."""
    monkeypatch.setattr(source, "_now_ns", lambda: time.time_ns() + 10 * RACY_NS)


def _rewrite_keeping_size_and_mtime(path: Path, text: str) -> None:
    before = path.stat()
    time.sleep(0.02)  # past the clock's tick: the ctime of this write differs
    path.write_text(text)
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    after = path.stat()
    assert (after.st_size, after.st_mtime_ns, after.st_ino) == (
        before.st_size, before.st_mtime_ns, before.st_ino)


def test_a_file_just_written_is_read_again_each_time(tmp_path, monkeypatch) -> None:
    path = tmp_path / "a.hlsl"
    path.write_text("float a;\n")
    first = SourceFile.read(path)
    reads = _Reads(monkeypatch)
    assert SourceFile.read(path) is first  # the same bytes: the same object
    assert reads.calls == 1  # read, not trusted: written within RACY_NS
    path.write_text("float b;\n")  # same size, within the same second
    assert SourceFile.read(path).text == "float b;\n"


def test_a_settled_file_is_not_read_while_its_stat_data_stays(tmp_path, monkeypatch) -> None:
    _settled(monkeypatch)
    path = tmp_path / "a.hlsl"
    path.write_text("float a;\n")
    first = SourceFile.read(path)
    reads = _Reads(monkeypatch)
    assert SourceFile.read(path) is first and reads.calls == 0
    _rewrite_keeping_size_and_mtime(path, "float b;\n")  # only the ctime tells
    assert SourceFile.read(path).text == "float b;\n" and reads.calls == 1
    replacement = tmp_path / "b.hlsl"  # renamed over it: another inode
    replacement.write_text("float c;\n")
    os.utime(replacement, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns))
    os.replace(replacement, path)
    assert SourceFile.read(path).text == "float c;\n"
    path.unlink()
    with pytest.raises(FileNotFoundError):
        SourceFile.read(path)


def test_an_edited_include_is_seen_by_a_reused_preprocessing_run(tmp_path, monkeypatch):
    _settled(monkeypatch)
    (tmp_path / "common.h").write_text("#define VALUE 2\n")
    main = SourceFile(str(tmp_path / "main.hlsl"), '#include "common.h"\nfloat f = VALUE;\n')
    assert preprocessor.preprocess(main, [tmp_path], reuse=True).text.endswith("f = 2;\n")
    _rewrite_keeping_size_and_mtime(tmp_path / "common.h", "#define VALUE 3\n")
    assert preprocessor.preprocess(main, [tmp_path], reuse=True).text.endswith("f = 3;\n")


def test_reads_what_the_stat_data_does_not_size_and_names_the_path(tmp_path) -> None:
    proc = Path("/proc/self/status")  # st_size 0: read to its end all the same
    if proc.exists():
        assert "Name:" in SourceFile.read(proc).text
    with pytest.raises(IsADirectoryError, match="Is a directory: '.*'"):
        SourceFile.read(tmp_path)
    bom = tmp_path / "bom.hlsl"
    bom.write_bytes(b"\xef\xbb\xbffloat a;\xff\n")
    assert SourceFile.read(bom).text == "float a;\ufffd\n"


def test_real_paths_are_those_os_path_realpath_gives(tmp_path, monkeypatch) -> None:
    folder = tmp_path / "real" / "inc"
    folder.mkdir(parents=True)
    (folder / "a.h").write_text("")
    (tmp_path / "link").symlink_to(tmp_path / "real")
    (tmp_path / "a_link.h").symlink_to(folder / "a.h")
    monkeypatch.chdir(tmp_path)
    for path in [str(folder), str(tmp_path / "link" / "inc"), "link/inc/../inc", "link",
                 str(tmp_path / "a_link.h"), "a_link.h", ".", "missing/x", str(tmp_path)]:
        assert preprocessor._realpath(path) == os.path.realpath(path), path


def test_a_read_cut_short_reads_on_to_the_end(tmp_path, monkeypatch) -> None:
    # a read returns at most about 2 GB on Linux (and less from some file systems): a
    # short first read is not taken for the end of a file
    real = os.read
    monkeypatch.setattr(source.os, "read", lambda fd, size: real(fd, min(size, 7)))
    path = tmp_path / "long.hlsl"
    path.write_text("float a;\n" * 20)
    assert SourceFile.read(path).text == "float a;\n" * 20
