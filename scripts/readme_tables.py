"""The README's measured tables, written from the JSON the benchmarks left in docs/figures.

A generated block in README.md is

    <!-- figure:NAME -->
    ...  (replaced on every run: do not edit by hand)
    <!-- /figure:NAME -->

where NAME is a key of TABLES: the figures (docs/figures/<figure>.json) the table reads
and the function that lays them out.  Under each table a line names its sources: the
command, the date, the load average before and after the run, the device and driver.
`rewrite(readme, folder)` replaces every block whose JSON is there and returns the
names of those it could not (their JSON is missing), leaving them as they were.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

Json = dict[str, Any]
BLOCK = re.compile(r"(<!-- figure:(?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- /figure:(?P=name) -->)",
                   re.DOTALL)
NONE = "–"
RECONSTRUCTION = {"linear": "linear", "geomerics": "Geomerics", "zh3": "ZH3"}  # as written
SSAO_ARTICLE = ("exact", "linear", "quadratic")  # the source article's own three recipes
STAGES = {"vs": "vertex", "ps": "pixel", "cs": "compute", "gs": "geometry", "hs": "hull",
          "ds": "domain"}
GLSLANG_TESTS = "KhronosGroup/glslang"  # the corpus's one test suite (glslang's own edge cases)


def sig(value: float | None, digits: int = 3) -> str:
    """`digits` significant digits, whole numbers with thousands separators, − for minus."""
    if value is None:
        return NONE
    if isinstance(value, int) and not isinstance(value, bool):
        text = f"{value:,}"
    elif abs(value) >= 10 ** digits:
        text = f"{value:,.0f}"
    else:
        text = f"{value:#.{digits}g}".rstrip(".")
    return text.replace("-", "−")


def fixed(value: float | None, places: int = 2, sign: bool = False) -> str:
    if value is None:
        return NONE
    return f"{value:{'+' if sign else ''}.{places}f}".replace("-", "−")


def unit(value: float | None, suffix: str, digits: int = 3) -> str:
    return NONE if value is None else f"{sig(value, digits)} {suffix}"


def count(n: int) -> str:
    """1000000 -> 1M, 300000 -> 300k: photon and ray counts as the prose writes them."""
    if n and n % 1_000_000 == 0:
        return f"{n // 1_000_000}M"
    if n and n % 1000 == 0:
        return f"{n // 1000}k"
    return f"{n:,}"


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]],
             numeric: Sequence[bool] | None = None) -> str:
    """A GitHub table; `numeric` columns are right-aligned."""
    numeric = numeric or [False] * len(header)
    rule = ["---:" if n else "---" for n in numeric]
    lines = [header, rule, *rows]
    return "\n".join("| " + " | ".join(cells) + " |" for cells in lines) + "\n"


def front_end(data: Json) -> str:
    rows = [[r["stage"], sig(r["cpu s"]), fixed(r["x glslang"])] for r in data["rows"]]
    return markdown(["stage", "CPU s", "× glslang"], rows, [False, True, True])


def generate(data: Json) -> str:
    """Each surface with all its variants made together (as a build does), then the total;
    the bench's notes (the spread of variants made alone) under it."""
    rows = [r for r in data["rows"] if r["variant"].startswith("all ")] + data["rows"][-1:]
    table = [[r["surface"], re.search(r"\d+", r["variant"])[0], str(r["shaders"]),
              sig(r["shadergen ms"]), sig(r["glslang ms"]), sig(r["spirv-val ms"]),
              fixed(r["x glslang"], 3)] for r in rows]
    return markdown(["surface", "variants", "shaders", "shadergen CPU ms", "glslang CPU ms",
                     "spirv-val CPU ms", "× glslang"], table,
                    [False, True, True, True, True, True, True]) + _notes(data)


def prune(data: Json) -> str:
    """The totals over every variant, unpruned against pruned, before and after spirv-opt."""
    total = data["rows"][-1]

    def row(what: str, before: str, after: str) -> list[str]:
        a, b = total[before], total[after]
        return [what, f"{a:,}", f"{b:,}", f"{100.0 * (a - b) / a:.1f} %" if a else NONE]

    table = [row("SPIR-V instructions in functions, before spirv-opt", "unpruned", "pruned"),
             row("SPIR-V instructions in functions, after `spirv-opt -O`", "opt unpruned",
                 "opt pruned")]
    table += [row(f"{what}, after `spirv-opt -O`", f"{key} opt unpruned", f"{key} opt pruned")
              for what, key in (("stage outputs", "outputs"), ("stage inputs", "inputs"),
                                ("bound resources", "resources"))]
    return markdown([total["variant"], "unpruned", "pruned", "fewer"], table,
                    [False, True, True, True]) + _notes(data, skip=3)  # 1-2: the table


def _notes(data: Json, skip: int = 0) -> str:
    """The benchmark's own notes (after the first `skip`), one line each."""
    lines = [f"{note.replace('->', '→')}" for note in data.get("notes", [])[skip:]]
    return "\n" + "<br>\n".join(lines) + "\n" if lines else ""


def build(data: Json) -> str:
    """Wall times with the interpreter's own start beside them, then the CPU columns."""
    header = ["surfaces", "variants", "interpreter start", "cold `--no-validate`",
              "cold validated", "no-op", "no-op per variant", "one touched",
              "that surface alone", "touched − alone", "merge of N parts", "start CPU",
              "no-op CPU", "touched − alone CPU", "peak RSS cold", "peak RSS no-op"]
    rows = [[sig(r["surfaces"]), sig(r["variants"]), unit(r.get("start_s"), "s"),
             unit(r["cold_s"], "s"), unit(r["cold_validate_s"], "s"), unit(r["noop_s"], "s"),
             unit(r["noop_ms_per_variant"], "ms"), unit(r["touched_s"], "s"),
             unit(r["alone_s"], "s"), f"{sig(r['touched_minus_alone_s'])} s",
             unit(r["merge_s"], "s"), unit(r.get("start_cpu_s"), "s"),
             unit(r.get("noop_cpu_s"), "s"),
             unit(r.get("touched_minus_alone_cpu_s"), "s"),
             f"{r['peak_rss_mb']:.0f} MiB", f"{r['noop_rss_mb']:.0f} MiB"]
            for r in data["rows"]]
    return markdown(header, rows, [True] * len(header))


def lightmap(data: Json) -> str:
    """Error per reconstruction and normal (columns) for each bake (rows), the L1 floors
    last; then the largest bake at each worker count, side by side."""
    rows = data["rows"]
    jobs = max(r["jobs"] for r in rows)
    first = rows[0]["sampling"]
    kinds = list(dict.fromkeys((r["normal"], r["reconstruction"]) for r in rows))
    bakes: dict[tuple, dict[tuple, Json]] = {}
    for r in rows:
        if r["jobs"] == jobs:
            bakes.setdefault((r["photons"], r["gather_rays"], r["sampling"]), {})[
                (r["normal"], r["reconstruction"])] = r
    header = ["photons", "rays", "cpu_s", *(f"{_named(m)}, {n} n" for n, m in kinds)]
    table = []
    for (photons, rays, sampling), cells in bakes.items():
        label = count(photons) + ("" if sampling == first else f", {sampling} gather")
        any_row = next(iter(cells.values()))
        table.append([label, str(rays), fixed(any_row["cpu_s"], 1),
                      *(fixed(cells[k]["rel_rmse"], 3) if k in cells else NONE for k in kinds)])
    floor = {(r["normal"], r["reconstruction"]): r["l1_floor"] for r in rows}
    table.append(["L1 floor", "", "", *(fixed(floor[k], 3) for k in kinds)])
    text = markdown(header, table, [True, True, True, *[True] * len(kinds)])
    largest = max(bakes, key=lambda key: (key[0], key[1]))
    side = {r["jobs"]: r for r in rows
            if (r["photons"], r["gather_rays"], r["sampling"]) == (*largest[:2], first)}
    if len(side) > 1:
        one = side.get(1)
        speed = [[f"-j{j}", fixed(r["bake_s"], 1), fixed(r["cpu_s"], 1),
                  fixed(one["bake_s"] / r["bake_s"]) + "×" if one else NONE]
                 for j, r in sorted(side.items())]
        text += "\n" + markdown([f"{count(largest[0])} photons, {largest[1]} rays", "wall s",
                                 "CPU s", "speed-up vs -j1"], speed, [False, True, True, True])
    return text + _notes(data)


def _named(method: str | None) -> str:
    return NONE if method is None else RECONSTRUCTION.get(method, method)


def lightmap_render(data: Json) -> str:
    rows = [[f"`{r['pass']}`", _named(r["reconstruction"]), sig(r["material_ms"], 3),
             fixed(r["ratio_vs_material"]), fixed(r["ratio_vs_linear"]),
             fixed(r["mean_indirect"], 4), fixed(r["rel_diff_vs_linear"], 3)]
            for r in data["rows"]]
    return markdown(["pass", "reconstruction", "ms", "vs `material`", "vs linear",
                     "mean indirect", "RMS diff vs linear"], rows,
                    [False, False, True, True, True, True, True]) + _notes(data)


def lightmap_image(data: Json) -> str:
    rows = [["direct light only (`--gi none`, no ambient)" if r["gi"] == "none"
             else f"`--gi {r['gi']}`, {_named(r['reconstruction'])}", fixed(r["rel_rmse"], 3),
             fixed(r["rel_bias"], 3, sign=True)] for r in data["rows"]]
    return markdown(["frame", "rel RMSE vs Mitsuba", "rel bias"], rows,
                    [False, True, True]) + _notes(data)


def ssao(small: Json, large: Json) -> str:
    """Both sizes side by side, joined on the variant (1280×720's order)."""
    w1, h1 = small["size"]
    w2, h2 = large["size"]
    by = {r["variant"]: r for r in small["rows"]}
    header = ["variant", f"{w1}×{h1} cpu / wall min", f"{w2}×{h2} cpu",
              f"{w2}×{h2} ms / min / wall / wall min", f"rmse {w1}×{h1}", f"rmse {w2}×{h2}",
              "bias", "fit", "vs exact"]
    rows = []
    for r in large["rows"]:
        s = by.get(r["variant"])
        article = " (article)" if r["variant"] in SSAO_ARTICLE else ""
        rows.append([f"`{r['variant']}`{article}",
                     f"{sig(s['cpu_ms'])} / {sig(s['wall_min'])}" if s else NONE,
                     sig(r["cpu_ms"]),
                     " / ".join(sig(r[k]) for k in ("ms", "ms_min", "wall_ms", "wall_min")),
                     fixed(s["rmse"], 4) if s else NONE, fixed(r["rmse"], 4),
                     fixed(r["bias"], 3, sign=True), fixed(r["rmse_power_fit"], 3),
                     fixed(r["rmse_vs_exact"], 3)])
    return markdown(header, rows, [False, *[True] * (len(header) - 1)])


def ssao_fast(large: Json, small: Json) -> str:
    """The three-pass chains beside the cheapest earlier ones: the large size first."""
    w1, h1 = large["size"]
    w2, h2 = small["size"]
    by = {r["variant"]: r for r in small["rows"]}
    header = ["variant", f"{w1}×{h1} cpu", "ms / min", "wall min", "rmse", "bias", "fit",
              f"{w2}×{h2} cpu", f"rmse {w2}×{h2}"]
    rows = []
    for r in large["rows"]:
        s = by.get(r["variant"])
        article = " (article)" if r["variant"] in SSAO_ARTICLE else ""
        rows.append([f"`{r['variant']}`{article}", sig(r["cpu_ms"]),
                     f"{sig(r['ms'])} / {sig(r['ms_min'])}", sig(r["wall_min"]),
                     fixed(r["rmse"], 4), fixed(r["bias"], 3, sign=True),
                     fixed(r["rmse_power_fit"], 3), sig(s["cpu_ms"]) if s else NONE,
                     fixed(s["rmse"], 4) if s else NONE])
    return markdown(header, rows, [False, *[True] * (len(header) - 1)])


def vct(data: Json) -> str:
    """One row per setting: the frame and its stages (wall; CPU beside the frame and the
    trace), the straightforward anisotropic mips timed beside the frame's own, the error."""
    header = ["voxels", "mips", "cones", "trace at", "GI frame ms", "CPU ms", "voxelize",
              "inject", "mip", "trace + upsample", "its CPU ms",
              "aniso mips: straightforward ms (speed-up)", "rel RMSE", "bias", "AO RMSE",
              "bleed"]
    fractions = {"1/1": "1", "1/2": "½", "1/3": "⅓", "1/4": "¼"}
    rows = []
    for r in data["rows"]:
        simple = (f"{fixed(r['mip_simple_ms'], 1)} ({fixed(r['aniso_speedup'], 1)}×)"
                  if r.get("mip_simple_ms") is not None else NONE)
        rows.append([f"{r['voxels']}³", r["mips"], str(r["cones"]),
                     fractions.get(r["resolution"], r["resolution"]), sig(r["ms"]),
                     sig(r.get("cpu_ms")), sig(r["voxelize_ms"], 2), sig(r["inject_ms"], 2),
                     sig(r["mip_ms"]), sig(r["trace_ms"]), sig(r.get("trace_cpu_ms")), simple,
                     fixed(r["rel_rmse"], 3), fixed(r["bias"], 2, sign=True),
                     fixed(r["ao_rmse"], 3), fixed(r["bleed"], 1)])
    numeric = [True, False, True, False, *[True] * (len(header) - 4)]
    return markdown(header, rows, numeric)


def vct_mips(data: Json) -> str:
    """Injection and mips per volume: the sparse kernels against the straightforward one."""
    header = ["voxels", "volume", "occupied voxels", "listed 2³ blocks", "inject CPU ms",
              "aniso mips CPU ms", "straightforward CPU ms", "speed-up (CPU)", "(wall)"]
    rows = [[f"{r['voxels']}³", r["volume"], f"{100 * r['occupied']:.1f} %",
             f"{100 * r['blocks']:.1f} %", sig(r["inject_cpu_ms"]), sig(r["mip_cpu_ms"]),
             sig(r["mip_simple_cpu_ms"]), f"{fixed(r['speedup_cpu'], 1)}×",
             f"{fixed(r['speedup'], 1)}×"] for r in data["rows"]]
    return markdown(header, rows, [True, False, *[True] * (len(header) - 2)])


def _share(text: str) -> str:
    """"186/194" -> "186/194 (95.9 %)"."""
    done, _, of = text.partition("/")
    return f"{text} ({100 * int(done) / int(of):.1f} %)" if of and int(of) else text


def translate(data: Json) -> str:
    """What compiles and what runs equal, per stage."""
    header = ["stage", "shadergen compiles", "crosstl compiles", "runs equal to the oracle",
              "GLSL lines (ours / oracle / crosstl)"]

    def lines(value: float | None) -> str:
        return NONE if value is None else f"{value:g}"

    rows = [[STAGES.get(r["stage"], r["stage"]),
             _share(r["ours compiles"]) if r["stage"] == "all" else r["ours compiles"],
             r["crosstl compiles"], r["ours runs equal"],
             " / ".join(lines(r[f"{k} lines"]) for k in ("ours", "oracle", "crosstl"))]
            for r in data["rows"]]
    return markdown(header, rows, [False, *[True] * (len(header) - 1)])


def translate_speed(data: Json) -> str:
    """Time per shader, in-process (CPU and wall; warm and cold caches) and as one batched
    process."""
    header = ["stage", "ours CPU ms", "oracle CPU ms", "oracle / ours, CPU",
              "ours cold CPU ms", "oracle / cold, CPU", "ours wall ms",
              "oracle wall ms", "oracle / ours, wall", "batch CPU ms per shader",
              "oracle / batch, CPU", "oracle / batch, wall"]

    def ratio(value: float | None) -> str:
        return NONE if value is None else f"{fixed(value, 1)}×"

    rows = [[STAGES.get(r["stage"], r["stage"]), fixed(r["ours cpu ms"], 1),
             fixed(r["oracle cpu ms"], 1), ratio(r["oracle/ours cpu"]),
             fixed(r.get("ours cold cpu ms"), 1), ratio(r.get("oracle/cold cpu")),
             fixed(r["ours wall ms"], 1), fixed(r["oracle wall ms"], 1),
             ratio(r["oracle/ours wall"]), fixed(r["batch cpu ms"], 1),
             ratio(r["oracle/batch cpu"]), ratio(r["oracle/batch wall"])]
            for r in data["rows"]]
    return markdown(header, rows, [False, *[True] * (len(header) - 1)])


def corpus(data: Json) -> str:
    def share(n: int, pct: float | None) -> str:
        return f"{n:,}" + ("" if pct is None else f" ({pct:.1f} %)")

    def row(name: str, r: Json) -> list[str]:
        return [name, f"{r['files']:,}", share(r["check clean"], r["check %"]),
                share(r["same SPIR-V"], r["SPIR-V %"]), str(r["internal errors"])]

    repos = [r for r in data["rows"] if r["repository"] != "all"]
    rows = [row(r["repository"], r) for r in repos]
    engine = [r for r in repos if r["repository"] != GLSLANG_TESTS]
    if len(engine) < len(repos) and len(engine) > 1:  # the engine/sample code apart
        total = {k: sum(r[k] for r in engine)
                 for k in ("files", "check clean", "same SPIR-V", "internal errors")}
        total["check %"] = 100.0 * total["check clean"] / total["files"]
        total["SPIR-V %"] = 100.0 * total["same SPIR-V"] / total["files"]
        rows.append(row(f"all but {GLSLANG_TESTS} (engine and sample code)", total))
    rows += [row(r["repository"], r) for r in data["rows"] if r["repository"] == "all"]
    return markdown(["repository", "files", "check clean", "print → same SPIR-V",
                     "internal errors"], rows, [False, True, True, True, True])


# block name -> (the figures it reads, in the function's argument order; the function)
TABLES: dict[str, tuple[tuple[str, ...], Callable[..., str]]] = {
    "front_end": (("front_end",), front_end),
    "generate": (("generate",), generate),
    "prune": (("prune",), prune),
    "build": (("build",), build),
    "lightmap": (("lightmap",), lightmap),
    "lightmap_render": (("lightmap_render",), lightmap_render),
    "lightmap_image": (("lightmap_image",), lightmap_image),
    "ssao": (("ssao_320x180", "ssao_1280x720"), ssao),
    "ssao_fast": (("ssao_fast_1280x720", "ssao_fast_320x180"), ssao_fast),
    "vct_320x180": (("vct_320x180",), vct),
    "vct_mips": (("vct_mips",), vct_mips),
    "translate": (("translate",), translate),
    "translate_speed": (("translate",), translate_speed),
    "corpus": (("corpus",), corpus),
}


def source_line(name: str, data: Json, folder: str) -> str:
    """Where a table's numbers come from: file, command, date, load, device and driver."""
    run = data.get("run", {})
    parts = [f"`{folder}/{name}.json`"]
    if run.get("command"):
        parts.append(f"`{run['command']}`")
    if run.get("date"):
        parts.append(run["date"])
    if run.get("load_average"):
        before, after = run["load_average"]
        parts.append(f"load average {before:.1f} → {after:.1f}")
    parts += [f"{key} {value}" for key, value in data.get("device", {}).items()]
    return " · ".join(parts)


def block(name: str, folder: Path, shown: str = "docs/figures") -> str | None:
    """The generated text of block `name`, or None when one of its JSON files is absent."""
    figures, function = TABLES[name]
    paths = [folder / f"{figure}.json" for figure in figures]
    if not all(p.is_file() for p in paths):
        return None
    data = [json.loads(p.read_text(encoding="utf-8")) for p in paths]
    sources = "<br>".join(source_line(f, d, shown) for f, d in zip(figures, data, strict=True))
    return (function(*data) + f"\n<sub>Generated by `python scripts/regenerate_figures.py` "
            f"from {sources}</sub>\n")


def rewrite(readme: Path, folder: Path, shown: str = "docs/figures") -> list[str]:
    """Replace every generated block of `readme` from `folder`; the names left as they were
    (their JSON is missing).  An unknown block name is an error: a typo must not pass."""
    from shadergen.util.atomic import write_atomically

    text = readme.read_text(encoding="utf-8")
    unknown = sorted({m["name"] for m in BLOCK.finditer(text)} - set(TABLES))
    if unknown:
        raise SystemExit(f"{readme}: unknown figure block(s): {', '.join(unknown)}; "
                         f"known: {', '.join(TABLES)}")
    left: list[str] = []

    def replace(match: re.Match[str]) -> str:
        made = block(match["name"], folder, shown)
        if made is None:
            left.append(match["name"])
            return match[0]
        return match[1] + made + match[4]

    new = BLOCK.sub(replace, text)
    if new != text:
        write_atomically(readme, new)
    return left
