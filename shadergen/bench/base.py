"""The one interface every benchmark implements, and the result every one returns."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass
class BenchResult:
    """A table (columns and rows of plain values) plus what it was measured on.

    `rows` are dicts keyed by column name; the JSON form is
    `{"benchmark", "columns", "rows", "device", "notes", **extra}`, where `extra`
    holds a benchmark's own top-level keys (e.g. `size` for a renderer).
    """

    benchmark: str
    columns: list[str]
    rows: list[dict[str, Any]]
    device: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"benchmark": self.benchmark, "columns": self.columns, "rows": self.rows,
                "device": self.device, "notes": self.notes, **self.extra}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> BenchResult:
        """The result `to_json` wrote, so a plot or a table can be redrawn without a rerun."""
        known = ("benchmark", "columns", "rows", "device", "notes")
        return cls(data["benchmark"], data["columns"], data["rows"], data.get("device", {}),
                   data.get("notes", []), {k: v for k, v in data.items() if k not in known})

    def table(self) -> str:
        """A fixed-width text table, numbers right-aligned, 4 significant digits."""
        cells = [[_cell(row.get(c)) for c in self.columns] for row in self.rows]
        widths = [max([len(c), *(len(r[i]) for r in cells)]) for i, c in enumerate(self.columns)]
        lines = [f"# {self.benchmark} · " + " · ".join(f"{k}: {v}" for k, v in self.device.items())]
        lines.append("  ".join(c.rjust(w) for c, w in zip(self.columns, widths, strict=True)))
        lines += ["  ".join(v.rjust(w) for v, w in zip(r, widths, strict=True)) for r in cells]
        lines += [f"# {note}" for note in self.notes]
        return "\n".join(lines) + "\n"


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


@dataclass(frozen=True)
class Benchmark:
    """A benchmark: its name, one line of help, its own options, how to run and plot it.

    `plot(result, path)` draws the result with matplotlib (imported there, so the
    table needs no plotting extra); None when the benchmark has nothing to plot.
    `missing(options)` says why the benchmark cannot run with these options (an input
    outside the repository, such as a corpus, is absent), or None: `shadergen bench`
    with no argument skips it with that reason instead of failing.
    """

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], BenchResult]
    plot: Callable[[BenchResult, Path], None] | None = None
    missing: Callable[[argparse.Namespace], str | None] = lambda options: None


def missing_file(path: Path, what: str) -> str | None:
    """The reason `missing` gives when an input file is absent."""
    return None if Path(path).is_file() else f"no {what} at {path}"


def write_json(results: Sequence[BenchResult], path: Path) -> None:
    from shadergen.util.atomic import write_atomically

    data = results[0].to_json() if len(results) == 1 else {
        "benchmarks": [r.to_json() for r in results]}
    write_atomically(path, json.dumps(data, indent=2) + "\n")


def save_plot(figure: Any, path: Path, dpi: int = 110) -> None:
    """Lay out `figure`, write it to `path` whole (a temporary file renamed, so a killed
    run leaves no half-written PNG) and close it."""
    import matplotlib.pyplot as plt

    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.stem}.tmp{path.suffix}")
    figure.savefig(temporary, dpi=dpi)
    plt.close(figure)
    temporary.replace(path)
