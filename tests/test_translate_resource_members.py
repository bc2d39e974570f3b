"""Structs with resource members (`struct Pair { Texture2D tex; SamplerState smp; float k; }`):
the GLSL struct keeps the data members and every use of a resource member reads the global
it is bound to (`codegen/glsl/resource_members.py`); a function taking such a struct is one
copy per set of globals its calls bind (`specialize.py`).  Each rule runs both ways
(`translate_checks.run_compute`); what cannot be bound statically is refused by name."""

from __future__ import annotations

from pathlib import Path

import pytest
from translate_checks import assert_equal, refusal, run_compute

from shadergen.build.translate import translate
from shadergen.render.core.compute import dispatch, seeded_resources
from shadergen.render.crosscheck import compare_written, crosscheck_vertex

HEADER = """\
struct Pair { float k; Texture2D<float4> tex; SamplerState smp; };
Texture2D<float4> colors : register(t0);
Texture2D<float4> normals : register(t1);
Texture2D<float> depths : register(t2);
SamplerState pointSampler : register(s0);
SamplerState linearSampler : register(s1);
SamplerComparisonState less : register(s2);
RWStructuredBuffer<float4> Out : register(u0);
"""
MAIN = "[numthreads(4, 4, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"


def _program(functions: str, body: str) -> str:
    return HEADER + functions + MAIN + body + "}\n"


def test_a_local_bound_from_globals_is_sampled_and_loaded_with_its_data_members(tmp_path):
    source = _program("", """\
    Pair q;
    q.k = 0.5;
    q.tex = colors;
    q.smp = linearSampler;
    float2 uv = id.xy / 16.0;
    Out[id.y * 16 + id.x] = q.k * q.tex.SampleLevel(q.smp, uv, 0) + q.tex.Load(int3(id.xy, 0))
        + q.tex[id.yx] + colors.SampleLevel(q.smp, uv.yx, 1);
""")
    glsl = run_compute(tmp_path, source).text
    assert "struct Pair\n{\n    float k;\n};" in glsl  # the data members only
    assert "textureLod(colors_linearSampler, uv, float(0))" in glsl
    assert "q.tex" not in glsl and "q.smp" not in glsl


def test_the_combined_samplers_are_the_globals_pairs(tmp_path):
    """A member texture sampled with a member sampler is the pair the two globals make."""
    members = translate_source(tmp_path / "members.hlsl", _program("", """\
    Pair q;
    q.tex = colors;
    q.smp = linearSampler;
    Out[id.x] = q.tex.SampleLevel(q.smp, id.xy / 16.0, 0);
"""))
    plain = translate_source(tmp_path / "plain.hlsl", _program("", """\
    Out[id.x] = colors.SampleLevel(linearSampler, id.xy / 16.0, 0);
"""))
    assert members.bindings["combined_samplers"] == plain.bindings["combined_samplers"]
    assert [p["name"] for p in members.bindings["combined_samplers"]] == ["colors_linearSampler"]


def translate_source(path: Path, source: str, stage: str = "cs"):
    path.write_text(source)
    return translate(path, stage, "main", [], {})


def test_a_struct_passed_down_two_levels_reads_the_callers_globals(tmp_path):
    source = _program("""\
float4 look(Pair p, float2 uv) { return p.k * p.tex.SampleLevel(p.smp, uv, 0); }
float4 twice(Pair p, float2 uv) { return look(p, uv) + p.tex.Load(int3(uv * 8, 0)); }
""", """\
    Pair q;
    q.tex = normals;
    q.smp = pointSampler;
    q.k = 2;
    Out[id.y * 16 + id.x] = twice(q, id.xy / 16.0);
""")
    glsl = run_compute(tmp_path, source).text
    assert "vec4 look(Pair p, vec2 uv)" in glsl  # one copy: the function's own name
    assert "vec4 twice(Pair p, vec2 uv)" in glsl
    assert "textureLod(normals_pointSampler, uv, float(0))" in glsl


def test_two_bindings_of_one_function_are_two_copies(tmp_path):
    source = _program("""\
float4 look(Pair p, float2 uv) { return p.k * p.tex.SampleLevel(p.smp, uv, 0); }
float4 through(Pair p, float2 uv) { return look(p, uv.yx); }
""", """\
    Pair a;
    a.tex = colors;
    a.smp = pointSampler;
    a.k = 1;
    Pair b;
    b.tex = normals;
    b.smp = a.smp;
    b.k = 3;
    float2 uv = id.xy / 16.0;
    Out[id.y * 16 + id.x] = look(a, uv) + through(b, uv) + look(b, uv);
""")
    glsl = run_compute(tmp_path, source).text
    assert "vec4 look_colors_pointSampler(Pair p, vec2 uv)" in glsl
    assert "vec4 look_normals_pointSampler(Pair p, vec2 uv)" in glsl
    assert "return look_normals_pointSampler(p, uv.yx);" in glsl  # through's one copy


def test_a_member_sampler_with_a_global_texture_and_a_comparison_sampler(tmp_path):
    source = _program("""\
struct Shadow { Texture2D<float> map; SamplerComparisonState cmp; float bias; };
float lit(Shadow s, float2 uv) { return s.map.SampleCmpLevelZero(s.cmp, uv, 0.5 + s.bias); }
""", """\
    Pair q;
    q.smp = linearSampler;
    Shadow s;
    s.map = depths;
    s.cmp = less;
    s.bias = 0.125;
    float2 uv = id.xy / 16.0;
    Out[id.y * 16 + id.x] = colors.SampleLevel(q.smp, uv, 0) + lit(s, uv);
""")
    translation = run_compute(tmp_path, source)
    assert "textureLod(depths_less, vec3(uv, 0.5 + s.bias), 0.0)" in translation.text
    pairs = {p["name"]: p["type"] for p in translation.bindings["combined_samplers"]}
    assert pairs == {"colors_linearSampler": "sampler2D", "depths_less": "sampler2DShadow"}


def test_whole_struct_copies_copy_the_bindings(tmp_path):
    look = "float4 look(Pair p, float2 uv) { return p.tex.SampleLevel(p.smp, uv, 0); }\n"
    source = _program(look, """\
    Pair a;
    a.tex = colors;
    a.smp = pointSampler;
    a.k = 1.5;
    Pair b = a;
    Pair c;
    c = b;
    Out[id.y * 16 + id.x] = c.k * look(c, id.xy / 16.0) + b.tex.Load(int3(id.yx, 0));
""")
    glsl = run_compute(tmp_path, source).text
    assert "Pair b = a;" in glsl and "c = b;" in glsl  # the data part copied


def test_an_initializer_list_binds_the_resources_and_builds_the_data_part(tmp_path):
    source = _program("""\
struct Maps { Texture2D<float4> albedo; Texture2D<float4> normal; };
struct Lit { Pair pair; float weight; };
float4 look(Pair p, float2 uv) { return p.k * p.tex.SampleLevel(p.smp, uv, 0); }
""", """\
    float2 uv = id.xy / 16.0;
    Pair a = { 0.5, colors, linearSampler };
    Maps m = { normals, colors };
    Out[id.y * 16 + id.x] = look(a, uv) + m.albedo.SampleLevel(pointSampler, uv, 0)
        - m.normal.Load(int3(id.yx, 0));
""")
    glsl = run_compute(tmp_path, source).text
    assert "Pair a = Pair(0.5);" in glsl and "Maps m = Maps(0);" in glsl


def test_copies_binding_the_same_names_to_other_parameters_are_numbered(tmp_path):
    """`f(a, b)` with only a's texture bound, and with only b's: both copies would be
    `f_colors`."""
    source = _program("""\
float4 f(Pair a, Pair b) { return a.k * b.k; }
float4 g(Pair a, Pair b, float2 uv) { return f(a, b) + a.tex.SampleLevel(pointSampler, uv, 0); }
float4 h(Pair a, Pair b, float2 uv) { return f(a, b) + b.tex.SampleLevel(pointSampler, uv, 0); }
""", """\
    Pair p = { 2, colors, pointSampler };
    Pair q;
    q.k = 3;
    Out[id.y * 16 + id.x] = g(p, q, id.xy / 16.0) + h(q, p, id.xy / 16.0);
""")
    glsl = run_compute(tmp_path, source).text
    assert "vec4 f_0(Pair a, Pair b)" in glsl and "vec4 f_1(Pair a, Pair b)" in glsl


def test_nested_struct_members_read_what_the_flat_program_reads(tmp_path):
    """glslang cannot sample a texture member of a nested struct ('unable to find texture
    symbol'), so the nested program is run against the same program written flat, which
    the rules above cross-check against glslang's."""
    nested = _program("""\
struct Outer { Pair pair; SamplerState other; float scale; };
float4 look(Outer o, float2 uv)
{
    return o.scale * o.pair.tex.SampleLevel(o.pair.smp, uv, 0)
        + o.pair.tex.SampleLevel(o.other, uv.yx, 0);
}
""", """\
    Pair inner;
    inner.tex = normals;
    inner.smp = pointSampler;
    Outer o;
    o.pair = inner;
    o.other = linearSampler;
    o.scale = 2;
    Outer copy = o;
    Out[id.y * 16 + id.x] = look(copy, id.xy / 16.0);
""")
    flat = _program("", """\
    float2 uv = id.xy / 16.0;
    Out[id.y * 16 + id.x] = 2 * normals.SampleLevel(pointSampler, uv, 0)
        + normals.SampleLevel(linearSampler, uv.yx, 0);
""")
    ours = translate_source(tmp_path / "nested.hlsl", nested)
    reference = translate_source(tmp_path / "flat.hlsl", flat)
    assert ours.bindings["combined_samplers"] == reference.bindings["combined_samplers"]
    resources = seeded_resources(reference.bindings, 1, 16)
    rows = compare_written(dispatch(ours.text, ours.bindings, resources, (4, 4, 1)),
                           dispatch(reference.text, reference.bindings, resources, (4, 4, 1)),
                           {"Out"})
    assert_equal(rows)
    run_compute(tmp_path, flat)


def test_a_call_result_is_bound_as_the_copy_it_calls_returns(tmp_path):
    source = _program("""\
Pair make(float k)
{
    Pair p;
    p.k = k;
    p.tex = normals;
    p.smp = linearSampler;
    return p;
}
Pair pass(Pair p) { p.k *= 2; return p; }
""", """\
    Pair a = make(0.25);
    Pair b;
    b.tex = colors;
    b.smp = pointSampler;
    b.k = 1;
    Pair c;
    c = pass(b);
    float2 uv = id.xy / 16.0;
    Out[id.y * 16 + id.x] = a.k * a.tex.SampleLevel(a.smp, uv, 0)
        + c.k * c.tex.SampleLevel(c.smp, uv.yx, 0) + pass(a).k;
""")
    glsl = run_compute(tmp_path, source).text
    assert "Pair make(float k)" in glsl and "c = pass_colors_pointSampler(b);" in glsl
    assert "textureLod(normals_linearSampler, uv, float(0))" in glsl
    assert "textureLod(colors_pointSampler, uv.yx, float(0))" in glsl


def test_a_struct_of_resources_only_keeps_a_placeholder(tmp_path):
    source = _program("""\
struct Maps { Texture2D<float4> albedo; Texture2D<float4> normal; };
float4 blend(Maps m, float2 uv)
{
    return m.albedo.SampleLevel(pointSampler, uv, 0) - m.normal.SampleLevel(pointSampler, uv, 0);
}
""", """\
    Maps m;
    m.albedo = colors;
    m.normal = normals;
    Out[id.y * 16 + id.x] = blend(m, id.xy / 16.0);
""")
    glsl = run_compute(tmp_path, source).text
    assert "struct Maps\n{\n    int shadergen_empty;\n};" in glsl


def test_a_member_texture_passed_to_a_texture_parameter_is_its_globals_pair(tmp_path):
    source = _program("""\
float4 fetch(Texture2D<float4> t, float2 uv) { return t.SampleLevel(linearSampler, uv, 0); }
""", """\
    Pair q;
    q.tex = normals;
    q.smp = linearSampler;
    Out[id.y * 16 + id.x] = fetch(q.tex, id.xy / 16.0);
""")
    glsl = run_compute(tmp_path, source).text
    assert "fetch(normals_linearSampler, vec2(id.xy) / vec2(16.0))" in glsl


MAPPER_VS = """\
struct Intrinsics { uint width; uint height; };
struct DepthInfo { float unitsToMeters; float minimum; float maximum; };
struct DepthMapper
{
    Intrinsics intrinsics;
    DepthInfo info;
    Texture2D<float> depthMap;
    Texture2D<float2> unprojectionMap;
    SamplerState unprojectionSampler;
};
struct Projection { float4x4 transform; Texture2D<float2> distortion; SamplerState smp; };
cbuffer Constants : register(b0)
{
    Intrinsics depthIntrinsics;
    float4x4 toTarget;
    float4x4 sourceMatrix;
    float4x4 targetMatrix;
    float unitsToMeters;
    float minimumMeters;
    float maximumMeters;
    uint widthMinusOne;
};
Texture2D<float> depthTexture : register(t0);
Texture2D<float2> unprojectionTexture : register(t1);
Texture2D<float2> sourceDistortion : register(t2);
Texture2D<float2> targetDistortion : register(t3);
SamplerState defaultSampler : register(s0);

float ReadMeters(DepthMapper mapper, int2 pixel)
{
    float depth = mapper.depthMap.Load(int3(pixel, 0)) * mapper.info.unitsToMeters;
    if (depth > mapper.info.maximum || depth < mapper.info.minimum)
        depth = 0.0f;
    return depth;
}
float2 Unproject(DepthMapper mapper, float2 uv)
{
    return mapper.unprojectionMap.SampleLevel(mapper.unprojectionSampler, uv, 0);
}
float3 PointAt(DepthMapper mapper, int2 pixel)
{
    const float depth = ReadMeters(mapper, pixel) + ReadMeters(mapper, pixel + int2(1, 0));
    float2 uv = pixel / float2(mapper.intrinsics.width, mapper.intrinsics.height);
    return float3(Unproject(mapper, uv) * depth, depth);
}
float2 Distort(Projection projection, float3 p)
{
    float4 image = mul(projection.transform, float4(p.xy / max(p.z, 0.5), 0, 1));
    return projection.distortion.SampleLevel(projection.smp, image.xy, 0);
}
float3 ToNdc(Projection projection, float3 p) { return float3(Distort(projection, p), p.z); }

float4 main(uint vertID : SV_VertexID, uint instID : SV_InstanceID, out float2 uv : TEXCOORD0)
    : SV_Position
{
    DepthMapper mapper;
    mapper.intrinsics = depthIntrinsics;
    mapper.info.unitsToMeters = unitsToMeters;
    mapper.info.minimum = minimumMeters;
    mapper.info.maximum = maximumMeters;
    mapper.depthMap = depthTexture;
    mapper.unprojectionMap = unprojectionTexture;
    mapper.unprojectionSampler = defaultSampler;
    Projection source;
    source.transform = sourceMatrix;
    source.distortion = sourceDistortion;
    source.smp = defaultSampler;
    Projection target;
    target.transform = targetMatrix;
    target.distortion = targetDistortion;
    target.smp = defaultSampler;
    int2 pixel = int2(vertID % 3 + instID % widthMinusOne, vertID / 3 + instID / widthMinusOne);
    float4 p = mul(toTarget, float4(PointAt(mapper, pixel), 1));
    uv = Distort(source, p.xyz);
    return float4(ToNdc(target, p.xyz), 1);
}
"""


def test_a_depth_mapper_vertex_shader_runs_as_glslangs(tmp_path):
    """The shape of the CameraStreamCoordinateMapper samples' vertex shaders: a local
    struct bound from globals, passed by value down a chain of functions, and a function
    that two structs bind to different textures (two copies, one called through another)."""
    path = tmp_path / "mapper.hlsl"
    path.write_text(MAPPER_VS)
    glsl = translate(path, "vs", "main", [], {}).text
    assert "vec2 Distort_sourceDistortion_defaultSampler(Projection projection, vec3 p)" in glsl
    assert "return vec3(Distort_targetDistortion_defaultSampler(projection, p), p.z);" in glsl
    rows, _ = crosscheck_vertex(path, "main")
    assert_equal(rows)


CORPUS = Path("/work/corpus/src/microsoft+Windows-universal-samples/Samples/"
              "CameraStreamCoordinateMapper/cpp/Content/Shaders")


@pytest.mark.skipif(not CORPUS.is_dir(), reason="the public shader corpus is not here")
def test_the_rasterize_depth_mesh_sample_translates_and_runs_as_glslangs():
    path = CORPUS / "RasterizeDepthMeshVS.hlsl"
    translate(path, "vs", "main", [CORPUS], {}, validate=True)
    rows, _ = crosscheck_vertex(path, "main", [CORPUS])
    assert_equal(rows)


REFUSED = [
    ("    Pair q;\n    q.tex = colors;\n    q.tex = normals;\n"
     "    Out[id.x] = q.tex.Load(int3(0, 0, 0));\n", 14,
     "the resource member 'q.tex' assigned both 'colors' and 'normals'"),
    ("    Pair q;\n    if (id.x > 3)\n        q.tex = colors;\n"
     "    Out[id.x] = q.tex.Load(int3(0, 0, 0));\n", 14,
     "'q.tex' assigned under control flow or inside an expression"),
    ("    Pair q;\n    q.smp = pointSampler;\n    Out[id.x] = q.tex.SampleLevel(q.smp, 0.5, 0);\n",
     14, "the resource member 'q.tex', used but never assigned a global resource"),
    ("    Pair qs[2];\n    qs[0].k = 1;\n    Out[id.x] = qs[0].k;\n", 12,
     "the array 'qs' of struct 'Pair' with resource members"),
    ("    Pair q = { 1, colors };\n    Out[id.x] = q.k;\n", 12,
     "an initializer list of struct 'Pair' with resource members that does not give each "
     "of its 3 members one item"),
    ("    Pair q;\n    q.tex = colors;\n    q.tex;\n    Out[id.x] = q.k;\n", 14,
     "the resource member 'tex' used as a value"),
]


@pytest.mark.parametrize("body, line, message", REFUSED)
def test_a_member_that_cannot_be_bound_statically_is_refused_by_name(tmp_path, body, line,
                                                                     message):
    found, text = refusal(tmp_path, _program("", body))
    assert (found, message in text) == (line, True), text


REFUSED_DECLARATIONS = [
    ("Pair global_pair;\n", "    Out[id.x] = global_pair.k;\n", 9,
     "the global 'global_pair' of struct 'Pair' with resource members"),
    ("void fill(out Pair p) { p.k = 1; }\n", "    Pair q;\n    fill(q);\n    Out[id.x] = q.k;\n",
     9, "the out parameter 'p' of struct 'Pair' with resource members"),
    ("void fill(inout Pair p) { p.k = 1; }\n", "    Pair q;\n    fill(q);\n    Out[id.x] = q.k;\n",
     9, "the inout parameter 'p' of struct 'Pair' with resource members"),
    ("Pair make(bool c)\n{\n    Pair a;\n    a.tex = colors;\n    Pair b;\n"
     "    b.tex = normals;\n    if (c)\n        return a;\n    return b;\n}\n",
     "    Pair q = make(id.x > 2);\n    Out[id.x] = q.tex.Load(int3(0, 0, 0));\n", 17,
     "the function 'make' returning 'Pair's whose resource members stand for other globals "
     "at its returns"),
    ("Pair make() { Pair p; p.tex = normals; return p; }\n",
     "    Pair q = make();\n    q.tex = colors;\n    Out[id.x] = q.tex.Load(int3(0, 0, 0));\n",
     14, "the resource member 'q.tex' assigned both what 'make' returns and 'colors'"),
    ("static uint id_x;\nPair pick(Pair a, Pair b) { return id_x > 2 ? a : b; }\n",
     "    Pair a;\n    a.tex = colors;\n    Pair q = pick(a, a);\n"
     "    Out[id.x] = q.tex.Load(int3(0, 0, 0));\n", 10,
     "the function 'pick' returning a 'Pair' that is not a local variable or parameter"),
    ("float4 f(Pair p) { p.tex = colors; return p.tex.Load(int3(0, 0, 0)); }\n",
     "    Pair q;\n    Out[id.x] = f(q);\n", 9,
     "'p.tex' assigned in the function: the resource members of the parameter 'p' are bound "
     "by its calls"),
    ("float4 f(Texture2D<float4> t, Pair p) { return t.SampleLevel(p.smp, 0.5, 0); }\n",
     "    Pair q;\n    q.smp = pointSampler;\n    Out[id.x] = f(colors, q);\n", 9,
     "a texture parameter sampled with a sampler member of a parameter's struct"),
    ("float4 f(Texture2D<float4> t) { Pair q; q.tex = t; return q.tex.Load(int3(0, 0, 0)); }\n",
     "    Out[id.x] = f(colors);\n", 9,
     "a resource member assigned something other than a global resource or another struct's "
     "resource member"),
    ("cbuffer Constants : register(b0) { Pair constant_pair; };\n",
     "    Out[id.x] = constant_pair.k;\n", 9,
     "the cbuffer 'Constants' member 'constant_pair' of struct 'Pair' with resource members"),
    ("float f(Pair p) { return p.k; }\n",
     "    Pair a;\n    a.tex = colors;\n    Pair b;\n    b.tex = normals;\n"
     "    Out[id.x] = f(id.x > 2 ? a : b);\n", 17,
     "a 'Pair' argument that is not a local variable or parameter"),
    ("struct Many { Texture2D<float4> maps[2]; };\n", "    Many m;\n    Out[id.x] = 0;\n", 9,
     "the array member 'maps' of struct 'Many' holding resources"),
    ("struct Bufs { RWStructuredBuffer<float4> b; };\n", "    Bufs m;\n    m.b = Out;\n", 9,
     "the member 'b' of struct 'Bufs' of type 'RWStructuredBuffer<float4>'"),
    ("struct Own { Texture2D<float4> t; float4 at() { return t.Load(int3(0, 0, 0)); } };\n",
     "    Own o;\n    o.t = colors;\n    Out[id.x] = o.at();\n", 9,
     "the member functions of struct 'Own', which has resource members"),
]


@pytest.mark.parametrize("functions, body, line, message", REFUSED_DECLARATIONS)
def test_such_structs_where_nothing_binds_them_are_refused_by_name(tmp_path, functions, body,
                                                                   line, message):
    found, text = refusal(tmp_path, _program(functions, body))
    assert (found, message in text) == (line, True), text


REVIEWED_HEADER = ("struct Pair { float k; Texture2D<float4> tex; SamplerState smp; };\n"
                   "Texture2D<float4> colors : register(t0);\n"
                   "Texture2D<float4> normals : register(t1);\n"
                   "SamplerState pointSampler : register(s0);\n"
                   "RWStructuredBuffer<float4> Out : register(u0);\n"
                   "RWStructuredBuffer<float4> Out2 : register(u1);\n")


def test_a_member_function_calls_its_own_copy(tmp_path):
    """A call inside a member function binds a copy of its own (the calls of member
    functions were not followed: `look` had one copy, the caller's, reading `colors` for a
    struct bound to `normals`; the same for a buffer argument)."""
    text = run_compute(tmp_path, REVIEWED_HEADER + (
        "float4 look(Pair p, float2 uv) { return p.tex.SampleLevel(p.smp, uv, 0); }\n"
        "void w(RWStructuredBuffer<float4> b, uint o, float4 v) { b[o] = v; }\n"
        "struct H { float k;\n"
        "    float4 go(float2 uv) { Pair l; l.tex = normals; l.smp = pointSampler;"
        " return k * look(l, uv); }\n"
        "    void put(uint o) { w(Out2, o, float4(k, 1, 2, 3)); } };\n"
        "[numthreads(4, 4, 1)]\nvoid main(uint3 id : SV_DispatchThreadID)\n{\n"
        "    float2 uv = id.xy / 16.0; uint o = id.y * 16 + id.x;\n"
        "    Pair a; a.tex = colors; a.smp = pointSampler; H h; h.k = 3;\n"
        "    Out[o] = look(a, uv) + h.go(uv.yx); h.put(o);\n}\n")).text
    assert "look_normals_pointSampler(l, uv)" in text and "Out2[o] = v;" in text


@pytest.mark.parametrize(("functions", "call", "line", "message"), [
    ("float4 f(Pair p, Texture2D normals, float2 uv) { return p.tex.SampleLevel("
     "pointSampler, uv, 0) + normals.SampleLevel(pointSampler, uv, 0); }\n",
     "Pair a; a.tex = normals; Out[id.x] = f(a, colors, id.xy / 16.0);", 7,
     "a resource member bound to the global 'normals', which a parameter of this function "
     "is named like"),
    ("struct H { float k; float4 go(Pair p, float2 uv) { return k * p.tex.SampleLevel("
     "p.smp, uv, 0); } };\n",
     "Pair a; a.tex = colors; a.smp = pointSampler; H h; h.k = 1;"
     " Out[id.x] = h.go(a, id.xy / 16.0);", 7,
     "the member function 'H::go' with a buffer, sampler or resource-struct parameter"),
])
def test_what_the_review_found_is_refused_by_name(tmp_path, functions, call, line, message):
    """A member resolved to a global named like a parameter of the function read the
    parameter (the combined samplers go by name); a member function with such parameters was
    never printed."""
    found = refusal(tmp_path, REVIEWED_HEADER + functions + "[numthreads(4, 4, 1)]\n"
                    "void main(uint3 id : SV_DispatchThreadID)\n{\n    " + call + "\n}\n")
    assert found == (line, f"cannot translate to GLSL: {message}")
