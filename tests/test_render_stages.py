"""The render core draws programs with geometry and tessellation stages (hand-written GLSL).

Stages are keyed by the stage table's names (codegen/stages.py) and reach moderngl
through each stage's `harness` slot; a program with a domain stage draws GL_PATCHES.
"""

from __future__ import annotations

import numpy as np
import pytest

from shadergen.render.core.context import HarnessError, gl_context
from shadergen.render.core.draw import DrawState, render
from shadergen.render.core.scene_inputs import Inputs, Mesh

SIZE = 64
REFLECTION = {
    "vertex_attributes": [{"name": "position", "semantic": "POSITION", "type": "float3",
                           "format": "R32G32B32_FLOAT", "location": 0, "rate": "vertex"}],
    "render_targets": [{"name": "color", "semantic": "SV_Target0", "type": "float4"}],
    "constant_buffers": [], "textures": [], "samplers": [],
}

VS = """#version 450 core
layout(location = 0) in vec3 position;
void main() { gl_Position = vec4(position, 1.0); }
"""

PS = """#version 450 core
layout(location = 0) in vec4 color;
layout(location = 0) out vec4 target;
void main() { target = color; }
"""

GS = """#version 450 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 6) out;
layout(location = 0) out vec4 color;
void main()
{
    for (int copy = 0; copy < 2; ++copy) {   // the triangle, and a green copy one unit right
        for (int i = 0; i < 3; ++i) {
            gl_Position = gl_in[i].gl_Position + vec4(float(copy), 0.0, 0.0, 0.0);
            color = copy == 0 ? vec4(1.0, 0.0, 0.0, 1.0) : vec4(0.0, 1.0, 0.0, 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
"""

HS = """#version 450 core
layout(vertices = 4) out;
void main()
{
    gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
    if (gl_InvocationID == 0) {
        gl_TessLevelOuter[0] = LEVEL; gl_TessLevelOuter[1] = LEVEL;
        gl_TessLevelOuter[2] = LEVEL; gl_TessLevelOuter[3] = LEVEL;
        gl_TessLevelInner[0] = LEVEL; gl_TessLevelInner[1] = LEVEL;
    }
}
"""

DS = """#version 450 core
layout(quads, equal_spacing, ccw) in;
layout(location = 0) out vec4 color;
void main()
{
    vec2 uv = gl_TessCoord.xy;
    vec4 bottom = mix(gl_in[0].gl_Position, gl_in[1].gl_Position, uv.x);
    vec4 top = mix(gl_in[3].gl_Position, gl_in[2].gl_Position, uv.x);
    vec4 p = mix(bottom, top, uv.y);
    p.y += uv.y * 0.5 * sin(3.14159265 * uv.x);   // a curved top edge: only subdivision bends it
    gl_Position = p;
    color = vec4(uv, 0.0, 1.0);
}
"""

PS_NO_INPUT = """#version 450 core
layout(location = 0) out vec4 target;
void main() { target = vec4(1.0); }
"""


@pytest.fixture(scope="module", autouse=True)
def _gl() -> None:
    gl_context()


def _inputs(positions, indices) -> Inputs:
    mesh = Mesh({"position": np.asarray(positions, np.float32)}, {},
                np.asarray(indices, np.uint32), 1)
    return Inputs({}, {}, mesh, (SIZE, SIZE), 0)


def test_a_geometry_stage_emits_what_the_vertex_stage_does_not_draw():
    inputs = _inputs([[-0.9, -0.5, 0.5], [-0.1, -0.5, 0.5], [-0.5, 0.5, 0.5]], [0, 1, 2])
    image = render({"vertex": VS, "geometry": GS, "pixel": PS}, REFLECTION,
                   inputs).targets["color"]
    covered = image[..., 3] > 0
    left, right = covered[:, :SIZE // 2], covered[:, SIZE // 2:]
    assert left.sum() > 100
    np.testing.assert_array_equal(left, right)   # one NDC unit = SIZE / 2 pixels
    assert (image[:, :SIZE // 2][left] == [1, 0, 0, 1]).all()
    assert (image[:, SIZE // 2:][right] == [0, 1, 0, 1]).all()


def _patch_image(level: int) -> np.ndarray:
    inputs = _inputs([[-0.8, -0.8, 0.5], [0.8, -0.8, 0.5], [0.8, 0.0, 0.5], [-0.8, 0.0, 0.5]],
                     [0, 1, 2, 3])
    stages = {"vertex": VS, "hull": HS.replace("LEVEL", f"{level}.0"), "domain": DS,
              "pixel": PS}
    return render(stages, REFLECTION, inputs, state=DrawState(patch_vertices=4)
                  ).targets["color"]


def _top_edge_error(image: np.ndarray) -> float:
    """Largest distance, in pixels, between each column's coverage and the curved edge."""
    worst = 0.0
    for column in range(SIZE):
        x = (column + 0.5) / SIZE * 2 - 1
        if abs(x) > 0.75:
            continue
        expected_top = 0.5 * np.sin(np.pi * (x + 0.8) / 1.6)          # NDC y of the edge
        expected_rows = (expected_top + 0.8) / 2 * SIZE               # covered pixels
        worst = max(worst, abs((image[:, column, 3] > 0).sum() - expected_rows))
    return worst


def test_a_tessellated_patch_follows_its_domain_shader():
    fine = _patch_image(16)
    assert _top_edge_error(fine) <= 1.0
    u = fine[..., 0][fine[..., 3] > 0]
    assert u.min() < 0.05 and u.max() > 0.95      # gl_TessCoord spans the patch
    assert _top_edge_error(_patch_image(1)) > 8   # one quad: the straight edge misses the curve


def test_stage_combinations_the_core_refuses():
    inputs = _inputs([[-0.8, -0.8, 0.5], [0.8, -0.8, 0.5], [0.8, 0.0, 0.5]], [0, 1, 2])
    with pytest.raises(HarnessError, match="patch_vertices"):
        render({"vertex": VS, "hull": HS.replace("LEVEL", "2.0"), "domain": DS, "pixel": PS},
               REFLECTION, inputs)
    with pytest.raises(HarnessError, match="needs a domain shader"):
        render({"vertex": VS, "hull": HS, "pixel": PS_NO_INPUT}, REFLECTION, inputs)
    with pytest.raises(HarnessError, match="not a draw stage"):
        render({"vertex": VS, "compute": VS}, REFLECTION, inputs)
