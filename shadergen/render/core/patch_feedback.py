"""Transform feedback of a patch draw, which moderngl does not offer (its `transform`
refuses GL_PATCHES): the few GL entry points it needs, called through EGL's
`eglGetProcAddress` on moderngl's own context and objects (`.glo`).

Used to capture the triangles a tessellated variant's domain stage emits, as
`draw.capture_positions` captures a vertex shader's corners.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
from typing import Any

GL_RASTERIZER_DISCARD = 0x8C89
GL_TRANSFORM_FEEDBACK_BUFFER = 0x8C8E
GL_TRIANGLES = 0x0004
GL_PATCHES = 0x000E
GL_UNSIGNED_INT = 0x1405

_U, _I = ctypes.c_uint, ctypes.c_int
_SIGNATURES: dict[str, tuple[Any, ...]] = {
    "glUseProgram": (_U,), "glBindVertexArray": (_U,), "glEnable": (_U,),
    "glDisable": (_U,), "glBindBufferBase": (_U, _U, _U),
    "glBeginTransformFeedback": (_U,), "glEndTransformFeedback": (),
    "glDrawElementsInstanced": (_U, _I, _U, ctypes.c_void_p, _I),
}


@functools.lru_cache(maxsize=1)
def _gl() -> dict[str, Any]:
    library = ctypes.util.find_library("EGL")
    if library is None:
        raise OSError("libEGL not found: patch capture needs the EGL context's entry points")
    egl = ctypes.CDLL(library)
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    found = {}
    for name, arguments in _SIGNATURES.items():
        address = egl.eglGetProcAddress(name.encode())
        if not address:
            raise OSError(f"the GL context has no {name}")
        found[name] = ctypes.CFUNCTYPE(None, *arguments)(address)
    return found


def capture_patches(program: Any, vao: Any, output: Any, indices: int, instances: int) -> None:
    """Draw `vao` (an index buffer of 32-bit indices) as patches with `program`, rasterizer
    off, its triangles' `gl_Position` (the program's varyings) written into `output`."""
    gl = _gl()
    gl["glUseProgram"](program.glo)
    gl["glBindVertexArray"](vao.glo)
    gl["glEnable"](GL_RASTERIZER_DISCARD)
    gl["glBindBufferBase"](GL_TRANSFORM_FEEDBACK_BUFFER, 0, output.glo)
    gl["glBeginTransformFeedback"](GL_TRIANGLES)
    gl["glDrawElementsInstanced"](GL_PATCHES, indices, GL_UNSIGNED_INT, None, instances)
    gl["glEndTransformFeedback"]()
    gl["glDisable"](GL_RASTERIZER_DISCARD)
    gl["glBindBufferBase"](GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0)
