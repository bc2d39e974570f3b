"""Material parameters and render state: both UI annotation forms, their errors, the samples."""

from __future__ import annotations

from pathlib import Path

import pytest

from shadergen import parse
from shadergen.semantics.material_params import (
    WIDGETS,
    MaterialParam,
    RenderState,
    material_params,
    render_state,
)
from shadergen.util.diagnostics import CompileError, Diagnostic, Severity

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def _params(src: str) -> tuple[list[MaterialParam], list[Diagnostic]]:
    return material_params(parse(src))


def _constants(*members: str) -> str:
    """A ShaderConstant block whose members sit on lines 2, 3, ... of the text."""
    return "ShaderConstant {\n" + "\n".join(members) + "\n};\n"


def _one(src: str) -> MaterialParam:
    params, diags = _params(src)
    assert diags == []
    assert len(params) == 1
    return params[0]


def _only_error(src: str) -> Diagnostic:
    """The single diagnostic of a source that must yield exactly one error."""
    _, diags = _params(src)
    assert [d.severity for d in diags] == [Severity.ERROR], [d.message for d in diags]
    return diags[0]


# ---------------------------------------------------------------- semantic form


def test_slider_semantic():
    param = _one(_constants("float glossiness : ui_slider_0_255_Glossiness;"))
    assert (param.name, param.type_name, param.widget, param.label) == \
        ("glossiness", "float", "slider", "Glossiness")
    assert (param.minimum, param.maximum, param.step, param.default) == (0, 255, None, None)


def test_label_underscores_become_spaces():
    assert _one(_constants("float w : ui_slider_0_1_Wind_Strength;")).label == "Wind Strength"


def test_negative_and_decimal_spelling_with_step():
    param = _one(_constants("float2 offset : ui_drag_m0p5_2p25_0p25_Offset;"))
    assert (param.widget, param.minimum, param.maximum, param.step) == ("drag", -0.5, 2.25, 0.25)
    assert _one(_constants("float b : ui_slider_m1_1_Bias;")).minimum == -1


def test_label_may_start_like_a_word_after_numbers():
    param = _one(_constants("float s : ui_slider_0_1_2D_Scale;"))
    assert (param.step, param.label) == (None, "2D Scale")


def test_color_checkbox_none_texture_semantics():
    params, diags = _params(
        "ShaderConstant {\n"
        "    float4 tint : ui_color_Tint;\n"
        "    bool on : ui_checkbox_Enabled;\n"
        "    int count : ui_checkbox_Count;\n"
        "    float hidden : ui_none;\n"
        "    float shown : ui_none_Shown;\n"
        "};\n"
        "TextureResource { Texture2D albedo : ui_texture_Albedo_Map; };\n")
    assert diags == []
    assert [(p.name, p.widget, p.label) for p in params] == [
        ("tint", "color", "Tint"), ("on", "checkbox", "Enabled"), ("count", "checkbox", "Count"),
        ("hidden", "none", "hidden"), ("shown", "none", "Shown"),
        ("albedo", "texture", "Albedo Map")]


def test_semantic_prefix_and_widget_are_case_insensitive():
    param = _one(_constants("float g : UI_Slider_0_1_Gloss;"))
    assert (param.widget, param.label) == ("slider", "Gloss")


def test_slider_missing_max_is_malformed():
    diag = _only_error(_constants("float a;", "float glossiness : ui_slider_0_Glossiness;"))
    assert "malformed UI annotation 'ui_slider_0_Glossiness': expected " \
        "ui_slider_<min>_<max>_<Label>" in diag.message
    assert diag.location.line == 3


def test_slider_without_label_is_malformed():
    diag = _only_error(_constants("float g : ui_slider_0_1;"))
    assert "malformed UI annotation 'ui_slider_0_1'" in diag.message
    assert diag.location.line == 2


@pytest.mark.parametrize("semantic, expected", [
    ("ui_color", "expected ui_color_<Label>"),
    ("ui_color__Tint", "expected ui_color_<Label>"),
    ("ui_checkbox_", "expected ui_checkbox_<Label>"),
])
def test_empty_label_parts_are_malformed(semantic: str, expected: str):
    diag = _only_error(_constants("", f"float3 x : {semantic};"))
    assert expected in diag.message
    assert diag.location.line == 3


def test_unknown_widget_lists_known_ones():
    diag = _only_error(_constants("float k : ui_knob_0_1_Knob;"))
    assert diag.message == ("unknown UI widget 'knob' in 'ui_knob_0_1_Knob'; known widgets: "
                            + ", ".join(WIDGETS) + " (and Unity's toggle, intrange, powerslider)")
    assert diag.location.line == 2


def test_unity_widget_names_are_aliases():
    params, diags = _params(_constants(
        "float useDetail : ui_toggle_Use_Detail;\n"
        "    float steps : ui_intrange_1_8_Steps;\n"
        "    float shininess : ui_powerslider_3_0p01_1_Shininess;\n"
        "    float flag : ui_checkbox_Flag;\n"
        "    float rim <string UIWidget = \"IntRange\"; float UIMin = 0; float UIMax = 4;>;\n"
        "    float on <string UIWidget = \"Toggle\";>;"))
    assert not diags
    got = [(p.name, p.widget, p.minimum, p.maximum, p.step, p.extra) for p in params]
    assert got == [("useDetail", "checkbox", None, None, None, {}),
                   ("steps", "slider", 1.0, 8.0, 1.0, {}),
                   ("shininess", "slider", 0.01, 1.0, None, {"power": 3.0}),
                   ("flag", "checkbox", None, None, None, {}),  # a float toggle, as in Unity
                   ("rim", "slider", 0.0, 4.0, 1.0, {}),
                   ("on", "checkbox", None, None, None, {})]


def test_unity_enum_is_suggested_what_to_write():
    diag = _only_error(_constants("float cull : ui_enum_Off_Front_Back;"))
    assert diag.message.startswith("unknown UI widget 'enum'")
    assert "use ui_intrange_<min>_<max>_<Label>" in diag.notes[0].message


@pytest.mark.parametrize("decl, fragment", [
    ("float tint : ui_color_Tint;", "UI widget 'color' needs a float3 or float4 parameter, "
                                    "but 'tint' is float"),
    ("int3 tint : ui_color_Tint;", "needs a float3 or float4 parameter, but 'tint' is int3"),
    ("float3 on : ui_checkbox_On;", "UI widget 'checkbox' needs a scalar (bool, int or float) "
                                    "parameter, but 'on' is float3"),
    ("bool s : ui_slider_0_1_S;", "UI widget 'slider' needs a numeric scalar or vector "
                                  "parameter, but 's' is bool"),
    ("float4x4 m : ui_drag_0_1_M;", "UI widget 'drag' needs a numeric scalar or vector"),
    ("float t : ui_texture_T;", "UI widget 'texture' needs a texture resource, but 't' is float"),
])
def test_widget_type_mismatch(decl: str, fragment: str):
    diag = _only_error(_constants("float pad;", decl))
    assert fragment in diag.message
    assert diag.location.line == 3


def test_slider_range_must_not_be_empty():
    diag = _only_error(_constants("float g : ui_slider_5_1_G;"))
    assert "UI range of 'g' is empty: minimum 5 must be less than maximum 1" in diag.message
    assert diag.location.line == 2


def test_slider_step_must_be_positive():
    diag = _only_error(_constants("float g : ui_slider_0_1_0_G;"))
    assert "UI step of 'g' must be positive, got 0" in diag.message
    assert diag.location.line == 2


def test_two_ui_semantics_are_an_error():
    diag = _only_error(_constants("float g : ui_slider_0_1_G : ui_color_C;"))
    assert "'g' has more than one UI semantic; 'ui_color_C' is one too many" in diag.message
    assert diag.notes[0].location.line == 2


def test_other_semantics_are_ignored():
    assert _one(_constants("float4x4 m : WORLD;")).widget == "none"


# ---------------------------------------------------------------- FX annotation form


def test_fx_block_fields_and_extra():
    param = _one(_constants(
        'float gloss <string UIName = "Gloss"; string UIWidget = "SLIDER"; float UIMin = -1.0f;'
        ' float UIMax = 0.5h; float UIStep = 0.25; string UIHelp = "How shiny";'
        ' bool Hidden = false; float3 Swatch = {1, 0, 0}; int Order = 0x10;> = 0.25;'))
    assert (param.widget, param.label, param.minimum, param.maximum, param.step) == \
        ("slider", "Gloss", -1.0, 0.5, 0.25)
    assert param.default == 0.25
    assert param.extra == {"UIHelp": "How shiny", "Hidden": False, "Swatch": [1.0, 0.0, 0.0],
                           "Order": 16}


def test_fx_widget_inference():
    params, diags = _params(_constants(
        'float a <float UIMin = 0; float UIMax = 2;>;',
        'float b <float UIMin = 0;>;',
        'float3 c <string UIName = "C";>;',
        'bool d <string UIName = "D";>;',
        'float3 e <string UIWidget = "Color";>;',
        'float f <string UIWidget = "spinner";>;',
        'float4x4 g;'))
    assert diags == []
    assert [p.widget for p in params] == ["slider", "drag", "drag", "checkbox", "color", "drag",
                                          "none"]


@pytest.mark.parametrize("entry, fragment", [
    ('string UIName = 0.5;', "annotation 'UIName' is declared string but its value is not "
                             "a string"),
    ('float UIMin = "a";', "annotation 'UIMin' is declared float but its value is not a number"),
    ('float UIName = 1;', "annotation 'UIName' must be declared string, not float"),
    ('string UIMax = "1";', "annotation 'UIMax' must be declared as a numeric scalar"),
    ('bool Flag = 1;', "annotation 'Flag' is declared bool but its value is not true or false"),
    ('float3 Swatch = {1, 0};', "is declared float3 but its value is not 3 numbers"),
    ('sampler S = 0;', "annotation 'S' has unknown type 'sampler'; expected string, bool"),
    ('float2x2 M = {1, 2, 3, 4};', "annotation 'M' has unknown type 'float2x2'"),
    ('string UIWidget = "Knob";', "unknown UIWidget 'Knob' on 'x'; known widgets: checkbox"),
    ('float UIMin = kConst;', "annotation 'UIMin' is declared float but its value is not"),
])
def test_fx_entry_errors(entry: str, fragment: str):
    diag = _only_error(_constants("float pad;", "", f"float x <{entry}> = 1;"))
    assert fragment in diag.message
    assert diag.location.line == 4


def test_fx_duplicate_entry():
    diag = _only_error(_constants("float x <float UIMin = 0;\n float uimin = 1;>;"))
    assert "duplicate annotation 'uimin' on 'x'" in diag.message
    assert diag.location.line == 3
    assert diag.notes[0].location.line == 2


def test_fx_duplicate_extra_entry():
    diag = _only_error(_constants('float x <string Tip = "a"; string Tip = "b";>;'))
    assert "duplicate annotation 'Tip' on 'x'" in diag.message


def test_fx_slider_needs_both_bounds():
    diag = _only_error(_constants("float x", '<string UIWidget = "Slider"; float UIMin = 0;>;'))
    assert "UI widget 'slider' on 'x' needs both a minimum and a maximum" in diag.message
    assert diag.location.line == 3


def test_fx_range_error_points_at_max():
    diag = _only_error(_constants("float x <float UIMin = 2;", "float UIMax = -1;>;"))
    assert "minimum 2 must be less than maximum -1" in diag.message
    assert diag.location.line == 3


def test_fx_color_on_scalar():
    diag = _only_error(_constants('float x <string UIWidget = "color";>;'))
    assert "UI widget 'color' needs a float3 or float4 parameter, but 'x' is float" \
        in diag.message


# ---------------------------------------------------------------- both forms


def test_fx_block_wins_with_a_warning():
    params, diags = _params(_constants(
        'float g : ui_slider_0_255_Glossiness',
        '<string UIName = "Gloss"; float UIMax = 100;>;'))
    assert [(p.label, p.minimum, p.maximum, p.widget) for p in params] == \
        [("Gloss", 0, 100, "slider")]
    assert [d.severity for d in diags] == [Severity.WARNING]
    assert "the annotation block of 'g' overrides label, maximum from UI semantic " \
        "'ui_slider_0_255_Glossiness'" in diags[0].message
    assert diags[0].location.line == 3
    assert diags[0].notes[0].location.line == 2


def test_both_forms_agreeing_give_no_warning():
    params, diags = _params(_constants('float g : ui_slider_0_1_G <float UIStep = 0.1;>;'))
    assert diags == []
    assert (params[0].label, params[0].step) == ("G", 0.1)


# ---------------------------------------------------------------- scope and defaults


def test_declarators_outside_the_blocks_are_not_params():
    params, diags = _params("float g : ui_slider_0_1_G;\n"
                            "cbuffer C { float h : ui_slider_0_1_H; };\n"
                            + _constants("float k;"))
    assert diags == []
    assert [p.name for p in params] == ["k"]


def test_static_members_are_not_params():
    params, _ = _params(_constants("static const float kPi = 3.14;", "float k;"))
    assert [p.name for p in params] == ["k"]


def test_defaults_take_the_declared_shape():
    params, diags = _params(_constants(
        "float a = 1;", "float3 b = 0.5;", "float2 c = {1, 2};", "bool d = true;",
        "float4 e = float4(float3(1, 2, 3), 1.0 / 4.0);", "int f = -3;", "float g[2] = {1, 2};",
        "half h = {2};"))
    assert diags == []
    assert [p.default for p in params] == [1.0, [0.5, 0.5, 0.5], [1.0, 2.0], True,
                                           [1.0, 2.0, 3.0, 0.25], -3, [1, 2], 2.0]
    assert params[6].type_name == "float[2]"


def test_non_constant_default_is_a_warning():
    params, diags = _params(_constants("float pad;", "float x = kScale * 2;"))
    assert params[1].default is None
    assert [d.severity for d in diags] == [Severity.WARNING]
    assert "the initializer of 'x' is not a constant expression" in diags[0].message
    assert diags[0].location.line == 3


def test_odd_defaults_do_not_crash():
    params, diags = _params(_constants('float s = "text";', "int o = 1 / 0;"))
    assert params[0].default == "text"
    assert params[1].default is None
    assert [d.location.line for d in diags] == [3]


def test_a_bad_octal_default_is_a_located_error():
    with pytest.raises(CompileError) as caught:
        _params(_constants('float s = "text";', "int o = 09;"))
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.location.line == 3
    assert diagnostic.message.startswith("invalid digit '9' in the octal literal '09'")


def test_texture_resources_and_type_text():
    params, diags = _params("TextureResource {\n"
                            "    Texture2D<float4> albedo <string UIName = \"Albedo\";>;\n"
                            "    TextureCube env;\n};\n")
    assert diags == []
    assert [(p.type_name, p.widget, p.label) for p in params] == [
        ("Texture2D<float4>", "texture", "Albedo"), ("TextureCube", "texture", "env")]


def test_texture_resource_member_must_be_a_texture():
    diag = _only_error("TextureResource {\n    Texture2D a;\n    float b;\n};\n")
    assert "TextureResource member 'b' is float; expected a texture type" in diag.message
    assert diag.location.line == 3


def test_slider_on_texture_is_an_error():
    diag = _only_error("TextureResource {\n    Texture2D a : ui_slider_0_1_A;\n};\n")
    assert "UI widget 'slider' needs a numeric scalar or vector parameter, but 'a' is " \
        "Texture2D" in diag.message
    assert diag.location.line == 2


def test_duplicate_param_name():
    diag = _only_error(_constants("float a;") + "TextureResource {\n Texture2D a;\n};\n")
    assert "material parameter 'a' is declared twice" in diag.message
    assert diag.location.line == 5
    assert diag.notes[0].location.line == 2


def test_param_to_json():
    param = _one(_constants('float g : ui_slider_0_1_G <string Tip = "t";> = 0.5;'))
    assert param.to_json() == {"name": "g", "type": "float", "widget": "slider", "label": "G",
                               "min": 0.0, "max": 1.0, "step": None, "default": 0.5,
                               "extra": {"Tip": "t"}}


# ---------------------------------------------------------------- render state


def _state(src: str) -> tuple[RenderState, list[Diagnostic]]:
    return render_state(parse(src))


def test_no_render_type_block_is_opaque():
    assert _state("float x;") == (RenderState("opaque", (), "none", True, "back"), [])


@pytest.mark.parametrize("items, expected", [
    ("opaque;", RenderState("opaque", (), "none", True, "back")),
    ("alphatest; twosided;", RenderState("alphatest", ("twosided",), "none", True, "none")),
    ("transparent;", RenderState("transparent", (), "alpha", False, "back")),
    ("Transparent; additive; twosided;",
     RenderState("transparent", ("additive", "twosided"), "additive", False, "none")),
    ("opaque", RenderState("opaque", (), "none", True, "back")),  # the last ';' is optional
    ("alphatest; twosided", RenderState("alphatest", ("twosided",), "none", True, "none")),
])
def test_render_state_derivation(items: str, expected: RenderState):
    assert _state(f"RenderType {{ {items} }};") == (expected, [])


@pytest.mark.parametrize("items, fragment", [
    ("twosided;", "RenderType needs one of opaque, alphatest, transparent"),
    ("", "RenderType needs one of opaque, alphatest, transparent"),
    ("opaque; transparent;", "RenderType names several types (opaque, transparent)"),
    ("opaque; shiny;", "unknown RenderType word 'shiny'; known types: opaque, alphatest, "
                       "transparent; known options: twosided, additive"),
    ("opaque; twosided; twosided;", "RenderType names 'twosided' twice"),
    ("opaque; additive;", "RenderType option 'additive' needs 'transparent', not 'opaque'"),
])
def test_render_type_errors(items: str, fragment: str):
    state, diags = _state(f"float x;\nRenderType {{\n {items} }};")
    assert [d.severity for d in diags] == [Severity.ERROR]
    assert fragment in diags[0].message
    assert diags[0].location.line == 2
    assert state.type in ("opaque", "transparent")


def test_render_type_names_need_semicolons_between_them():
    with pytest.raises(CompileError) as caught:
        parse("RenderType { opaque, twosided };")
    message = caught.value.diagnostics[0].message
    assert message == ("expected ';' after a render type name (one name per entry: "
                       "'RenderType { alphatest; twosided; };')")


def test_second_render_type_block():
    state, diags = _state("RenderType { transparent; };\n\nRenderType { opaque; };\n")
    assert state.type == "transparent"
    assert len(diags) == 1
    assert "a surface has one RenderType block; this is a second one" in diags[0].message
    assert diags[0].location.line == 3
    assert diags[0].notes[0].location.line == 1


def test_render_state_to_json():
    state, _ = _state("RenderType { alphatest; twosided; };")
    assert state.to_json() == {"type": "alphatest", "options": ["twosided"], "blend": "none",
                               "depth_write": True, "cull": "none"}


# ---------------------------------------------------------------- samples


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.surf.hlsl")), ids=lambda p: p.name)
def test_samples_have_params_without_errors(path: Path):
    unit = parse(path, include_dirs=[path.parent])
    params, diags = material_params(unit)
    _, state_diags = render_state(unit)
    assert [d.message for d in diags + state_diags if d.severity is Severity.ERROR] == []
    assert params


def test_seed_sample_params():
    path = SAMPLES / "seed.surf.hlsl"
    params, diags = material_params(parse(path, include_dirs=[path.parent]))
    assert diags == []
    assert [(p.name, p.widget, p.label, p.minimum, p.maximum) for p in params] == [
        ("glossiness", "slider", "Glossiness", 0, 255),
        ("diffuseTex", "texture", "diffuseTex", None, None)]
