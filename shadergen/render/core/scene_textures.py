"""A scene's texture values as texel arrays of the type the shader declares.

A value is a 2D image — a procedural name or a PNG path — or a table naming the
images of a texture with several: `{ cube = [+x, -x, +y, -y, +z, -z] }` (six
faces, GL order), `{ equirect = IMAGE }` (a latitude-longitude panorama made
into a cube), `{ layers = [...] }` (a Texture2DArray), `{ slices = [...] }` (a
Texture3D, first slice at w = 0). A plain image bound to a `TextureCube` is read
as an equirectangular panorama. Panorama convention: the top row looks straight
up (+y), the centre column along +z, u grows toward +x.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from pathlib import Path

import numpy as np

from shadergen.render.core.scene_inputs import TextureData

PROCEDURAL_TEXTURES = ("checker", "noise", "white", "flat-normal")
TABLE_FORMS = {"cube": "TextureCube", "equirect": "TextureCube", "layers": "Texture2DArray",
               "slices": "Texture3D"}
_SIZE = 64
_CUBE_SIZE = 32


def procedural(value: str, name: str) -> np.ndarray | None:
    """The (h, w, 4) texels of a procedural image, None for another name."""
    if value == "checker":
        u, v = np.meshgrid(np.arange(_SIZE), np.arange(_SIZE))
        on = ((u // 8 + v // 8) % 2).astype(np.float32)
        return np.stack([0.25 + 0.6 * on] * 3 + [np.ones_like(on)], axis=-1)
    if value == "noise":
        rng = np.random.default_rng(zlib.crc32(name.encode()))  # not hash(): salted per run
        grey = rng.uniform(0.4, 1.0, (_SIZE, _SIZE)).astype(np.float32)
        return np.stack([grey] * 3 + [np.ones_like(grey)], axis=-1)
    if value == "white":
        return np.ones((_SIZE, _SIZE, 4), np.float32)
    if value == "flat-normal":
        texels = np.ones((_SIZE, _SIZE, 4), np.float32)
        texels[..., :3] = (0.5, 0.5, 1.0)
        return texels
    return None


def scene_texture(value, name: str, base: Path,
                  fail: Callable[[str], Exception]) -> TextureData:
    """A scene's texture value; `fail(message)` makes the diagnostic for a bad one."""
    if isinstance(value, str):
        return TextureData("Texture2D", _image(value, name, base, fail))
    if not isinstance(value, dict) or len(value) != 1 or next(iter(value)) not in TABLE_FORMS:
        raise fail(f"texture '{name}' must be a procedural name or a PNG path, or a table "
                   f"with one of {', '.join(TABLE_FORMS)}")
    form, images = next(iter(value.items()))
    if form == "equirect":
        if not isinstance(images, str):
            raise fail(f"texture '{name}': 'equirect' takes one image")
        return TextureData("TextureCube", equirect_to_cube(_image(images, name, base, fail)))
    count = {"cube": 6}.get(form)
    if not isinstance(images, list) or not images or not all(isinstance(i, str) for i in images)\
            or (count is not None and len(images) != count):
        wanted = "six images (+x, -x, +y, -y, +z, -z)" if count else "a list of images"
        raise fail(f"texture '{name}': '{form}' takes {wanted}")
    texels = [_image(i, name, base, fail) for i in images]
    if len({t.shape for t in texels}) != 1:
        raise fail(f"texture '{name}': the images of '{form}' differ in size")
    if form == "cube" and texels[0].shape[0] != texels[0].shape[1]:
        raise fail(f"texture '{name}': cube faces must be square")
    return TextureData(TABLE_FORMS[form], np.ascontiguousarray(np.stack(texels), np.float32))


def fitted(texture: TextureData, kind: str) -> TextureData | None:
    """`texture` as the shader's `kind` (a 2D image for a cube: a panorama), or None."""
    if texture.type == kind:
        return texture
    if texture.type == "Texture2D" and kind == "TextureCube":
        return TextureData(kind, equirect_to_cube(texture.data))
    return None


def _image(value: str, name: str, base: Path, fail: Callable[[str], Exception]) -> np.ndarray:
    texels = procedural(value, name)
    if texels is not None:
        return texels
    png = base / value
    if not png.is_file():
        raise fail(f"texture '{name}': '{value}' is neither procedural "
                   f"({', '.join(PROCEDURAL_TEXTURES)}) nor an existing file")
    from PIL import Image

    return np.asarray(Image.open(png).convert("RGBA"), np.float32) / 255.0


def cube_directions(size: int) -> np.ndarray:
    """(6, size, size, 3) unit directions through each face texel's centre, GL face order
    (+x -x +y -y +z -z), row r at t = (r + 0.5) / size, column c at s likewise."""
    a = (np.arange(size) + 0.5) / size * 2 - 1
    s, t = np.meshgrid(a, a)  # s along columns, t along rows
    one = np.ones_like(s)
    faces = [(one, -t, -s), (-one, -t, s), (s, one, t), (s, -one, -t), (s, -t, one),
             (-s, -t, -one)]
    d = np.stack([np.stack(f, axis=-1) for f in faces])
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def equirect_to_cube(image: np.ndarray, size: int = _CUBE_SIZE) -> np.ndarray:
    """Six (size, size, 4) faces sampled (nearest) from a latitude-longitude image."""
    height, width = image.shape[:2]
    d = cube_directions(size)
    u = np.arctan2(d[..., 0], d[..., 2]) / (2 * np.pi) + 0.5
    v = np.arccos(np.clip(d[..., 1], -1.0, 1.0)) / np.pi
    columns = np.clip((u * width).astype(int), 0, width - 1)
    rows = np.clip((v * height).astype(int), 0, height - 1)
    return np.ascontiguousarray(image[rows, columns], np.float32)
