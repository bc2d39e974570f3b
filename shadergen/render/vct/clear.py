"""Clearing a texture's mip level to zero on the GPU side: `glClearTexImage` (GL 4.4),
which moderngl does not offer, called through EGL's `eglGetProcAddress` on moderngl's
own context and textures (`.glo`), as render/core/patch_feedback.py does for transform
feedback of patches.

The VCT passes that skip empty voxels (injection, the optimised anisotropic mips) write
only occupied ones; what they skip must read as zero, so its volume level is cleared
first -- a fill of the level's memory, far cheaper on llvmpipe than a shader storing
zeros.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
from typing import Any

# (format, type) of the clear value glClearTexImage reads (NULL data: zero)
_FORMATS = {"f4": (0x1908, 0x1406), "u4": (0x8D94, 0x1405)}  # RGBA/FLOAT, RED_INTEGER/UINT


@functools.lru_cache(maxsize=1)
def _clear_tex_image() -> Any:
    library = ctypes.util.find_library("EGL")
    if library is None:
        raise OSError("libEGL not found: the VCT volumes are cleared through EGL's entry points")
    egl = ctypes.CDLL(library)
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    address = egl.eglGetProcAddress(b"glClearTexImage")
    if not address:
        raise OSError("the GL context has no glClearTexImage (GL 4.4)")
    unsigned, signed = ctypes.c_uint, ctypes.c_int
    return ctypes.CFUNCTYPE(None, unsigned, signed, unsigned, unsigned, ctypes.c_void_p)(address)


def clear_level(texture: Any, level: int = 0) -> None:
    """Every texel of `texture`'s mip `level` set to zero (all components)."""
    fmt, kind = _FORMATS[texture.dtype]
    _clear_tex_image()(texture.glo, level, fmt, kind, None)
