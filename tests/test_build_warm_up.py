"""A -j build parses the engine include once, before forking, for every worker to inherit."""

from __future__ import annotations

from types import SimpleNamespace

from shadergen.build import driver
from shadergen.frontend import parser
from shadergen.semantics.surface import engine_include


def test_warm_up_leaves_the_engine_include_and_parser_loaded():
    engine_include.cache_clear()
    driver._warm_up(SimpleNamespace(template_dirs=[]))
    assert engine_include.cache_info().currsize == 1
    assert parser._fast_lexer.cache_info().currsize == 1
    before = engine_include.cache_info().hits
    engine_include(())  # what a worker's check asks for: found, not parsed again
    assert engine_include.cache_info().hits == before + 1
