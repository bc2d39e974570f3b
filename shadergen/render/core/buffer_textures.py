"""GL buffer textures, which moderngl does not wrap, for the oracle's typed buffers.

SPIRV-Cross writes HLSL's typed buffers (`Buffer<float4>`, `RWBuffer<uint2>`) as
`samplerBuffer` and `imageBuffer` uniforms, where shadergen's translation reads the same
words through a storage block.  So the harness binds the oracle's view as a buffer texture
over the very GL buffer it would have bound as a storage block (`compute.bind_resources`):
both programs then read and write the same bytes.  The few GL calls moderngl lacks are
made through ctypes, on the context moderngl made current (its EGL library's
`eglGetProcAddress`).
"""

from __future__ import annotations

import ctypes
import functools
import re
from dataclasses import dataclass
from typing import Any

from shadergen.render.core.context import HarnessError

_TEXTURE_BUFFER = 0x8C2A
_READ_WRITE = 0x88BA
# (component type, count) -> the sized internal format of a buffer texture's texels
_FORMATS = {("float", 1): 0x822E, ("float", 2): 0x8230, ("float", 3): 0x8815,
            ("float", 4): 0x8814, ("int", 1): 0x8235, ("int", 2): 0x823B, ("int", 3): 0x8D83,
            ("int", 4): 0x8D82, ("uint", 1): 0x8236, ("uint", 2): 0x823C,
            ("uint", 3): 0x8D71, ("uint", 4): 0x8D70}
_GLSL = re.compile(r"(?P<prefix>[iu]?)vec(?P<count>[234])|(?P<scalar>float|int|uint)")


def texel_format(element: str) -> int | None:
    """The internal format of a buffer texture of GLSL element type `element` (`vec4`,
    `uint`, `ivec2`), None for one a buffer texture cannot hold (bool, double, struct)."""
    match = _GLSL.fullmatch(element)
    if match is None:
        return None
    if match["scalar"]:
        return _FORMATS[match["scalar"], 1]
    kind = {"": "float", "i": "int", "u": "uint"}[match["prefix"]]
    return _FORMATS[kind, int(match["count"])]


@dataclass
class _Functions:  # GL 4.5's direct state access: no binding point is disturbed
    create_textures: Any
    delete_textures: Any
    texture_buffer: Any
    bind_texture_unit: Any
    bind_image_texture: Any
    program_uniform: Any


@functools.cache
def _functions() -> _Functions:
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    uint, pointer = ctypes.c_uint, ctypes.POINTER(ctypes.c_uint)

    def function(name: str, *arguments: Any) -> Any:
        address = egl.eglGetProcAddress(name.encode())
        if not address:
            raise HarnessError(f"the GL context has no {name}")
        return ctypes.CFUNCTYPE(None, *arguments)(address)

    return _Functions(
        function("glCreateTextures", uint, ctypes.c_int, pointer),
        function("glDeleteTextures", ctypes.c_int, pointer),
        function("glTextureBuffer", uint, uint, uint), function("glBindTextureUnit", uint, uint),
        function("glBindImageTexture", uint, uint, ctypes.c_int, ctypes.c_ubyte,
                 ctypes.c_int, uint, uint),
        function("glProgramUniform1i", uint, ctypes.c_int, ctypes.c_int))


class BufferTexture:
    """A buffer texture over a moderngl buffer, bound to a texture or an image unit."""

    def __init__(self, buffer: Any, texel: int) -> None:
        gl = _functions()
        self._name = ctypes.c_uint(0)
        gl.create_textures(_TEXTURE_BUFFER, 1, ctypes.byref(self._name))
        gl.texture_buffer(self._name.value, texel, buffer.glo)
        self._texel = texel

    def use(self, unit: int) -> None:
        """Bind to texture unit `unit` (a `samplerBuffer`)."""
        _functions().bind_texture_unit(unit, self._name.value)

    def bind_to_image(self, unit: int) -> None:
        """Bind to image unit `unit` (an `imageBuffer`), read and write."""
        _functions().bind_image_texture(unit, self._name.value, 0, 0, 0, _READ_WRITE,
                                        self._texel)

    def release(self) -> None:
        _functions().delete_textures(1, ctypes.byref(self._name))


def point_at(program: Any, uniform: Any, unit: int) -> None:
    """Set the `samplerBuffer` / `imageBuffer` uniform `uniform` of `program` to `unit`
    (moderngl's uniform setter does not know these types and writes another value)."""
    _functions().program_uniform(program.glo, uniform.location, unit)
