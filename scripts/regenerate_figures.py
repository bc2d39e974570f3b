"""Regenerate every figure and measured table the README shows, by one command.

    python scripts/regenerate_figures.py             # everything (over an hour, 2 cores)
    python scripts/regenerate_figures.py --list      # what it runs, one command a line
    python scripts/regenerate_figures.py --only prune generate
    python scripts/regenerate_figures.py --from-json # no runs: plots and tables redrawn
    python scripts/regenerate_figures.py --quick     # small sizes into build/figures-quick

Each figure is one `shadergen bench ...` run with the options the README quotes; it
writes `docs/figures/<name>.png` (the plot), `<name>.json` (every number, the device
and driver strings, and a `run` record: command, date, load average before and after)
and `<name>.txt` (the table the command printed).  Then every generated block of
README.md (`<!-- figure:NAME -->` ... `<!-- /figure:NAME -->`, scripts/readme_tables.py)
is rewritten from the JSON now in the folder, so the README's measured tables are the
files' numbers.  `--quick` runs each figure at a smoke-test size (a few seconds to a
minute each) into another folder and leaves the README alone unless `--readme` names
one: it checks the machinery, its numbers mean nothing.  `samples` re-renders the
scene images under samples/scenes/ (samples/scenes/render.sh); the older scripts still
under benchmarks/ run too, their tables kept the same way.  A benchmark whose input lies
outside the repository (the real-code corpus) is skipped with the reason.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "figures"
QUICK_OUT = ROOT / "build" / "figures-quick"
SURFACE = "tests/scenes/plain_lit.surf.hlsl"


@dataclass(frozen=True)
class Figure:
    """A `shadergen bench` run: the arguments the README quotes, and the same benchmark at
    a smoke-test size (`--quick`)."""

    argv: list[str]
    quick: list[str]


_SSAO_QUICK = ["--size", "64x36", "--frames", "1", "--rays", "8"]
# the SSAO section's three-pass chains beside the cheapest earlier ones (issue 15)
_SSAO_FAST = ("exact,exact-lean,gtao-lite-lean,gtao-lean,gtao-2x4-lean,gtao-fast,gtao-fast-box,"
              "gtao-fast-1x4,gtao-fast-1x6")
_LIGHTMAP_QUICK = ["--resolution", "16", "--photons", "5000", "--gather", "4"]
# name -> its run (the README section that quotes it in the comment)
FIGURES: dict[str, Figure] = {
    "front_end": Figure(["front-end", "--lines", "80000", "--repeat", "3"],    # Front-end notes
                        ["front-end", "--lines", "600", "--repeat", "1"]),
    "generate": Figure(["generate"],                                          # Generator speed
                       ["generate", "--repeat", "1", "--surfaces", SURFACE]),
    "prune": Figure(["prune"],                                     # Pruning: against spirv-opt
                    ["prune", "--surfaces", SURFACE]),
    "build": Figure(["build", "--surfaces", "8", "64", "200", "1000",       # Build-system step
                     "--validate-up-to", "64"],
                    ["build", "--surfaces", "1", "--validate-up-to", "1", "--repeat", "1"]),
    "translate": Figure(["translate", "--limit", "40", "--runs", "15"],  # Translating plain HLSL
                        ["translate", "--limit", "1", "--runs", "1"]),
    "ssao_320x180": Figure(["ssao", "--size", "320x180", "--frames", "15"],     # SSAO renderer
                           ["ssao", "--methods", "exact,gtao-lite", *_SSAO_QUICK]),
    "ssao_640x360": Figure(["ssao", "--size", "640x360", "--frames", "15"],
                           ["ssao", "--methods", "exact", *_SSAO_QUICK]),
    "ssao_1280x720": Figure(["ssao", "--size", "1280x720", "--frames", "15"],
                            ["ssao", "--methods", "exact,gtao", *_SSAO_QUICK]),
    "ssao_room_320x180": Figure(["ssao", "--scene", "samples/scenes/room.toml", "--size",
                                 "320x180", "--frames", "15"],
                                ["ssao", "--scene", "samples/scenes/room.toml", "--methods",
                                 "exact", *_SSAO_QUICK]),
    "ssao_dominance_320x180": Figure(["ssao", "--methods", "exact,normals-4pairs,gtao-lite",
                                      "--size", "320x180", "--frames", "41"],
                                     ["ssao", "--methods", "exact,gtao-lite", *_SSAO_QUICK]),
    "ssao_dominance_1280x720": Figure(["ssao", "--methods", "exact,normals-4pairs,gtao-lite",
                                       "--size", "1280x720", "--frames", "41"],
                                      ["ssao", "--methods", "exact,gtao-lite", *_SSAO_QUICK]),
    "ssao_fast_1280x720": Figure(["ssao", "--methods", _SSAO_FAST, "--size", "1280x720",
                                  "--frames", "15"],
                                 ["ssao", "--methods", "exact,gtao-fast", *_SSAO_QUICK]),
    "ssao_fast_320x180": Figure(["ssao", "--methods", _SSAO_FAST, "--size", "320x180",
                                 "--frames", "15"],
                                ["ssao", "--methods", "exact,gtao-fast", *_SSAO_QUICK]),
    "vct_320x180": Figure(["vct", "--size", "320x180", "--voxels", "32,64,128",   # Voxel cone
                           "--mips", "aniso,iso", "--cones", "16,24", "--resolution", "2,4",
                           "--frames", "3"],
                          ["vct", "--size", "64x36", "--voxels", "16", "--mips", "aniso",
                           "--frames", "1", "--rays", "8", "--cones", "4"]),
    "vct_mips": Figure(["vct-mips", "--voxels", "64,128,256", "--frames", "3"],
                       ["vct-mips", "--voxels", "16", "--frames", "1"]),
    "lightmap": Figure(["lightmap"],                                # Photon-mapped lightmaps
                       ["lightmap", *_LIGHTMAP_QUICK, "--paths", "16", "--reference-texels",
                        "32", "--sampling", "uniform", "--jobs", "1"]),
    "lightmap_render": Figure(["lightmap-render"],                               # At run time
                              ["lightmap-render", "--size", "64x48", *_LIGHTMAP_QUICK,
                               "--rounds", "1"]),
    "lightmap_image": Figure(["lightmap-image"],                          # Against Mitsuba 3
                             ["lightmap-image", "--size", "48x36", *_LIGHTMAP_QUICK,
                              "--spp", "8", "--max-depth", "3"]),
    "corpus": Figure(["corpus", "-j", "2"],                                 # Real-world HLSL
                     ["corpus", "-j", "1", "--repo", "DirectXTK12"]),
}
# name -> an older script under benchmarks/ and its arguments ({out}: the figure folder),
# then its quick arguments
SCRIPTS: dict[str, tuple[list[str], list[str]]] = {
    "parse_speed": (["benchmarks/parse_speed.py", "--copies", "40", "--plot",   # Front-end notes
                     "{out}/parse_speed.png"],
                    ["benchmarks/parse_speed.py", "--copies", "1", "--repeat", "1", "--plot",
                     "{out}/parse_speed.png"]),
    "build_speed": (["benchmarks/build_speed.py"],                          # Build-system step
                    ["benchmarks/build_speed.py", "--repeat", "1"]),
    "glsl_crosscheck": (["benchmarks/glsl_crosscheck.py", "--repeat", "2"],       # GLSL target
                        ["benchmarks/glsl_crosscheck.py", "--repeat", "1"]),
}
SAMPLES = "samples"  # the scene images (samples/scenes/render.sh)
NAMES = [*FIGURES, *SCRIPTS, SAMPLES]


def _shown(out: Path) -> str:
    out = out.resolve()
    return str(out.relative_to(ROOT)) if out.is_relative_to(ROOT) else str(out)


def bench_args(name: str, quick: bool = False) -> list[str]:
    figure = FIGURES[name]
    return figure.quick if quick else figure.argv


def command(name: str, out: Path, quick: bool = False) -> list[str]:
    """The command line (run in the repository root) that makes figure `name`."""
    folder = _shown(out)
    if name in SCRIPTS:
        argv = SCRIPTS[name][1 if quick else 0]
        return [sys.executable, *(a.replace("{out}", folder) for a in argv)]
    return [sys.executable, "-m", "shadergen", "bench", *bench_args(name, quick),
            "--json", f"{folder}/{name}.json", "--plot", f"{folder}/{name}.png"]


def _printable(name: str, line: list[str]) -> str:
    if name in SCRIPTS:
        return shlex.join(["python", *line[1:]])
    return shlex.join(["shadergen", *line[3:]])


def missing(name: str, quick: bool = False) -> str | None:
    """Why the figure's benchmark cannot run here (its input is absent), or None."""
    from shadergen.bench.registry import benchmark

    argv = bench_args(name, quick)
    bench = benchmark(argv[0])
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    return bench.missing(parser.parse_args(argv[1:]))


def _record(path: Path, line: str, loads: tuple[float, float], wall: float) -> None:
    """Add how the figure was made to its JSON: the table's source line quotes it."""
    from shadergen.util.atomic import write_atomically

    data = json.loads(path.read_text(encoding="utf-8"))
    data["run"] = {"command": line, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                   "load_average": list(loads), "wall_s": round(wall, 1)}
    write_atomically(path, json.dumps(data, indent=2) + "\n")


def regenerate(name: str, out: Path, quick: bool = False) -> bool:
    if name == SAMPLES:
        if quick:
            print("skipping samples: no quick size", file=sys.stderr)
            return True
        return subprocess.run(["bash", str(ROOT / "samples" / "scenes" / "render.sh")],
                              cwd=ROOT, check=False).returncode == 0
    reason = None if name in SCRIPTS else missing(name, quick)
    if reason:
        print(f"skipping {name}: {reason}", file=sys.stderr)
        return True
    out.mkdir(parents=True, exist_ok=True)
    line = command(name, out, quick)
    before, start = os.getloadavg()[0], time.perf_counter()
    run = subprocess.run(line, cwd=ROOT, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    sys.stderr.write(run.stderr)
    if run.returncode != 0:
        print(f"{name}: exit {run.returncode}", file=sys.stderr)
        return False
    from shadergen.util.atomic import write_atomically

    loads = (before, os.getloadavg()[0])
    if name in FIGURES:
        write_atomically(out / f"{name}.txt", run.stdout)
        _record(out / f"{name}.json", shlex.join(["shadergen", "bench", *bench_args(name, quick)]),
                loads, wall)
    else:  # an older script writes no JSON: its table says when and under what load
        write_atomically(out / f"{name}.txt", run.stdout + f"# {_printable(name, line)}; "
                         f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
                         f"{loads[0]:.1f} -> {loads[1]:.1f}, {wall:.0f} s wall\n")
    print(run.stdout)
    return True


def redraw(name: str, out: Path) -> bool:
    """The plot drawn again from the figure's JSON (no run); False when there is no JSON."""
    from shadergen.bench.base import BenchResult
    from shadergen.bench.registry import benchmark

    path = out / f"{name}.json"
    if name not in FIGURES or not path.is_file():
        return False
    plot = benchmark(FIGURES[name].argv[0]).plot
    if plot is not None:
        plot(BenchResult.from_json(json.loads(path.read_text(encoding="utf-8"))),
             out / f"{name}.png")
    return True


def main(argv: list[str] | None = None) -> int:
    import readme_tables

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=NAMES, metavar="NAME",
                        help=f"just these ({', '.join(NAMES)})")
    parser.add_argument("--out", type=Path, default=None,
                        help="figure folder (docs/figures; build/figures-quick with --quick)")
    parser.add_argument("--quick", action="store_true",
                        help="every figure at a smoke-test size; README untouched without "
                             "--readme")
    parser.add_argument("--readme", type=Path, default=None,
                        help="the README whose generated blocks to rewrite (README.md)")
    parser.add_argument("--from-json", action="store_true",
                        help="run nothing: redraw the plots and rewrite the tables from the "
                             "JSON already in the folder")
    parser.add_argument("--list", action="store_true", help="print the commands and stop")
    args = parser.parse_args(argv)
    out = args.out or (QUICK_OUT if args.quick else OUT)
    readme = args.readme or (None if args.quick else ROOT / "README.md")
    names = args.only or NAMES
    if args.list:
        for name in names:
            print("bash samples/scenes/render.sh" if name == SAMPLES else
                  _printable(name, command(name, out, args.quick)))
        return 0
    failed = []
    for name in names:
        if args.from_json:
            redraw(name, out)
            continue
        start = time.perf_counter()
        if not regenerate(name, out, args.quick):
            failed.append(name)
        print(f"# {name}: {time.perf_counter() - start:.0f} s", file=sys.stderr)
    if readme is not None:
        left = readme_tables.rewrite(readme, out, _shown(out))
        if left:
            print(f"{readme}: left as they were (no JSON in {out}): {', '.join(left)}",
                  file=sys.stderr)
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
