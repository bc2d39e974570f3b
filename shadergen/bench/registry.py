"""Every benchmark, in the order `shadergen bench` with no argument runs them.

A benchmark module defines `BENCHMARK = Benchmark(...)`; adding one is adding its
module name here, in the order issue 18 lists them.  Modules are imported only when
listed or run, so `--help` stays fast and a renderer's benchmark loads GL only when it
runs.
"""

from __future__ import annotations

import importlib

from shadergen.bench.base import Benchmark

# name -> module under shadergen.bench
MODULES: dict[str, str] = {"front-end": "front_end", "generate": "generate", "build": "build",
                           "prune": "prune", "translate": "translate", "ssao": "ssao",
                           "lightmap": "lightmap", "lightmap-render": "lightmap_render",
                           "lightmap-image": "lightmap_image", "vct": "vct",
                           "vct-mips": "vct_mips", "corpus": "corpus"}


def benchmark(name: str) -> Benchmark:
    module = importlib.import_module(f"shadergen.bench.{MODULES[name]}")
    return module.BENCHMARK


def all_benchmarks() -> list[Benchmark]:
    return [benchmark(name) for name in MODULES]
