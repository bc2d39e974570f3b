"""The compiled-template cache: used when valid, passed over when stale, damaged or unwritable."""

from __future__ import annotations

import jinja2
import pytest

from shadergen.codegen import emit
from shadergen.util import atomic

_TEMPLATE = "translate/ps.glsl.j2"
_CONTEXT_PROBE = "{% for x in items %}[{{ x.name }}]{% endfor %}"


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    """A private cache folder, and environments made afresh (as in a new process)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("SHADERGEN_NO_CACHE", raising=False)
    emit.environment.cache_clear()
    yield tmp_path
    emit.environment.cache_clear()


def _compiles(monkeypatch) -> list[str]:
    """The names of the templates Jinja compiles from here on."""
    compiled: list[str] = []
    original = jinja2.Environment.compile

    def counting(self, source, name=None, filename=None, raw=False, defer_init=False):
        compiled.append(name)
        return original(self, source, name, filename, raw, defer_init)

    monkeypatch.setattr(jinja2.Environment, "compile", counting)
    return compiled


def _entries(home):
    return sorted(home.glob("shadergen/templates-*/*.jinja"))


def _translated(tmp_path) -> str:
    """A translation's GLSL, its template taken from the environment of the moment."""
    from shadergen.build.translate import translate

    path = tmp_path / "probe.hlsl"
    path.write_text("float4 main(float4 c : COLOR0) : SV_Target { return c * 2; }\n")
    return translate(path, "ps", "main", validate=False).text


def test_a_new_process_reads_the_compiled_template_instead_of_compiling(cache_home, monkeypatch,
                                                                         tmp_path):
    compiled = _compiles(monkeypatch)
    first = _translated(tmp_path)
    assert _TEMPLATE in compiled and len(_entries(cache_home)) == len(compiled)  # and its base
    emit.environment.cache_clear()
    del compiled[:]
    assert _translated(tmp_path) == first
    assert compiled == []  # read from the cache, not compiled a second time
    monkeypatch.setenv("SHADERGEN_NO_CACHE", "1")
    emit.environment.cache_clear()
    assert _translated(tmp_path) == first


_MAGIC = len(jinja2.bccache.bc_magic)


@pytest.mark.parametrize("keep", [0, 3, _MAGIC + 2, _MAGIC + 60, -10])  # bytes kept of the entry
def test_a_damaged_entry_is_compiled_again_and_rewritten(cache_home, monkeypatch, keep):
    emit.environment().get_template(_TEMPLATE)
    (entry,) = _entries(cache_home)  # the template alone: its base is read when it renders
    good = entry.read_bytes()
    entry.write_bytes(good[:keep])
    emit.environment.cache_clear()
    compiled = _compiles(monkeypatch)
    emit.environment().get_template(_TEMPLATE)
    assert compiled == [_TEMPLATE]
    assert entry.read_bytes() == good


def test_a_changed_template_is_compiled_again(tmp_path):
    """Jinja's checksum of the source, through this cache: a stale entry is never used."""
    templates = tmp_path / "t"
    templates.mkdir()
    (templates / "a.j2").write_text(_CONTEXT_PROBE)
    cache = emit._BytecodeCache(tmp_path / "c")
    (tmp_path / "c").mkdir()

    def rendered():
        env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)),
                                 bytecode_cache=cache)
        return env.get_template("a.j2").render(items=[{"name": "x"}])

    assert rendered() == "[x]"
    (templates / "a.j2").write_text(_CONTEXT_PROBE.replace("[", "<"))
    assert rendered() == "<x]"


def test_an_unwritable_cache_never_fails_a_render(cache_home, monkeypatch, tmp_path):
    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic, "write_atomically", full)
    monkeypatch.setattr(emit, "write_atomically", full)
    assert _translated(tmp_path).startswith("#version 450") and not _entries(cache_home)


def test_an_unusable_cache_folder_means_no_cache(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "file"))  # cannot hold a folder
    emit.environment.cache_clear()
    try:
        assert emit.environment().bytecode_cache is None
    finally:
        emit.environment.cache_clear()


def test_the_switch_turns_the_cache_off(cache_home, monkeypatch):
    monkeypatch.setenv("SHADERGEN_NO_CACHE", "1")
    emit.environment().get_template(_TEMPLATE)
    assert emit.environment().bytecode_cache is None and not _entries(cache_home)


def test_a_users_template_folder_is_not_cached(cache_home, tmp_path):
    assert emit.environment((tmp_path,)).bytecode_cache is None


def test_the_folder_is_named_by_jinjas_version_the_options_and_the_filters(monkeypatch):
    def name(filters=()):
        return str(emit._bytecode_folder(filters))

    def plain(value):
        return value

    def other(value):
        return value

    before = name()
    monkeypatch.setattr(jinja2, "__version__", "0.0-other")
    assert name() != before
    monkeypatch.undo()
    monkeypatch.setitem(emit._OPTIONS, "trim_blocks", False)
    assert name() != before
    monkeypatch.undo()
    assert name((("f", plain),)) != before  # compiled with the filter known, not looked up
    assert name((("f", jinja2.pass_context(lambda context, value: value)),)) != \
        name((("f", plain),))  # called with the context
    assert name((("f", other),)) == name((("f", plain),))  # the same code calls either
