"""The on-disk cache of ground truths: arrays under `<XDG cache>/shadergen/truth/<kind>/`,
named by the content hash of everything they depend on, written atomically, recomputed
when missing, damaged or forced."""

from __future__ import annotations

import io
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np


def truth_cache_dir(kind: str) -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shadergen" / "truth" / kind


def cached_array(path: Path, compute: Callable[[], np.ndarray], force: bool = False
                 ) -> tuple[np.ndarray, Path, bool]:
    """(the array at `path`, or `compute()`'s stored there; path; whether it was computed
    now).  A damaged entry is computed again and replaced."""
    if path.is_file() and not force:
        try:
            return np.load(path), path, False
        except (OSError, ValueError):
            pass
    values = compute()
    save_array(path, values)
    return values, path, True


def save_array(path: Path, values: np.ndarray) -> None:
    """Write the .npy via a temporary file and a rename: never a half-written entry."""
    buffer = io.BytesIO()
    np.save(buffer, values)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    temporary.write_bytes(buffer.getvalue())
    os.replace(temporary, path)
