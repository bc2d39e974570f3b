"""GL programs from a variant's stage sources, keyed by the stage table's names.

A program is vertex + optional hull, domain and geometry + optional pixel (no pixel
shader: depth only).  Each stage goes to moderngl's keyword from its `harness` slot in
codegen/stages.py, so a stage added there is a stage the core can build.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Mapping
from typing import Any

from shadergen.codegen.stages import BY_NAME, DRAW_STAGES, stage_of_file
from shadergen.render.core.context import HarnessError

Sources = Mapping[str, "str | None"]   # stage name ("vertex", ...) -> GLSL; None: absent

_PROGRAMS = threading.local()
CACHED_PROGRAMS = 64   # per thread; the least recently drawn one is released beyond that


def variant_sources(files: Mapping[str, str], stem: str, language: str = "glsl"
                    ) -> dict[str, str]:
    """The stage sources of one variant's files (`<stem>.<suffix>.<language>`)."""
    sources = {}
    for name, text in files.items():
        found = stage_of_file(name)
        if found is not None and name == f"{stem}.{found.suffix}.{language}":
            sources[found.name] = text
    return sources


def present(sources: Sources) -> dict[str, str]:
    """The stages that are there, checked against the stage table."""
    stages = {name: text for name, text in sources.items() if text is not None}
    for name in stages:
        if name not in BY_NAME or BY_NAME[name].harness is None:
            raise HarnessError(f"'{name}' is not a draw stage; draw stages: "
                               f"{', '.join(s.name for s in DRAW_STAGES)}")
    if "vertex" not in stages:
        raise HarnessError("a program needs a vertex shader")
    if "hull" in stages and "domain" not in stages:
        raise HarnessError("a hull shader needs a domain shader")
    return stages


def tessellated(sources: Sources) -> bool:
    """Whether the program draws patches (it has a domain stage)."""
    return sources.get("domain") is not None


def program(ctx: Any, sources: Sources) -> Any:
    """The linked program, cached per thread: a renderer draws the same variants often."""
    import moderngl

    stages = present(sources)
    cache: OrderedDict | None = getattr(_PROGRAMS, "cache", None)
    if cache is None:
        cache = _PROGRAMS.cache = OrderedDict()
    key = tuple(sorted(stages.items()))
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    keywords = {BY_NAME[name].harness: text for name, text in stages.items()}
    try:
        built = ctx.program(**keywords)
    except moderngl.Error as error:
        raise HarnessError(f"the GL program does not build:\n{error}") from None
    cache[key] = built
    while len(cache) > CACHED_PROGRAMS:
        cache.popitem(last=False)[1].release()
    return built
