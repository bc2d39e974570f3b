"""A surface's own sampler state from its FX block (README "Samplers"): reflected as
`samplers[].state`, checked, and honoured by the render harness."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from shadergen.cli.main import main
from shadergen.semantics.check import check

SURFACE = """RenderType { opaque; };
TextureResource { Texture2D detailTex; };
SamplerState detailSampler { STATE };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.uv = input.uv0 * 2.0f - 0.25f;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = 0;
    output.emission = detailTex.Sample(detailSampler, input.uv).rgb;
    return output;
}
"""
POINT_CLAMP = "Filter = MIN_MAG_MIP_POINT; AddressU = Clamp; AddressV = Clamp;"


def _surface(tmp_path, state: str):
    path = tmp_path / "detail.surf.hlsl"
    path.write_text(SURFACE.replace("STATE", state))
    return path


@pytest.mark.parametrize("state, message", [
    ("AddressU = Mirror;", "address mode 'Mirror' of sampler 'detailSampler': shadergen's "
                           "sampler states have Wrap and Clamp"),
    ("AddressU = Clamp; AddressV = Wrap;", "addresses its axes differently"),
    ("Filter = COMPARISON_MIN_MAG_MIP_LINEAR;", "declare 'detailSampler' as "
                                               "SamplerComparisonState"),
    ("Fliter = MIN_MAG_MIP_POINT;", "unknown sampler state 'Fliter'"),
])
def test_what_the_state_cannot_say_is_an_error(tmp_path, state, message):
    errors = check(_surface(tmp_path, state)).errors
    assert len(errors) == 1 and message in errors[0].message
    assert errors[0].location.line == 3


def test_the_block_is_reflected_and_the_harness_samples_with_it(tmp_path):
    surface = _surface(tmp_path, POINT_CLAMP + " MaxAnisotropy = 4;")
    warnings = [d.message for d in check(surface).diagnostics]
    assert warnings == ["'MaxAnisotropy' of sampler 'detailSampler' is not part of "
                        "shadergen's sampler state (filter, address, comparison): the "
                        "reflection leaves it out"]
    out = tmp_path / "out"
    assert main(["build", str(surface), "--pass", "forward", "--mesh", "static", "-o",
                 str(out), "-q"]) == 0
    sampler = json.loads((out / "detail" / "forward.static.json").read_text())["samplers"][0]
    assert sampler["state"] == {"filter": "point", "address": "clamp", "comparison": None}
    Image.fromarray(np.array([[[255, 0, 0, 255], [0, 255, 0, 255]]], np.uint8)).save(
        tmp_path / "two.png")
    (tmp_path / "scene.toml").write_text(f"""renderer = "forward"
ambient = [0, 0, 0]
[camera]
position = [0, 3, 0]
target = [0, 0, 0]
fov = 40
[[object]]
surface = "{surface.as_posix()}"
mesh = "static"
geometry = "plane"
scale = 2.0
textures = {{ detailTex = "two.png" }}
""")
    image_path = tmp_path / "x.npy"
    assert main(["render", "forward", "--scene", str(tmp_path / "scene.toml"), "-o",
                 str(image_path), "--size", "48x48", "-q"]) == 0
    image = np.load(image_path)
    red, green = image[..., 0] > 0, image[..., 1] > 0
    assert not np.any(red & green)  # point filtering: no blend of the two texels
    # u = 2 uv0 - 0.25 clamped: texel 0 for u < 0.5 (3/8 of the plane), texel 1 beyond;
    # wrapping would split it half and half
    assert green.sum() / (red.sum() + green.sum()) == pytest.approx(0.625, abs=0.04)
