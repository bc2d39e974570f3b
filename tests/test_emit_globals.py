"""Template globals in shadergen's Jinja environment: each template's own plain dict."""

from __future__ import annotations

import jinja2
import pytest

from shadergen.codegen import emit

_TEMPLATES = {"a.j2": "{{ range(2)|list }} {{ x }}", "b.j2": "{{ x }}",
              "c.j2": "{{ range }}"}


def _environment() -> jinja2.Environment:
    return emit._Environment(loader=jinja2.DictLoader(_TEMPLATES), **emit._OPTIONS)


def test_a_template_sees_the_environment_globals_under_its_own():
    env = _environment()
    assert env.get_template("a.j2", globals={"x": 1}).render() == "[0, 1] 1"
    assert env.get_template("c.j2", globals={"range": "own"}).render() == "own"
    assert env.get_template("a.j2").render(x=2) == "[0, 1] 2"  # the context over both


def test_a_template_globals_stay_its_own():
    env = _environment()
    env.get_template("a.j2", globals={"x": 1})
    assert "x" not in env.globals
    with pytest.raises(jinja2.UndefinedError):
        env.get_template("b.j2").render()
    env.get_template("a.j2", globals={"x": 3})  # a loaded template's globals updated
    assert env.get_template("a.j2").render() == "[0, 1] 3"
