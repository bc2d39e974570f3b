"""Struct member functions and typedefs in a surface's GLSL target.

The plain-HLSL translator's rules serve surfaces too (`codegen/glsl/backend.py`): member
functions become functions of an inout object and typedefs are spelled out where used
(that they render what SPIRV-Cross renders is `test_crosscheck`'s, over every variant of
tests/surfaces/struct_methods.surf.hlsl).  What GLSL cannot express is the user's error,
located, exit 1 — it was an internal error (exit 3) before.  Pruning keeps a member
function call made for its effect on the object.
"""

from __future__ import annotations

import re

from conftest import ROOT

from shadergen.cli.main import main

SURFACE = ROOT / "tests" / "surfaces" / "struct_methods.surf.hlsl"


def test_member_functions_and_typedefs_are_spelled_out(tmp_path, capsys):
    assert main(["build", "-q", "--target", "all", "--pass", "forward", "--mesh", "static",
                 "-o", str(tmp_path), str(SURFACE)]) == 0
    glsl = (tmp_path / "struct_methods" / "forward.static.ps.glsl").read_text()
    hlsl = (tmp_path / "struct_methods" / "forward.static.ps.hlsl").read_text()
    # pruning keeps a call that changes its object (it did not: the object was only read)
    assert "pulse.slow(0.5f);" in hlsl
    assert "float Pulse_wave(inout Pulse this_, float t)" in glsl
    assert "Pulse_phase(this_, t)" in glsl  # a sibling call passes the object on
    assert "float Pulse_shaped(float x)" in glsl  # static: no object
    assert "Pulse_slow(pulse, 0.5f);" in glsl
    assert "vec2 ramp[2] = vec2[2](" in glsl and "vec3 tint(vec3 c, float amount)" in glsl
    assert not re.search(r"\b(typedef|Color|Ramp)\b", glsl)


def test_a_construct_glsl_cannot_express_is_a_located_error(tmp_path, capsys):
    source = SURFACE.read_text().replace(
        "Color tint(", "Pulse makePulse(float s) { Pulse p; p.speed = s; p.offset = 0.0f; "
        "return p; }\n\nColor tint(").replace(
        "Pulse::shaped(pulse.wave(", "Pulse::shaped(makePulse(rate).wave(")
    path = tmp_path / "bad.surf.hlsl"
    path.write_text(source)
    out = tmp_path / "out"
    assert main(["build", "-q", "--target", "glsl", "-o", str(out), str(path)]) == 1
    err = capsys.readouterr().err
    line = source.splitlines().index(next(s for s in source.splitlines() if "makePulse(rate)"
                                          in s)) + 1
    assert f"bad.surf.hlsl:{line}:34: error: cannot translate to GLSL: a member function " \
           "called on something that is not a variable" in err
    assert "internal error" not in err
    assert not (out / "bad").exists()
