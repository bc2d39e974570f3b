"""Derived inputs (README "Derived inputs"): SUF_FUNC_INPUT / LIGHT_FUNC_INPUT fields the
frames compute only when read, and the forward pass's loop over every light.

The render tests have known answers: a plane seen from above, whose world position,
screen position and facing follow from the camera; a plane under a point light and a
directional light, whose colour is the Lambert sum with the documented attenuation.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

from shadergen.build.driver import generate
from shadergen.cli.main import main
from shadergen.codegen.passes import discover_passes
from shadergen.render.core.transforms import scene_camera
from shadergen.semantics.check import check

RIM = ROOT / "tests" / "surfaces" / "unity" / "rim_lambert.surf.hlsl"

PROBE = """
RenderType { opaque; twosided; };
ShaderConstant { float mode : ui_slider_0_4_Mode; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = 0;
    output.emission = mode < 0.5f ? input.worldPos + 2.0f
        : mode < 1.5f ? float3(input.screenPos.xy / input.screenPos.w, 0)
        : (input.isFrontFace ? float3(0, 1, 0) : float3(1, 0, 0));
    return output;
}
"""

CAMERA = {"position": [0.3, 3.0, -0.2], "target": [0.3, 0.0, 0.2], "fov": 40.0}


def _variants(path, passes=("forward", "gbuffer", "material"), keywords=None):
    found = discover_passes()
    variants, diagnostics = generate(path, [found[p] for p in passes], ["static"],
                                     targets=("hlsl", "glsl"), keywords=keywords)
    assert not [d for d in diagnostics if d.severity.value == "error"], diagnostics
    return {v.pass_name: v for v in variants}


def _interpolants(variant) -> list[str]:
    return [i["name"] for i in variant.reflection["interpolants"]]


def _code(variant, stage="pixel", language="hlsl") -> str:
    return next(s.text for s in variant.stages if s.stage == stage and s.language == language)


def test_derived_inputs_are_computed_only_where_read():
    plain = _variants(RIM)
    rim = _variants(RIM, keywords=("RIM_ON",))
    # the fade reads worldPos: an interpolant the vertex frame writes from vtxFunc's result
    assert _interpolants(plain["forward"]) == ["normal", "uv0", "worldPos"]
    assert "result.worldPos = shadergenClipToWorld(result.position);" in _code(
        plain["forward"], "vertex")
    # viewDir (the rim) is computed in the pixel frame, and only where RIM_ON keeps it
    assert "shadergenViewDirection" in _code(rim["forward"])
    assert "shadergenViewDirection" not in _code(plain["forward"])
    # the G-buffer consumes normal and glossiness: no world position, but the facing flip
    assert _interpolants(rim["gbuffer"]) == ["normal"]
    assert "bool frontFace : SV_IsFrontFace" in _code(rim["gbuffer"])
    assert "fragment.isFrontFace = gl_FrontFacing;" in _code(rim["gbuffer"], language="glsl")


def test_vertex_colour_and_reflection_vector_name_their_interpolants(tmp_path):
    surface = tmp_path / "refl.surf.hlsl"
    surface.write_text("""
RenderType { opaque; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.worldPos = float3(0, 0, 0);   // the user's own field of that name wins
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.diffuse = input.color.rgb + input.worldRefl + input.worldPos;
    return output;
}
""")
    material = _variants(surface, ("material",))["material"]
    assert _interpolants(material) == ["worldPos", "color", "shadergenWorldPos",
                                       "worldNormal"]
    vs = _code(material, "vertex")
    assert "result.color = vertex.color;" in vs
    assert "result.worldNormal = shadergenWorldNormal(vertex.normal);" in vs
    assert "fragment.worldRefl = shadergenReflection(fragment.shadergenWorldPos, " \
        "fragment.worldNormal);" in _code(material)
    assert {a["name"] for a in material.reflection["vertex_attributes"]} == {
        "position", "normal", "color"}


def test_per_light_inputs_belong_to_forward_lighting(tmp_path):
    surface = tmp_path / "lpp.surf.hlsl"
    surface.write_text(RIM.read_text().replace("lightFuncForward", "lightFuncLPP"))
    errors = [d for d in check(surface).diagnostics if d.severity.value == "error"]
    assert errors and all("is given per light, in lightFuncForward only" in d.message
                          for d in errors)
    assert {d.location.line for d in errors} == {
        n for n, line in enumerate(surface.read_text().splitlines(), 1)
        if "input.lightDir" in line or "input.lightColor" in line}


def _scene(tmp_path, body: str) -> str:
    camera = "\n".join(f"{k} = {v}" for k, v in CAMERA.items())
    (tmp_path / "scene.toml").write_text(
        f'renderer = "forward"\nambient = [0, 0, 0]\n[camera]\n{camera}\n{body}')
    return str(tmp_path / "scene.toml")


def _render(tmp_path, scene: str, name: str) -> np.ndarray:
    out = tmp_path / f"{name}.npy"
    assert main(["render", "forward", "--scene", scene, "-o", str(out), "--size", "32x32",
                 "-q"]) == 0
    return np.load(out)


def test_world_position_screen_position_and_facing_render_their_known_values(tmp_path):
    (tmp_path / "probe.surf.hlsl").write_text(PROBE)
    images = [_render(tmp_path, _scene(tmp_path, f"""
[[object]]
surface = "probe.surf.hlsl"
mesh = "static"
geometry = "plane"
scale = 2.0
constants = {{ mode = {mode} }}
"""), f"mode{mode}") for mode in range(3)]
    # each pixel centre's ray from the camera, meeting the plane y = 0
    camera = scene_camera(np.array(CAMERA["position"]), np.array(CAMERA["target"]),
                          CAMERA["fov"], 1.0, 0.1, 50.0)
    inverse = np.linalg.inv(camera.view_proj)
    u = (np.arange(32) + 0.5) / 32
    x, y = np.meshgrid(u * 2 - 1, 1 - u * 2)
    near = np.stack([x, y, np.zeros_like(x), np.ones_like(x)], -1) @ inverse
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], -1) @ inverse
    near, far = near[..., :3] / near[..., 3:], far[..., :3] / far[..., 3:]
    hit = near + (far - near) * (near[..., 1] / (near[..., 1] - far[..., 1]))[..., None]
    covered = (np.abs(hit[..., 0]) < 0.95) & (np.abs(hit[..., 2]) < 0.95)  # inside the plane
    assert covered.sum() > 400
    assert np.abs(images[0][covered] - (hit[covered] + 2.0)).max() < 2e-3
    screen = np.stack(np.meshgrid(u, u)[::1], -1)
    assert np.abs(images[1][..., :2][covered] - screen[covered]).max() < 1e-4
    assert np.all(images[2][covered] == (0.0, 1.0, 0.0))  # seen from its front


@pytest.mark.parametrize("keywords", ['[]', '["RIM_ON"]'])
def test_the_forward_pass_sums_every_light_with_attenuation(tmp_path, keywords):
    """Lambert from the port's lightFuncForward, once per light: a white plane at y = 1,
    a point light 2 above it (range 4: (1 - 2/4)^2 = 0.25) and a red sun straight down;
    the rim is 0 where the camera looks straight down."""
    scene = _scene(tmp_path, f"""
[[light]]
type = "point"
position = [0.3, 3.0, 0.2]
range = 4.0
color = [1, 1, 1]
[[light]]
type = "directional"
direction = [0, -1, 0]
color = [0.5, 0, 0]
[[object]]
surface = "{RIM.as_posix()}"
mesh = "static"
geometry = "plane"
position = [0, 1, 0]
scale = 4.0
keywords = {keywords}
textures = {{ mainTex = "white" }}
constants = {{ fadeHeight = 0.5, rimColor = [0, 0, 1], rimPower = 4 }}
""").replace("position = [0.3, 3.0, -0.2]", "position = [0.3, 5.0, 0.1999]")
    image = _render(tmp_path, scene, "lit")
    centre = image[15:17, 15:17].reshape(-1, 3).mean(axis=0)
    assert np.allclose(centre, (0.75, 0.25, 0.25), atol=5e-3), centre
    assert image[0, 0, 0] < 0.75 and image[0, 0, 1] < 0.25  # farther from the point light


def test_every_keyword_combination_of_the_port_matches_spirv_cross():
    """The derived inputs and the light loop mean the same in our GLSL and in SPIRV-Cross's
    translation of glslang's SPIR-V of our HLSL, in each of the port's four combinations."""
    from shadergen.render.crosscheck import crosscheck

    result, diagnostics = crosscheck([RIM], ["forward"], ["instanced"])
    assert not [d for d in diagnostics if d.severity.value == "error"]
    assert sorted(row.variant for row in result.rows) == sorted(
        f"rim_lambert{s}/forward.instanced" for s in ("", "+RIM_ON", "+VERTEX_COLOR",
                                                      "+RIM_ON+VERTEX_COLOR"))
    for row in result.rows:
        assert row.max_difference <= 1e-5 and row.covered > 100, row


def test_world_normal_compiles_for_every_mesh_type(tmp_path):
    """`shadergenWorldNormal` reads `worldInv`, which an instanced mesh derives into a
    static: the mesh's globals come before the engine's declarations, so every mesh type's
    variants pass glslang in both languages."""
    surface = tmp_path / "normal.surf.hlsl"
    surface.write_text("""RenderType { opaque; };
VTX_FUNC_OUTPUT vtxFunc(VTX_FUNC_INPUT input)
{
    VTX_FUNC_OUTPUT output;
    output.position = mul(float4(input.position, 1), worldViewProj);
    output.normal = input.normal;
    return output;
}
SUF_FUNC_OUTPUT sufFunc(SUF_FUNC_INPUT input)
{
    SUF_FUNC_OUTPUT output;
    output.normal = normalize(input.worldNormal);
    output.diffuse = float3(1, 1, 1);
    return output;
}
""")
    assert main(["build", str(surface), "-o", str(tmp_path / "out"), "-q", "--no-cache",
                 "--target", "all", "--pass", "gbuffer"]) == 0
    assert (tmp_path / "out" / "normal" / "gbuffer.instanced.vs.glsl").is_file()
