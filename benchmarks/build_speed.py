"""The build step's costs, side by side in one run, as a user's build system sees them.

Each scenario runs `shadergen build` as a subprocess (interpreter start included)
on all samples:

  cold -j1 / cold -j2   empty output folder and cache, one and two glslang workers
  no-op                 everything up to date: hashes files, writes nothing
  one touched           one surface edited: only its variants are rebuilt

and, in-process, shadergen's own time per variant (check + generate, no glslang)
against glslang's time compiling that variant's shaders.  Goals: own time <= 10% of
glslang's, no-op <= 0.3 s, -j2 >= 1.7x faster than -j1 (on a 2-core machine).

    python benchmarks/build_speed.py [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from shadergen.build.driver import generate  # noqa: E402
from shadergen.codegen.mesh_types import MESH_TYPES  # noqa: E402
from shadergen.codegen.passes import discover_passes  # noqa: E402
from shadergen.codegen.stages import stage_of_file  # noqa: E402
from shadergen.tools.glslang import find_tool  # noqa: E402


def _run(work: Path, *args: str) -> float:
    surfaces = sorted(str(p.relative_to(work)) for p in work.glob("*.surf.hlsl"))
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "shadergen", "build", *surfaces, "-I", ".", "-o",
                    "out", "-q", *args], cwd=work, check=True,
                   env={**os.environ, "PYTHONPATH": str(ROOT)})
    return time.perf_counter() - start


def _fresh(work: Path) -> None:
    shutil.rmtree(work / "out", ignore_errors=True)


def _own_vs_glslang(repeat: int) -> tuple[float, float, int]:
    passes = list(discover_passes().values())
    glslang = find_tool("glslangValidator")
    own = compiler = 0.0
    count = 0
    with tempfile.TemporaryDirectory() as folder:
        for surface in sorted((ROOT / "samples").glob("*.surf.hlsl")):
            relative = surface.relative_to(ROOT)
            best = float("inf")
            for _ in range(repeat):
                start = time.perf_counter()
                variants, _ = generate(relative, passes, list(MESH_TYPES), ["samples"])
                best = min(best, time.perf_counter() - start)
            own += best
            count += len(variants)
            for variant in variants:
                for name, text in variant.files.items():
                    if not name.endswith(".hlsl"):
                        continue
                    path = Path(folder) / name
                    path.write_text(text)
                    stage = stage_of_file(name).glslang
                    start = time.perf_counter()
                    glslang.run(["-D", "-V", "-S", stage, "-e", "main", "-o", os.devnull,
                                 str(path)])
                    compiler += time.perf_counter() - start
    return own, compiler, count


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    os.chdir(ROOT)
    with tempfile.TemporaryDirectory(prefix="shadergen-build-bench-") as folder:
        work = Path(folder)
        shutil.copytree(ROOT / "samples", work, dirs_exist_ok=True)
        rows: dict[str, float] = {}
        for name, jobs in (("cold -j1", "1"), ("cold -j2", "2")):
            best = float("inf")
            for _ in range(args.repeat):
                _fresh(work)
                best = min(best, _run(work, "-j", jobs))
            rows[name] = best
        rows["no-op"] = min(_run(work) for _ in range(args.repeat))
        touched = []
        for _ in range(args.repeat):
            seed = work / "seed.surf.hlsl"
            seed.write_text(seed.read_text() + "\n// touched\n")
            touched.append(_run(work))
        rows["one touched"] = min(touched)
    own, compiler, count = _own_vs_glslang(args.repeat)
    print(f"# {platform.node()} · {os.cpu_count()} CPUs · Python {platform.python_version()}"
          f" · best of {args.repeat} · all {len(list((ROOT / 'samples').glob('*.surf.hlsl')))}"
          " samples")
    print(f"{'scenario':<16}{'wall s':>10}")
    for name, seconds in rows.items():
        print(f"{name:<16}{seconds:>10.3f}")
    print(f"-j2 speed-up over -j1: {rows['cold -j1'] / rows['cold -j2']:.2f}x")
    print(f"shadergen own time: {own * 1e3 / count:.2f} ms per variant; glslang: "
          f"{compiler * 1e3 / count:.2f} ms per variant; ratio {own / compiler:.3f}")


if __name__ == "__main__":
    main()
