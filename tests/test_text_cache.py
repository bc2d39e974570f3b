"""The front end's per-text caches are bounded by the characters of the texts they keep.

A build of thousands of surfaces or a long `translate --batch` reads many files; the caches
of a file's lines, reach scan, comments and read text must not grow with each of them (a
count bound let 500 files of 130 kB hold ~0.8 GB).
"""

from __future__ import annotations

from shadergen.frontend import preprocessor
from shadergen.frontend.parse import load_source
from shadergen.util.text_cache import MISSING, TextCache, clear_all


def test_least_recently_used_texts_go_first_and_the_budget_holds():
    cache: TextCache[int | None] = TextCache(10)
    cache.put("aaaa", 1, 4)
    cache.put("bbbb", None, 4)  # None is a value like any other
    assert cache.get("aaaa") == 1  # now the most recently used
    cache.put("cccc", 3, 4)  # over 10: the least recently used (bbbb) goes
    assert cache.get("bbbb") is MISSING and cache.get("aaaa") == 1 and cache.get("cccc") == 3
    cache.put("d" * 11, 4, 11)  # larger than the whole budget: not kept, nothing dropped
    assert cache.get("d" * 11) is MISSING and len(cache) == 2
    cache.put("aaaa", 5, 4)  # replaced, not counted twice
    assert cache.get("aaaa") == 5 and cache._size == 8


def test_preprocessing_many_distinct_files_keeps_the_cache_within_its_budget():
    cache = preprocessor._LINES
    for number in range(300):
        text = f"// file {number}\n" + f"float v{number} = 1.0;\n" * 2000
        preprocessor.preprocess(load_source(text), [], {})
    assert cache._size <= cache.budget and len(cache) < 300
    assert cache.get(text) is not MISSING  # the last one is kept


def test_clear_all_empties_every_cache_the_front_end_keeps():
    text = "float v = 1.0;\n" * 10
    preprocessor.preprocess(load_source(text), [], {})
    mine: TextCache[int] = TextCache(100)
    mine.put("key", 1, 3)
    assert preprocessor._LINES.get(text) is not MISSING
    clear_all()
    assert preprocessor._LINES.get(text) is MISSING and mine.get("key") is MISSING
    assert len(mine) == 0 and mine._size == 0
