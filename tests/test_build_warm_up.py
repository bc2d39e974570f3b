"""A -j build parses the engine include once, before forking, for every worker to inherit."""

from __future__ import annotations

from types import SimpleNamespace

from shadergen.build import driver
from shadergen.frontend import parser
from shadergen.semantics.surface import engine_include


def test_warm_up_leaves_the_engine_include_and_parser_loaded():
    driver._warm_up(SimpleNamespace(template_dirs=[]))
    assert parser._fast_lexer_for.cache_info().currsize == 1
    before = engine_include.cache_info()
    engine_include(())  # what a worker's check asks for: found, not parsed again
    after = engine_include.cache_info()
    assert (after.hits, after.misses) == (before.hits + 1, before.misses)
