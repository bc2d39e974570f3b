"""shadergen's Jinja environment: each template's globals a plain dict of its own, templates
never reloaded kept in a dict of their own, reloaded ones checked on disk."""

from __future__ import annotations

import os

import jinja2
import pytest

from shadergen.codegen import emit

_TEMPLATES = {"a.j2": "{{ range(2)|list }} {{ x }}", "b.j2": "{{ x }}",
              "c.j2": "{{ range }}"}


def _environment(auto_reload: bool = False) -> jinja2.Environment:
    return emit._Environment(loader=jinja2.DictLoader(_TEMPLATES), auto_reload=auto_reload,
                             **emit._OPTIONS)


@pytest.mark.parametrize("auto_reload", [False, True])
def test_a_template_sees_the_environment_globals_under_its_own(auto_reload):
    env = _environment(auto_reload)
    assert env.get_template("a.j2", globals={"x": 1}).render() == "[0, 1] 1"
    assert env.get_template("c.j2", globals={"range": "own"}).render() == "own"
    assert env.get_template("a.j2").render(x=2) == "[0, 1] 2"  # the context over both


@pytest.mark.parametrize("auto_reload", [False, True])
def test_a_template_globals_stay_its_own(auto_reload):
    env = _environment(auto_reload)
    env.get_template("a.j2", globals={"x": 1})
    assert "x" not in env.globals
    with pytest.raises(jinja2.UndefinedError):
        env.get_template("b.j2").render()
    env.get_template("a.j2", globals={"x": 3})  # a loaded template's globals updated
    assert env.get_template("a.j2").render() == "[0, 1] 3"


def test_a_template_never_reloaded_is_loaded_once(monkeypatch):
    env = _environment()
    loads: list[str] = []
    original = jinja2.DictLoader.load

    def counting(self, environment, name, globals=None):
        loads.append(name)
        return original(self, environment, name, globals)

    monkeypatch.setattr(jinja2.DictLoader, "load", counting)
    first = env.get_template("a.j2")
    assert env.get_template("a.j2") is first and env.get_template(first) is first
    assert env.get_template("a.j2", "b.j2") is first  # Jinja joins no paths by default
    assert loads == ["a.j2"]
    with pytest.raises(jinja2.TemplateNotFound):  # a missing one is not kept either
        env.get_template("missing.j2")
    with pytest.raises(jinja2.TemplateNotFound):
        env.get_template("missing.j2")


def test_a_reloaded_template_is_read_again_when_changed(tmp_path):
    (tmp_path / "t.j2").write_text("one")
    env = emit._Environment(loader=jinja2.FileSystemLoader(str(tmp_path)), auto_reload=True,
                            **emit._OPTIONS)
    assert env.get_template("t.j2").render() == "one"
    (tmp_path / "t.j2").write_text("two")
    os.utime(tmp_path / "t.j2", ns=(1, 1))
    assert env.get_template("t.j2").render() == "two"
