"""Writing and reading rendered images: PNG (8-bit picture), EXR (float32), NPY (float32).

The format follows the file's suffix.  Every write goes through a temporary file
renamed into place, so a failed or interrupted render leaves no half-written image.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from shadergen.util.atomic import replacing

FORMATS = (".png", ".exr", ".npy")
HDR_FORMATS = (".exr", ".npy")


def image_format(path: Path) -> str:
    """The suffix of `path` if it is a format this module writes; ValueError otherwise."""
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"'{path}': unknown image format '{suffix}'; "
                         f"expected {', '.join(FORMATS)}")
    return suffix


def exr_missing() -> str | None:
    """Why EXR files cannot be written here, or None when they can."""
    try:
        import OpenEXR  # noqa: F401
    except ImportError:
        return "writing .exr needs the OpenEXR package: pip install 'shadergen[render]'"
    return None


def write_png(path: Path, pixels: np.ndarray) -> None:
    """An 8-bit (h, w, 3 or 4) image."""
    from PIL import Image

    with replacing(path) as temporary:
        Image.fromarray(np.asarray(pixels, np.uint8)).save(temporary, format="PNG")


def write_float(path: Path, data: np.ndarray, channels: Sequence[str],
                attributes: dict[str, str] | None = None) -> None:
    """Float32 (h, w, c) data as .exr (channels named `channels`, ZIP-compressed, string
    `attributes` in the header) or .npy (the array as it is)."""
    data = np.ascontiguousarray(data, np.float32)
    if data.ndim != 3 or data.shape[2] != len(channels):
        raise ValueError(f"data of shape {data.shape} for channels {tuple(channels)}")
    suffix = image_format(path)
    with replacing(path) as temporary:
        if suffix == ".npy":
            with temporary.open("wb") as stream:
                np.save(stream, data)
        elif suffix == ".exr":
            _write_exr(temporary, data, tuple(channels), attributes or {})
        else:
            raise ValueError(f"'{path}': a float image is written as .exr or .npy")


def _write_exr(path: Path, data: np.ndarray, channels: tuple[str, ...],
               attributes: dict[str, str]) -> None:
    import OpenEXR

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage,
              **attributes}
    if channels in (("R", "G", "B"), ("R", "G", "B", "A")):
        layers = {"".join(channels): data}  # one interleaved RGB(A) layer
    else:
        layers = {name: np.ascontiguousarray(data[..., i]) for i, name in enumerate(channels)}
    OpenEXR.File(header, layers).write(str(path))


def read_float(path: Path) -> tuple[np.ndarray, tuple[str, ...]]:
    """(float32 (h, w, c) data, channel names) of an .exr or .npy file written here
    (.npy files have no names: their channels come back as C0, C1, ...)."""
    if image_format(path) == ".npy":
        data = np.load(path)
        return data, tuple(f"C{i}" for i in range(data.shape[-1]))
    import OpenEXR

    with OpenEXR.File(str(path), separate_channels=True) as exr:
        layers = {name: channel.pixels for name, channel in exr.channels().items()}
    names = [n for n in ("R", "G", "B", "A") if n in layers]
    names += sorted(n for n in layers if n not in names)
    return np.stack([layers[n] for n in names], axis=-1).astype(np.float32), tuple(names)


def read_png(path: Path) -> np.ndarray:
    """An 8-bit RGB (h, w, 3) image."""
    from PIL import Image

    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))
