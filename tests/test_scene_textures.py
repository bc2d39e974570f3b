"""Scene textures of every dimension: cube maps (six faces or a panorama), arrays, 3D."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT
from PIL import Image

from shadergen.cli.main import main
from shadergen.render.core.scene_inputs import TextureData
from shadergen.render.core.scene_textures import (
    cube_directions,
    equirect_to_cube,
    fitted,
    scene_texture,
)

SURFACE = ROOT / "tests" / "surfaces" / "unity_reflection.surf.hlsl"


def _fail(message: str) -> Exception:
    return ValueError(message)


def _panorama(width: int = 64, height: int = 32) -> np.ndarray:
    """Top half red, bottom half blue; a green band around u = 0.5 (+z) in the top half."""
    image = np.zeros((height, width, 4), np.float32)
    image[..., 3] = 1
    image[: height // 2, :, 0] = 1
    image[height // 2:, :, 2] = 1
    image[: height // 2, width * 3 // 8: width * 5 // 8, 1] = 1
    return image


def test_cube_directions_follow_gl_face_order():
    d = cube_directions(4)
    centres = d[:, 1:3, 1:3].mean(axis=(1, 2))  # the middle of each face
    expected = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    assert np.allclose(centres / np.linalg.norm(centres, axis=-1, keepdims=True), expected)
    assert d[4, 0, 0, 1] > 0 and d[4, 0, -1, 0] > 0  # +z face: row 0 is up (+y), s grows +x


def test_a_panorama_becomes_a_cube_with_up_red_and_down_blue():
    faces = equirect_to_cube(_panorama(), size=8)
    assert faces.shape == (6, 8, 8, 4)
    assert np.all(faces[2][..., 0] == 1) and np.all(faces[3][..., 2] == 1)  # +y red, -y blue
    assert np.all(faces[4][:4, 2:6, 1] == 1)  # +z's upper middle is the green band
    assert not np.any(faces[5][..., 1])       # -z looks away from it


def test_table_forms_and_their_errors(tmp_path):
    Image.fromarray(np.full((4, 4, 4), 255, np.uint8)).save(tmp_path / "w.png")
    cube = scene_texture({"cube": ["white"] * 6}, "env", tmp_path, _fail)
    assert cube.type == "TextureCube" and cube.data.shape == (6, 64, 64, 4)
    assert scene_texture({"equirect": "noise"}, "env", tmp_path, _fail).type == "TextureCube"
    layers = scene_texture({"layers": ["white", "checker"]}, "t", tmp_path, _fail)
    assert layers.type == "Texture2DArray" and layers.data.shape == (2, 64, 64, 4)
    volume = scene_texture({"slices": ["w.png"] * 3}, "v", tmp_path, _fail)
    assert volume.type == "Texture3D" and volume.data.shape == (3, 4, 4, 4)
    for bad, fragment in [({"cube": ["white"] * 5}, "six images"),
                          ({"slices": ["white", "w.png"]}, "differ in size"),
                          ({"sphere": "white"}, "one of cube, equirect, layers, slices"),
                          ({"equirect": ["white"]}, "takes one image")]:
        with pytest.raises(ValueError, match=fragment):
            scene_texture(bad, "t", tmp_path, _fail)
    flat = TextureData("Texture2D", np.ones((4, 8, 4), np.float32))
    assert fitted(flat, "TextureCube").type == "TextureCube"
    assert fitted(flat, "Texture3D") is None


def _scene(tmp_path, textures: str) -> str:
    Image.fromarray((_panorama() * 255).astype(np.uint8)).save(tmp_path / "sky.png")
    (tmp_path / "scene.toml").write_text(f"""
renderer = "forward"
ambient = [0, 0, 0]
[camera]
position = [0, 0, -3]
target = [0, 0, 0]
fov = 40
[[object]]
surface = "{SURFACE.as_posix()}"
mesh = "static"
geometry = "sphere"
constants = {{ reflectivity = 1.0, baseColor = [0, 0, 0] }}
textures = {{ envCube = {textures} }}
""")
    return str(tmp_path / "scene.toml")


@pytest.mark.parametrize("textures", ['"sky.png"', '{ equirect = "sky.png" }'])
def test_a_bound_cube_map_renders_its_environment(tmp_path, textures):
    out = tmp_path / "x.png"
    assert main(["render", "forward", "--scene", _scene(tmp_path, textures), "-o", str(out),
                 "--size", "48x48", "-q"]) == 0
    image = np.asarray(Image.open(out).convert("RGB"), float)
    top, bottom = image[14, 24], image[34, 24]  # on the sphere, above and below its centre
    assert top[0] > 100 > top[2] and bottom[2] > 100 > bottom[0], (top, bottom)


def test_a_scene_texture_of_the_wrong_dimension_is_a_scene_error(tmp_path, capsys):
    scene = _scene(tmp_path, '{ layers = ["white", "white"] }')
    assert main(["render", "forward", "--scene", scene, "-o", str(tmp_path / "x.png"),
                 "-q"]) == 1
    err = capsys.readouterr().err
    assert "scene.toml:" in err and "texture 'envCube' of object0 is a TextureCube" in err
    assert not (tmp_path / "x.png").exists()
