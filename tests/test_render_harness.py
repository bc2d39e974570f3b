"""The headless render harness draws what HLSL semantics say, through both GLSL conventions.

Hand-written "ubo"-convention GLSL (cbuffer bytes in a std140 block of vec4
registers) checks that the harness uploads the exact fxc cbuffer layout and maps
render targets by location.  HLSL compiled by glslang and translated by
SPIRV-Cross to plain uniforms checks the "plain" path, and in particular the
matrix convention, against numpy and against the "ubo" path.  Real generated
variants (static, instanced, skinned, depth-only) must draw something finite and
the same thing twice.  Skipped where moderngl, an EGL GL 4.5 context, glslang or
spirv-cross is missing.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT
from golden_store import ProgramStore

from shadergen.render.core.constants import cbuffer_bytes
from shadergen.render.core.context import HarnessError, gl_context
from shadergen.render.core.draw import render
from shadergen.render.core.scene_inputs import Mesh, make_inputs
from shadergen.render.core.spirv_cross import spirv_cross_fixups
from shadergen.tools.glslang import find_tool

GENERATED = ROOT / "tests" / "golden" / "generated"
STORE = ProgramStore(ROOT / "tests" / "golden")
SPIRV_CROSS = shutil.which("spirv-cross")


@pytest.fixture(scope="module", autouse=True)
def _gl() -> None:
    gl_context()  # CI has Mesa's EGL and llvmpipe: failing to get a context is a failure


def _golden(name: str, tmp_path: Path) -> Path:
    """A golden generated shader (`seed/forward.static.vs.hlsl`) as a file under tmp_path."""
    text = STORE.text(name)
    assert text is not None, f"no golden {name}"
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def _spirv_cross_glsl(hlsl: Path, stage: str, tmp_path: Path) -> str:
    """HLSL -> glslang SPIR-V -> SPIRV-Cross GLSL 450 with cbuffers as plain uniforms."""
    assert SPIRV_CROSS is not None, "spirv-cross is not installed (apt-get install spirv-cross)"
    glslang = find_tool("glslangValidator")
    spv = tmp_path / f"{hlsl.name}.{stage}.spv"
    result = glslang.run(["-D", "-V", "-S", stage, "-e", "main", "-o", str(spv), str(hlsl)])
    assert result.returncode == 0, result.stdout.decode()
    return subprocess.run([SPIRV_CROSS, "--version", "450", "--no-es",
                           "--glsl-emit-ubo-as-plain-uniforms", str(spv)],
                          capture_output=True, text=True, check=True).stdout


def _fullscreen_triangle() -> Mesh:
    position = np.array([[-1, -1, 0.5], [3, -1, 0.5], [-1, 3, 0.5]], dtype=np.float32)
    return Mesh({"position": position}, {}, np.array([0, 1, 2], dtype=np.uint32), 1)


def _member(name: str, type_: str, offset: int, row_major: bool = False,
            array_stride: int | None = None) -> dict:
    return {"name": name, "type": type_, "offset": offset, "row_major": row_major,
            "array_stride": array_stride, "used": True}


POSITION = {"name": "position", "semantic": "POSITION", "type": "float3",
            "format": "R32G32B32_FLOAT", "location": 0, "rate": "vertex"}

# ------------------------------------------------------------------ "ubo": bytes and locations

UBO_REFLECTION = {
    "vertex_attributes": [POSITION],
    "render_targets": [{"name": "first", "semantic": "SV_Target0", "type": "float4"},
                       {"name": "second", "semantic": "SV_Target1", "type": "float4"}],
    "constant_buffers": [
        {"name": "PerObject", "register": "b1", "slot": 1, "size": 64, "registers": 4,
         "members": [_member("worldViewProj", "float4x4", 0)]},
        {"name": "Material", "register": "b2", "slot": 2, "size": 16, "registers": 1,
         "members": [_member("opacity", "float", 0), _member("tint", "float3", 4)]},
    ],
    "textures": [], "samplers": [],
}

UBO_VS = """#version 450 core
layout(std140, binding = 1) uniform PerObject { vec4 perObject[4]; };
layout(location = 0) in vec3 position;
void main()
{
    vec4 p = vec4(position, 1.0);
    // mul(p, worldViewProj), column_major: register j holds HLSL column j
    gl_Position = vec4(dot(p, perObject[0]), dot(p, perObject[1]),
                       dot(p, perObject[2]), dot(p, perObject[3]));
}
"""

UBO_PS = """#version 450 core
layout(std140, binding = 2) uniform Material { vec4 material[1]; };
layout(location = 1) out vec4 second;
layout(location = 0) out vec4 first;
void main()
{
    first = vec4(material[0].yzw, material[0].x);   // tint at offset 4, opacity at 0
    second = vec4(1.0, 2.0, 3.0, 4.0);
}
"""


def test_ubo_constants_at_hlsl_offsets_and_targets_by_location():
    inputs = make_inputs(UBO_REFLECTION, seed=7, size=(32, 24))
    result = render({"vertex": UBO_VS, "pixel": UBO_PS}, UBO_REFLECTION, inputs)
    first, second = result.targets["first"], result.targets["second"]
    assert first.shape == (24, 32, 4) and first.dtype == np.float32
    covered = result.depth < 1.0
    assert 0.4 < covered.mean() < 1.0      # the grid is on screen and does not fill it
    expected = np.append(inputs.constants["tint"], inputs.constants["opacity"])
    np.testing.assert_allclose(first[covered], np.broadcast_to(expected, (covered.sum(), 4)),
                               atol=1e-6)
    assert (first[~covered] == 0).all()
    assert (second[covered] == [1, 2, 3, 4]).all()
    assert result.renderer
    assert result.version.startswith("4.")


def test_cbuffer_bytes_follow_fxc_layout():
    cbuffer = {"name": "C", "registers": 7, "members": [
        _member("m", "float2x3", 0),                       # column_major: 3 registers of 2
        _member("r", "float2x3", 48, row_major=True),      # row_major: 2 registers of 3
        _member("flag", "bool", 76), _member("list", "uint2[2]", 80, array_stride=16)]}
    m = np.arange(6, dtype=np.float32).reshape(2, 3)
    constants = {"m": m, "r": m + 10, "flag": np.uint32(1),
                 "list": np.array([[1, 2], [3, 4]], dtype=np.uint32)}
    raw = cbuffer_bytes(cbuffer, constants)
    floats = np.frombuffer(raw, dtype="<f4").reshape(7, 4)
    uints = np.frombuffer(raw, dtype="<u4").reshape(7, 4)
    np.testing.assert_array_equal(floats[0:3, :2], m.T)
    np.testing.assert_array_equal(floats[3:5, :3], m + 10)
    assert uints[4, 3] == 1
    np.testing.assert_array_equal(uints[5:7, :2], [[1, 2], [3, 4]])
    assert len(raw) == 112 and uints[5:7, 2:].tolist() == [[0, 0], [0, 0]]
    # the second array element is register 6: outside a 6-register cbuffer
    with pytest.raises(HarnessError, match="outside"):
        cbuffer_bytes(cbuffer | {"registers": 6}, constants)


# ------------------------------------------------------------------ matrices: "plain" vs "ubo"

MATRIX_HLSL = """
cbuffer C : register(b2)
{
    float a : packoffset(c0);
    float3 v : packoffset(c0.y);
    float4x4 M : packoffset(c1);
    row_major float3x3 R : packoffset(c5);
    float3x4 N : packoffset(c8);
    row_major float2x3 Q : packoffset(c12);
    float2 arr[3] : packoffset(c14);
    bool flag : packoffset(c16.z);
    int k : packoffset(c16.w);
};
struct O { float4 c0 : SV_Target0; float4 c1 : SV_Target1; float4 c2 : SV_Target2;
           float4 c3 : SV_Target3; float4 c4 : SV_Target4; float4 c5 : SV_Target5; };
O main(float4 pos : SV_Position)
{
    O o;
    o.c0 = mul(float4(1, 2, 3, 4), M);
    o.c1 = float4(mul(float3(1, 2, 3), R), a);
    o.c2 = mul(float3(1, 2, 3), N);
    o.c3 = float4(mul(float2(1, 2), Q), flag ? 1.0f : -1.0f);
    o.c4 = float4(v, arr[0].x + 10 * arr[1].y + 100 * arr[2].x);
    o.c5 = float4((float)k, M[1][2], N[2][3], R[0][1]);
    return o;
}
"""

MATRIX_UBO_PS = """#version 450 core
layout(std140, binding = 2) uniform C { vec4 d[17]; };
layout(location = 0) out vec4 c0;
layout(location = 1) out vec4 c1;
layout(location = 2) out vec4 c2;
layout(location = 3) out vec4 c3;
layout(location = 4) out vec4 c4;
layout(location = 5) out vec4 c5;
void main()
{
    vec4 x4 = vec4(1.0, 2.0, 3.0, 4.0);
    vec3 x3 = vec3(1.0, 2.0, 3.0);
    c0 = vec4(dot(x4, d[1]), dot(x4, d[2]), dot(x4, d[3]), dot(x4, d[4]));  // columns
    c1 = vec4(x3.x * d[5].xyz + x3.y * d[6].xyz + x3.z * d[7].xyz, d[0].x);  // rows
    c2 = vec4(dot(x3, d[8].xyz), dot(x3, d[9].xyz), dot(x3, d[10].xyz), dot(x3, d[11].xyz));
    c3 = vec4(d[12].xyz + 2.0 * d[13].xyz, floatBitsToUint(d[16].z) != 0u ? 1.0 : -1.0);
    c4 = vec4(d[0].yzw, d[14].x + 10.0 * d[15].y + 100.0 * d[16].x);
    c5 = vec4(float(floatBitsToInt(d[16].w)), d[3].y, d[11].z, d[5].y);
}
"""

FULLSCREEN_VS = """#version 450 core
layout(location = 0) in vec3 p;
void main() { gl_Position = vec4(p, 1.0); }
"""

MATRIX_REFLECTION = {
    "vertex_attributes": [POSITION],
    "render_targets": [{"name": f"c{i}", "semantic": f"SV_Target{i}", "type": "float4"}
                       for i in range(6)],
    "constant_buffers": [{"name": "C", "register": "b2", "slot": 2, "size": 272,
                          "registers": 17, "members": [
        _member("a", "float", 0), _member("v", "float3", 4), _member("M", "float4x4", 16),
        _member("R", "float3x3", 80, row_major=True), _member("N", "float3x4", 128),
        _member("Q", "float2x3", 192, row_major=True),
        _member("arr", "float2[3]", 224, array_stride=16), _member("flag", "bool", 264),
        _member("k", "int", 268)]}],
    "textures": [], "samplers": [],
}


def test_matrix_conventions_plain_and_ubo_match_hlsl(tmp_path):
    hlsl = tmp_path / "matrices.hlsl"
    hlsl.write_text(MATRIX_HLSL, encoding="utf-8")
    plain_ps = _spirv_cross_glsl(hlsl, "frag", tmp_path)
    assert "mat3x4" in plain_ps and "mat2x3" in plain_ps   # HLSL floatRxC -> GLSL matRxC
    inputs = make_inputs(MATRIX_REFLECTION, seed=3, size=(4, 4))
    inputs.mesh = _fullscreen_triangle()
    inputs.constants["flag"] = np.uint32(1)
    inputs.constants["k"] = np.int32(-3)
    c = {name: value.astype(np.float64) for name, value in inputs.constants.items()}
    x2, x3, x4 = np.array([1.0, 2]), np.array([1.0, 2, 3]), np.array([1.0, 2, 3, 4])
    expected = [x4 @ c["M"], np.append(x3 @ c["R"], c["a"]), x3 @ c["N"],
                np.append(x2 @ c["Q"], 1.0),
                np.append(c["v"], c["arr"][0, 0] + 10 * c["arr"][1, 1] + 100 * c["arr"][2, 0]),
                [-3.0, c["M"][1, 2], c["N"][2, 3], c["R"][0, 1]]]
    results = {interface: render({"vertex": FULLSCREEN_VS, "pixel": ps}, MATRIX_REFLECTION,
                                 inputs, interface=interface)
               for interface, ps in (("plain", plain_ps), ("ubo", MATRIX_UBO_PS))}
    for interface, result in results.items():
        for index, value in enumerate(expected):
            image = result.targets[f"c{index}"]
            np.testing.assert_allclose(image, np.broadcast_to(value, image.shape), atol=1e-5,
                                       err_msg=f"{interface}: SV_Target{index}")


# ------------------------------------------------------------------ real generated variants

def _variant(key: str, tmp_path: Path) -> tuple[str, str | None, dict]:
    reflection = json.loads((GENERATED / f"{key}.json").read_text(encoding="utf-8"))
    vs = _spirv_cross_glsl(_golden(f"{key}.vs.hlsl", tmp_path), "vert", tmp_path)
    has_ps = STORE.text(f"{key}.ps.hlsl") is not None
    ps = (_spirv_cross_glsl(_golden(f"{key}.ps.hlsl", tmp_path), "frag", tmp_path) if has_ps
          else None)
    return vs, ps, reflection


@pytest.mark.parametrize("key", ["seed/forward.static", "kitchen_sink/material.instanced",
                                 "seed/gbuffer.skinned"])
def test_generated_variant_renders_deterministically(key, tmp_path):
    vs, ps, reflection = _variant(key, tmp_path)
    stages = {"vertex": vs, "pixel": ps}
    first = render(stages, reflection, make_inputs(reflection, seed=1), interface="plain")
    again = render(stages, reflection, make_inputs(reflection, seed=1), interface="plain")
    other = render(stages, reflection, make_inputs(reflection, seed=2), interface="plain")
    (name, image), = first.targets.items()
    assert image.shape == (64, 64, 4)
    assert np.isfinite(image).all()
    covered = np.abs(image).sum(axis=-1) > 0
    assert 0.3 < covered.mean() < 1.0
    assert np.unique(image[covered].round(4), axis=0).shape[0] > 100   # not a flat colour
    np.testing.assert_array_equal(image, again.targets[name])
    np.testing.assert_array_equal(first.depth, again.depth)
    assert not np.array_equal(image, other.targets[name])


def test_instances_are_all_drawn(tmp_path):
    vs, ps, reflection = _variant("seed/forward.instanced", tmp_path)
    inputs = make_inputs(reflection, seed=4)
    assert inputs.mesh.instance_count == 3
    all_three = render({"vertex": vs, "pixel": ps}, reflection, inputs, interface="plain")
    inputs.mesh.instance_count = 1
    just_one = render({"vertex": vs, "pixel": ps}, reflection, inputs, interface="plain")
    one, three = just_one.depth < 1, all_three.depth < 1
    assert (three >= one).all() and three.sum() > one.sum() + 100
    assert (all_three.depth <= just_one.depth).all()


def test_depth_only_variant(tmp_path):
    reflection = json.loads((GENERATED / "seed/depth.static.json").read_text(encoding="utf-8"))
    vs = _spirv_cross_glsl(_golden("seed/depth.static.vs.hlsl", tmp_path), "vert", tmp_path)
    result = render({"vertex": vs}, reflection, make_inputs(reflection, seed=1),
                    interface="plain")
    depth = result.targets["depth"]
    assert depth.shape == (64, 64) and set(result.targets) == {"depth"}
    covered = depth < 1
    assert 0.3 < covered.mean() < 1.0
    assert (depth[covered] > 0.5).all()       # D3D clip z in [0, 1] -> GL depth in [0.5, 1]
    assert np.ptp(depth[covered]) > 1e-4       # the grid is not flat in depth


@pytest.mark.parametrize("key", ["seed/forward.static", "kitchen_sink/material.static",
                                 "helpers_loops/forward.static", "tricky_flow/depth.skinned"])
def test_shadergen_glsl_matches_spirv_cross(key, tmp_path):
    """The harness's purpose: shadergen's GLSL ("ubo") and SPIRV-Cross's ("plain") agree.

    kitchen_sink's material pass reads its light buffer at SV_Position, so it only
    agrees with gl_FragCoord's origin in the upper left in both; helpers_loops reads
    a texture with Load (`<texture>_texel`); tricky_flow's depth pass discards.
    """
    ours = {stage: STORE.text(f"{key}.{stage}.glsl") for stage in ("vs", "ps")}
    assert ours["vs"] is not None, f"no generated GLSL for {key}"
    vs, ps, reflection = _variant(key, tmp_path)
    inputs = make_inputs(reflection, seed=1)
    plain = render({"vertex": vs, "pixel": ps}, reflection, inputs, interface="plain")
    ubo = render({"vertex": ours["vs"], "pixel": ours["ps"]}, reflection, inputs,
                 interface="ubo")
    assert plain.targets.keys() == ubo.targets.keys()
    for name, image in plain.targets.items():
        assert (plain.depth < 1).mean() > 0.3
        np.testing.assert_allclose(ubo.targets[name], image, atol=1e-5, err_msg=name)
    np.testing.assert_allclose(ubo.depth, plain.depth, atol=1e-6)


def test_spirv_cross_fixups():
    ps = ("#version 450\n#extension GL_EXT_control_flow_attributes : require\n\n"
          "struct Material { float x; };\nuniform Material _45;\n"
          "layout(location = 0) out vec4 o;\n"
          "void main() { o = vec4(gl_FragCoord.y * _45.x); }\n")
    vs = "#version 450\nstruct Material { vec4 y; };\nuniform Material _45;\nvoid main() {}\n"
    fixed = spirv_cross_fixups({"vertex": vs, "pixel": ps})
    fixed_vs, fixed_ps = fixed["vertex"], fixed["pixel"]
    assert "uniform Material _45_vs;" in fixed_vs
    assert "_45_ps.x" in fixed_ps and "_45;" not in fixed_ps
    lines = fixed_ps.splitlines()
    assert lines.index("layout(origin_upper_left) in vec4 gl_FragCoord;") == 3   # after #extension
    assert spirv_cross_fixups(fixed) == fixed   # idempotent


# ------------------------------------------------------------------ inputs and mismatches

def test_inputs_are_deterministic_and_sane():
    reflection = json.loads((GENERATED / "seed/gbuffer.skinned.json").read_text(encoding="utf-8"))
    a, b = make_inputs(reflection, seed=5), make_inputs(reflection, seed=5)
    for name, value in a.constants.items():
        np.testing.assert_array_equal(value, b.constants[name])
    for name, value in a.mesh.vertex.items():
        np.testing.assert_array_equal(value, b.mesh.vertex[name])
    c = a.constants
    np.testing.assert_allclose(c["worldInv"] @ c["world"], np.eye(4), atol=1e-5)
    palette = c["bonePalette"]
    assert palette.shape == (64, 4, 4)
    np.testing.assert_allclose(palette[:, :, 3], np.tile([0, 0, 0, 1], (64, 1)), atol=1e-7)
    assert np.abs(palette[:, :3, :3] - np.eye(3)).max() < 0.3
    weights, indices = a.mesh.vertex["boneWeights"], a.mesh.vertex["boneIndices"]
    np.testing.assert_allclose(weights.sum(axis=1), 1, atol=1e-6)
    assert indices.dtype == np.uint32 and indices.max() < 64
    assert a.mesh.indices.size == 8 * 8 * 6


def test_mismatched_program_is_reported():
    inputs = make_inputs(UBO_REFLECTION, seed=1, size=(8, 8))
    stray_attribute = UBO_VS.replace("layout(location = 0) in vec3 position;",
                                     "layout(location = 3) in vec3 position;")
    with pytest.raises(HarnessError, match="location 3"):
        render({"vertex": stray_attribute, "pixel": UBO_PS}, UBO_REFLECTION, inputs)
    stray_uniform = FULLSCREEN_VS.replace("void main() { gl_Position = vec4(p, 1.0); }",
                                          "uniform float _9_x;\n"
                                          "void main() { gl_Position = vec4(p, _9_x); }")
    reflection = dict(UBO_REFLECTION, render_targets=[])
    with pytest.raises(HarnessError, match="plain uniforms"):
        render({"vertex": stray_uniform}, reflection, inputs)
    with pytest.raises(HarnessError, match="not a reflected cbuffer member"):
        render({"vertex": stray_uniform}, reflection, inputs, interface="plain")


# ------------------------------------------------------------------ sampler states

def _sampler_entry(name: str, slot: int) -> dict:
    from shadergen.codegen.sampler_states import sampler_state
    return {"name": name, "kind": "sampler", "type": "SamplerState", "register": f"s{slot}",
            "slot": slot, "stages": ["pixel"], "state": sampler_state(name)}


STATE_PS = """#version 450 core
uniform sampler2D tex_samplerPoint;
uniform sampler2D tex_samplerPointClamp;
uniform sampler2DShadow depth_samplerShadow;
layout(location = 0) out vec4 first;
layout(location = 1) out vec4 second;
void main()
{
    first = vec4(texture(tex_samplerPoint, vec2(1.3, 0.5)).rg,
                 texture(tex_samplerPointClamp, vec2(1.3, 0.5)).rg);
    second = vec4(texture(depth_samplerShadow, vec3(0.5, 0.5, 0.4)),
                  texture(depth_samplerShadow, vec3(0.5, 0.5, 0.6)), 0.0, 1.0);
}
"""


def test_samplers_follow_the_reflected_state():
    """Wrap against clamp on one texture, and a comparison sampler on a depth map."""
    from shadergen.render.core.scene_inputs import TextureData
    reflection = {**UBO_REFLECTION, "constant_buffers": UBO_REFLECTION["constant_buffers"][:1],
                  "textures": [{"name": "tex", "type": "Texture2D"},
                               {"name": "depth", "type": "Texture2D"}],
                  "samplers": [_sampler_entry("samplerPoint", 1),
                               _sampler_entry("samplerPointClamp", 3),
                               _sampler_entry("samplerShadow", 4)]}
    inputs = make_inputs(reflection, seed=1, size=(8, 8))
    inputs.textures["tex"] = TextureData("Texture2D", np.array(
        [[[1, 0, 0, 1], [0, 1, 0, 1]]], np.float32))       # red | green
    inputs.textures["depth"] = TextureData("Texture2D", np.full((4, 4, 4), 0.5, np.float32))
    result = render({"vertex": UBO_VS, "pixel": STATE_PS}, reflection, inputs)
    covered = result.depth < 1.0
    wrapped_and_clamped = result.targets["first"][covered]
    assert np.allclose(wrapped_and_clamped, [1, 0, 0, 1])  # wrap: u 0.3 red; clamp: edge green
    compared = result.targets["second"][covered]
    assert np.allclose(compared[:, :2], [1, 0])            # 0.4 <= 0.5 passes, 0.6 does not
