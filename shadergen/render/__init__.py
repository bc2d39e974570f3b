"""Headless rendering of generated variants, for comparing GLSL translations pixel by pixel.

`make_inputs` builds deterministic random inputs from a variant's reflection;
`render` draws a vertex (+ optional pixel) shader in GLSL 450 core with them and
returns the render targets as float32 arrays.  Needs numpy and moderngl (with an
EGL-capable GL 4.5 driver, e.g. Mesa llvmpipe); neither is imported by the rest
of shadergen.
"""

from __future__ import annotations

from .harness import (
    INTERFACES,
    HarnessError,
    RenderResult,
    cbuffer_bytes,
    frag_coord_upper_left,
    gl_context,
    plain_uniform_bytes,
    render,
    spirv_cross_fixups,
    stage_unique_uniforms,
)
from .scene_inputs import Inputs, Mesh, TextureData, ValueType, make_inputs, parse_type

__all__ = [
    "INTERFACES", "HarnessError", "Inputs", "Mesh", "RenderResult", "TextureData", "ValueType",
    "cbuffer_bytes", "frag_coord_upper_left", "gl_context", "make_inputs", "parse_type",
    "plain_uniform_bytes", "render", "spirv_cross_fixups", "stage_unique_uniforms",
]
