"""The collector pause (util/collector.py): off inside, restored after, around a
translation."""

from __future__ import annotations

import gc

import pytest

import shadergen.build.translate as build_translate
from shadergen.util.collector import collector_paused, promote_survivors


def test_the_collector_is_off_inside_and_back_after() -> None:
    assert gc.isenabled()
    with collector_paused():
        assert not gc.isenabled()
        with collector_paused():
            assert not gc.isenabled()
        assert not gc.isenabled()  # the inner pause does not end the outer one
    assert gc.isenabled()


def test_a_caller_that_paused_it_keeps_it_paused() -> None:
    gc.disable()
    try:
        with collector_paused():
            pass
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_it_is_back_after_an_exception() -> None:
    with pytest.raises(ValueError), collector_paused():
        raise ValueError
    assert gc.isenabled()


def test_a_translation_runs_with_it_paused(tmp_path, monkeypatch) -> None:
    source = tmp_path / "a.hlsl"
    source.write_text("float4 main(float4 p : POSITION) : SV_Position { return p; }\n")
    states: list[bool] = []
    program = build_translate.translate_program

    def watched(*args: object) -> object:
        states.append(gc.isenabled())
        return program(*args)

    monkeypatch.setattr(build_translate, "translate_program", watched)
    assert build_translate.translate(source, "vs", "main", validate=False).text
    assert states == [False]
    assert gc.isenabled()


def test_survivors_are_promoted_to_the_oldest_generation() -> None:
    with collector_paused():  # no collection moves it meanwhile
        built = [[n] for n in range(10)]  # tracked containers, young
        assert any(item is built for item in gc.get_objects(generation=0))
        promote_survivors()
        assert not any(item is built for item in gc.get_objects(generation=0))
        assert any(item is built for item in gc.get_objects(generation=2))
