"""Regenerate every figure and measured table the README shows, by one command.

    python scripts/regenerate_figures.py             # everything (tens of minutes)
    python scripts/regenerate_figures.py --list      # what it runs, one command a line
    python scripts/regenerate_figures.py --only prune generate

Each figure is one `shadergen bench ...` run with the options the README quotes; it
writes `docs/figures/<name>.png` (the plot), `<name>.json` (every number, the device
and driver strings) and `<name>.txt` (the table the command printed), so every number
the README states can be found in the file its paragraph names.  `samples` re-renders
the scene images under samples/scenes/ (samples/scenes/render.sh); the older scripts
still under benchmarks/ run too, their tables kept the same way.  A benchmark whose
input lies outside the repository (the real-code corpus) is skipped with the reason.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "figures"

# the SSAO section's three-pass chains beside the cheapest earlier ones (issue 15)
_SSAO_FAST = ("exact,exact-lean,gtao-lite-lean,gtao-lean,gtao-2x4-lean,gtao-fast,gtao-fast-box,"
              "gtao-fast-1x4,gtao-fast-1x6")
# name -> the `shadergen bench` arguments the README quotes (README section in the comment)
FIGURES: dict[str, list[str]] = {
    "front_end": ["front-end"],                                   # Front-end notes
    "generate": ["generate"],                                     # Generator speed
    "prune": ["prune"],                                           # Pruning: against spirv-opt
    "build": ["build", "--surfaces", "8", "64", "200", "1000",
              "--validate-up-to", "64"],                          # Build-system step
    "translate": ["translate", "--limit", "40", "--runs", "15"],  # Translating plain HLSL
    "ssao_320x180": ["ssao", "--size", "320x180", "--frames", "15"],     # SSAO renderer
    "ssao_640x360": ["ssao", "--size", "640x360", "--frames", "15"],
    "ssao_1280x720": ["ssao", "--size", "1280x720", "--frames", "15"],
    "ssao_room_320x180": ["ssao", "--scene", "samples/scenes/room.toml", "--size",
                          "320x180", "--frames", "15"],
    "ssao_dominance_320x180": ["ssao", "--methods", "exact,normals-4pairs,gtao-lite",
                               "--size", "320x180", "--frames", "41"],
    "ssao_dominance_1280x720": ["ssao", "--methods", "exact,normals-4pairs,gtao-lite",
                                "--size", "1280x720", "--frames", "41"],
    "ssao_fast_1280x720": ["ssao", "--methods", _SSAO_FAST, "--size", "1280x720",
                           "--frames", "15"],
    "ssao_fast_320x180": ["ssao", "--methods", _SSAO_FAST, "--size", "320x180",
                          "--frames", "15"],
    "lightmap": ["lightmap"],                                     # Photon-mapped lightmaps
    "corpus": ["corpus", "-j", "2"],                              # Real-world HLSL
}
# name -> an older script under benchmarks/ and its arguments ({out}: the figure folder)
SCRIPTS: dict[str, list[str]] = {
    "parse_speed": ["benchmarks/parse_speed.py", "--copies", "40", "--plot",
                    "{out}/parse_speed.png"],                     # Front-end notes
    "build_speed": ["benchmarks/build_speed.py"],                 # Build-system step
    "glsl_crosscheck": ["benchmarks/glsl_crosscheck.py", "--repeat", "2"],  # GLSL target
}
SAMPLES = "samples"  # the scene images (samples/scenes/render.sh)
NAMES = [*FIGURES, *SCRIPTS, SAMPLES]


def command(name: str, out: Path) -> list[str]:
    """The command line (run in the repository root) that makes figure `name`."""
    out = out.resolve()
    folder = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    if name in SCRIPTS:
        return [sys.executable, *(a.replace("{out}", str(folder)) for a in SCRIPTS[name])]
    return [sys.executable, "-m", "shadergen", "bench", *FIGURES[name],
            "--json", str(folder / f"{name}.json"), "--plot", str(folder / f"{name}.png")]


def missing(name: str) -> str | None:
    """Why the figure's benchmark cannot run here (its input is absent), or None."""
    from shadergen.bench.registry import benchmark

    bench = benchmark(FIGURES[name][0])
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    return bench.missing(parser.parse_args(FIGURES[name][1:]))


def regenerate(name: str, out: Path) -> bool:
    if name == SAMPLES:
        return subprocess.run(["bash", str(ROOT / "samples" / "scenes" / "render.sh")],
                              cwd=ROOT, check=False).returncode == 0
    reason = None if name in SCRIPTS else missing(name)
    if reason:
        print(f"skipping {name}: {reason}", file=sys.stderr)
        return True
    out.mkdir(parents=True, exist_ok=True)
    run = subprocess.run(command(name, out), cwd=ROOT, capture_output=True, text=True,
                         check=False)
    sys.stderr.write(run.stderr)
    if run.returncode != 0:
        print(f"{name}: exit {run.returncode}", file=sys.stderr)
        return False
    from shadergen.util.atomic import write_atomically

    write_atomically(out / f"{name}.txt", run.stdout)
    print(run.stdout)
    return True


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=NAMES, metavar="NAME",
                        help=f"just these ({', '.join(NAMES)})")
    parser.add_argument("--out", type=Path, default=OUT, help="figure folder (docs/figures)")
    parser.add_argument("--list", action="store_true", help="print the commands and stop")
    args = parser.parse_args()
    names = args.only or NAMES
    if args.list:
        for name in names:
            line = command(name, args.out) if name != SAMPLES else []
            print("bash samples/scenes/render.sh" if name == SAMPLES else
                  " ".join(["python", *line[1:]]) if name in SCRIPTS else
                  " ".join(["shadergen", *line[3:]]))
        return 0
    failed = []
    for name in names:
        start = time.perf_counter()
        if not regenerate(name, args.out):
            failed.append(name)
        print(f"# {name}: {time.perf_counter() - start:.0f} s", file=sys.stderr)
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
