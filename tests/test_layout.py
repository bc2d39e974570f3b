"""fxc cbuffer packing: hand-checked offsets, then a cross-check against glslang.

glslang honours `packoffset`, so a cbuffer written with our offsets must come
back from its reflection (`-q`) at those offsets.  Without `packoffset` glslang
lays a cbuffer out its own way; for scalars and vectors the SPIR-V `Offset`
decorations it emits (`-H`) follow HLSL's rules and must equal ours, but its
`-q` reflection does not (it aligns `float3` to 16, like std140), and after
arrays, matrices and structs it rounds up like std140 in both.
"""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest

from shadergen.codegen.layout import PackedBuffer, PackedMember, pack_cbuffer, type_size
from shadergen.semantics.types import (
    ArrayType,
    MatrixType,
    ResourceType,
    SamplerType,
    ScalarType,
    StructType,
    Type,
    VectorType,
    numeric_type_by_name,
)
from shadergen.tools.glslang import find_tool

Members = list[tuple[str, Type, bool]]


def t(name: str) -> Type:
    """`float3`, `half2x4`, ... by name."""
    found = numeric_type_by_name(name)
    assert found is not None, name
    return found


def arr(element: Type, size: int | None) -> ArrayType:
    return ArrayType(element, size)


S = StructType("S", (("x", t("float")), ("y", t("float3")), ("z", t("float2"))))  # 24 bytes
T = StructType("T", (("a", arr(t("float"), 2)), ("b", t("float"))))  # a: 16 + 4, b at 20


# (id, members, expected offsets, expected size, glslang can compile it)
CASES: list[tuple[str, Members, list[int], int, bool]] = [
    # a fills c0.x, the float3 fits in c0.yzw
    ("scalar_vector", [("a", t("float"), False), ("b", t("float3"), False)], [0, 4], 16, True),
    # 12 + 8 > 16: the float2 starts c1
    ("vector_no_fit", [("a", t("float3"), False), ("b", t("float2"), False)], [0, 16], 24, True),
    # elements at 0, 16, 32; the last one is not padded, so `after` sits at 32 + 8
    ("float2_array", [("uvs", arr(t("float2"), 3), False), ("after", t("float"), False)],
     [0, 40], 44, True),
    # an array starts a register even after a lone scalar; 16 + 16 + 4 = 36
    ("array_starts_register", [("a", t("float"), False), ("b", arr(t("float"), 2), False),
                               ("c", t("float"), False)], [0, 16, 36], 40, True),
    # float3 elements: 16 + 12 = 28, the scalar fills the last element's .w
    ("float3_array", [("v", arr(t("float3"), 2), False), ("s", t("float"), False)],
     [0, 28], 32, True),
    # column_major float3x3: 3 columns of 3 -> 2 * 16 + 12 = 44
    ("float3x3", [("n", t("float3x3"), False), ("f", t("float"), False)], [0, 44], 48, True),
    # row_major float3x3: 3 rows of 3 -> also 44
    ("float3x3_row", [("n", t("float3x3"), True), ("f", t("float"), False)], [0, 44], 48, True),
    # column_major float4x3: 3 columns of 4 -> 2 * 16 + 16 = 48
    ("float4x3", [("m", t("float4x3"), False), ("f", t("float"), False)], [0, 48], 52, True),
    # row_major float4x3: 4 rows of 3 -> 3 * 16 + 12 = 60
    ("float4x3_row", [("m", t("float4x3"), True), ("f", t("float"), False)], [0, 60], 64, True),
    # column_major float2x4: 4 columns of 2 -> 3 * 16 + 8 = 56; a float2 still fits after it
    ("float2x4", [("m", t("float2x4"), False), ("g", t("float2"), False)], [0, 56], 64, True),
    # row_major float2x4: 2 rows of 4 -> 32
    ("float2x4_row", [("m", t("float2x4"), True), ("f", t("float"), False)], [0, 32], 36, True),
    # column_major float1x4: 4 columns of 1 -> 3 * 16 + 4 = 52
    ("float1x4", [("m", t("float1x4"), False), ("f", t("float"), False)], [0, 52], 56, True),
    # a matrix starts a register; float2x2: 16 + 8 = 24, so b at 16 + 24
    ("matrix_after_scalar", [("a", t("float"), False), ("m", t("float2x2"), False),
                             ("b", t("float"), False)], [0, 16, 40], 44, True),
    # float2x2 elements of 24 bytes, stride 32: 32 + 24 = 56
    ("matrix_array", [("m", arr(t("float2x2"), 2), False), ("f", t("float"), False)],
     [0, 56], 60, True),
    # S: x 0, y 4, z 16, size 24 (unrounded), at c1; h shares its last register at 16 + 24,
    # the float2 does not fit after h (44 + 8 > 48)
    ("struct", [("c", t("float"), False), ("s", S, False), ("h", t("float"), False),
                ("k", t("float2"), False)], [0, 16, 40, 48], 56, True),
    # S elements at stride 32: 32 + 24 = 56
    ("struct_array", [("ss", arr(S, 2), False), ("u", t("float"), False)], [0, 56], 60, True),
    # T: a 0..20, b 20, size 24; at c1, then y at 16 + 24
    ("struct_with_array", [("x", t("float"), False), ("tt", T, False), ("y", t("float"), False)],
     [0, 16, 40], 44, True),
    # doubles take 8-byte halves of a register (.xy/.zw): d at 8; double2 needs a whole
    # register (20 + 16 > 32): 32; double3 (24 bytes) starts c3 and ends in c4.xy; h at 72
    ("double", [("a", t("float"), False), ("d", t("double"), False), ("b", t("float"), False),
                ("e", t("double2"), False), ("g", t("double3"), False), ("h", t("float"), False)],
     [0, 8, 16, 32, 48, 72], 76, True),
    # bool is 4 bytes like int
    ("bool", [("b", t("bool"), False), ("v", t("float3"), False), ("c", t("bool2"), False),
              ("d", t("bool4"), False)], [0, 4, 16, 32], 48, True),
    # half and the min-precision types are 32-bit in a cbuffer; half3 at 8 would end at 20
    ("min_precision", [("a", t("half"), False), ("b", t("min16float"), False),
                       ("c", t("half3"), False), ("d", t("min16int"), False),
                       ("e", t("min16uint"), False)], [0, 4, 16, 28, 32], 36, True),
    # 16-bit types taken as 4 bytes; int64_t 8-aligned -> 16; uint64_t2 (16 bytes) at 24
    # would straddle -> 32.  glslang knows neither without extra options.
    ("16_and_64_bit", [("a", t("float16_t"), False), ("b", t("int16_t"), False),
                       ("c", t("uint16_t"), False), ("d", t("int64_t"), False),
                       ("e", t("uint64_t2"), False)], [0, 4, 8, 16, 32], 48, False),
]


@pytest.mark.parametrize("members,offsets,size", [c[1:4] for c in CASES],
                         ids=[c[0] for c in CASES])
def test_hand_checked_offsets(members: Members, offsets: list[int], size: int) -> None:
    packed = pack_cbuffer(members)
    assert [m.offset for m in packed.members] == offsets
    assert packed.size == size
    assert packed.registers == -(-size // 16)
    for member, (name, member_type, row_major) in zip(packed.members, members, strict=True):
        assert (member.name, member.type, member.row_major) == (name, member_type, row_major)
        assert member.size == type_size(member_type, row_major)


def test_member_sizes_and_strides() -> None:
    uvs, n, r, ss, f = pack_cbuffer([
        ("uvs", arr(t("float2"), 3), False), ("n", t("float3x3"), False),
        ("r", t("float4x2"), True), ("ss", arr(S, 2), False), ("f", t("float"), False),
    ]).members
    assert (uvs.size, uvs.array_stride, uvs.matrix_stride) == (40, 16, None)
    assert (n.size, n.array_stride, n.matrix_stride) == (44, None, 16)
    assert (r.offset, r.size, r.matrix_stride) == (96, 56, 16)  # 4 rows of 2: 3 * 16 + 8
    assert (ss.offset, ss.size, ss.array_stride) == (160, 56, 32)
    assert (f.offset, f.size, f.array_stride, f.matrix_stride) == (216, 4, None, None)
    assert type_size(t("float4x4")) == 64
    assert type_size(t("float3x2")) == 28 and type_size(t("float3x2"), row_major=True) == 40
    assert type_size(t("double4x4")) == 3 * 32 + 32  # double4 columns: stride 32
    assert pack_cbuffer([("m", t("double3x2"), False)]).members[0].matrix_stride == 32
    # row_major on an array of structs reaches the matrices inside
    # (float2x3: 3 columns of 2 = 40, stride 48; row_major: 2 rows of 3 = 28, stride 32)
    nested = arr(StructType("M", (("m", t("float2x3")),)), 2)
    assert type_size(nested) == 48 + 40 and type_size(nested, row_major=True) == 32 + 28


def test_packoffset_strings() -> None:
    def at(offset: int) -> str:
        return PackedMember("m", t("float"), offset, 4, False, None, None).packoffset()

    assert [at(0), at(4), at(40), at(92), at(48)] == ["c0", "c0.y", "c2.z", "c5.w", "c3"]
    with pytest.raises(ValueError, match="component"):
        at(2)


def test_empty_buffer() -> None:
    assert pack_cbuffer([]) == PackedBuffer((), 0)
    assert pack_cbuffer([]).registers == 0


@pytest.mark.parametrize("bad,message", [
    (arr(t("float4"), None), "unsized array"),
    (ResourceType("Texture2D", t("float4")), "Texture2D<float4>' cannot be in a cbuffer"),
    (SamplerType("SamplerState"), "SamplerState' cannot be in a cbuffer"),
    (arr(SamplerType("SamplerState"), 2), "SamplerState' cannot be in a cbuffer"),
    (StructType("R", (("tex", ResourceType("Texture2D")),)), "struct 'R'.*'tex'"),
])
def test_rejects(bad: Type, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        pack_cbuffer([("ok", t("float"), False), ("bad", bad, False)])
    with pytest.raises(ValueError, match="member 'bad'"):
        pack_cbuffer([("bad", bad, False)])


# ---------------------------------------------------------------- glslang cross-check


def parse_glslang_reflection(text: str) -> dict[str, dict[str, int]]:
    """Entries of glslang `-q` output's uniform and uniform block sections, by name.

    `uvs: offset 0, type 8b50, size 2, ...` -> {"uvs": {"offset": 0, "type": 0x8b50,
    "size": 2, ...}}; `type` is hexadecimal, everything else decimal.  Other
    sections (buffers, pipeline inputs and outputs) are left out.
    """
    entries: dict[str, dict[str, int]] = {}
    section = ""
    for line in text.splitlines():
        line = line.strip()
        if line.endswith("reflection:"):
            section = line
            continue
        if section not in ("Uniform reflection:", "Uniform block reflection:") or ": " not in line:
            continue
        name, _, fields = line.partition(": ")
        values: dict[str, int] = {}
        for field in fields.split(", "):
            key, _, value = field.partition(" ")
            values[key] = int(value, 16 if key == "type" else 10)
        entries[name] = values
    return entries


_NAME = re.compile(r'^\s*Name (\d+)\s+"(.*)"$')
_MEMBER_NAME = re.compile(r'^\s*MemberName (\d+)\(.*\) (\d+)\s+"(.*)"$')
_MEMBER_OFFSET = re.compile(r"^\s*MemberDecorate (\d+)\(.*\) (\d+) Offset (\d+)$")


def parse_spirv_offsets(text: str) -> dict[str, dict[str, int]]:
    """Struct name -> member name -> SPIR-V `Offset`, from glslang's `-H` disassembly."""
    names: dict[str, str] = {}
    members: dict[tuple[str, str], str] = {}
    structs: dict[str, dict[str, int]] = {}
    for line in text.splitlines():
        if match := _NAME.match(line):
            names[match[1]] = match[2]
        elif match := _MEMBER_NAME.match(line):
            members[match[1], match[2]] = match[3]
        elif match := _MEMBER_OFFSET.match(line):
            struct = structs.setdefault(names[match[1]], {})
            struct[members[match[1], match[2]]] = int(match[3])
    return structs


def _spelling(name: str, member_type: Type) -> str:
    dims = ""
    while isinstance(member_type, ArrayType):
        dims += f"[{member_type.size}]"
        member_type = member_type.element
    return f"{member_type.spelling()} {name}{dims}"


def _structs(types: list[Type]) -> list[StructType]:
    """The struct types used, each once, a struct after those it contains."""
    found: list[StructType] = []

    def visit(member_type: Type) -> None:
        if isinstance(member_type, ArrayType):
            visit(member_type.element)
        elif isinstance(member_type, StructType) and member_type not in found:
            for _, field in member_type.fields:
                visit(field)
            found.append(member_type)

    for member_type in types:
        visit(member_type)
    return found


def _reads(expr: str, member_type: Type) -> list[str]:
    """Expressions reading one scalar of every part glslang should see as used."""
    if isinstance(member_type, ArrayType):
        last = f"{expr}[{member_type.size - 1}]"
        return _reads(f"{expr}[0]", member_type.element) + _reads(last, member_type.element)
    if isinstance(member_type, StructType):
        return [r for name, field in member_type.fields for r in _reads(f"{expr}.{name}", field)]
    if isinstance(member_type, MatrixType):
        return [f"{expr}[0][0]"]
    if isinstance(member_type, VectorType):
        return [f"{expr}[0]"]  # not `.x`: glslang crashes on `a[0].x` when `a` is a float1[]
    return [expr]


def _first_leaf(name: str, member_type: Type, top: bool = True) -> str:
    """The name glslang's reflection gives the first scalar/vector/matrix of a member."""
    if isinstance(member_type, StructType):
        field, field_type = member_type.fields[0]
        return _first_leaf(f"{name}.{field}", field_type, False)
    if isinstance(member_type, ArrayType) and isinstance(member_type.element, StructType):
        # a cbuffer-level array of structs is reported as `ss.x` (with topLevelArrayStride)
        return _first_leaf(name if top else f"{name}[0]", member_type.element, False)
    return name


def _wide_64_bit(member_type: Type) -> bool:
    """`double3`/`double4`: glslang's SPIR-V aligns them to 32 bytes (as std140 does),
    even against a packoffset; its reflection keeps the packoffset."""
    return isinstance(member_type, VectorType) and member_type.size > 2 and \
        type_size(member_type.scalar) == 8


def _glslang_reports_stride(element: Type) -> bool:
    """glslang's reflection gives no arrayStride for arrays of structs or of 1-vectors
    (it reports `float1 a[3]` as size 1)."""
    return not isinstance(element, StructType) and \
        not (isinstance(element, VectorType) and element.size == 1)


def _is_plain(member_type: Type) -> bool:
    """A scalar or vector that glslang lays out by HLSL's rules on its own."""
    return isinstance(member_type, ScalarType | VectorType) and not _wide_64_bit(member_type)


def cbuffer_shader(name: str, members: Members, packed: PackedBuffer | None) -> str:
    """HLSL: the struct types, the cbuffer (with packoffsets from `packed` if given) and a
    pixel shader that reads every member."""
    lines = []
    for struct in _structs([m[1] for m in members]):
        fields = " ".join(f"{_spelling(n, f)};" for n, f in struct.fields)
        lines.append(f"struct {struct.name} {{ {fields} }};")
    lines.append(f"cbuffer {name} : register(b0) {{")
    for index, (member_name, member_type, row_major) in enumerate(members):
        prefix = "row_major " if row_major else ""
        offset = f" : packoffset({packed.members[index].packoffset()})" if packed else ""
        lines.append(f"    {prefix}{_spelling(member_name, member_type)}{offset};")
    lines.append("};")
    reads = [r for member_name, member_type, _ in members for r in _reads(member_name, member_type)]
    total = " + ".join(f"(float)({r})" for r in reads)
    lines.append(f"float4 main() : SV_Target {{ return ({total}).xxxx; }}")
    return "\n".join(lines) + "\n"


def run_glslang(path: Path) -> tuple[dict[str, dict[str, int]], dict[str, dict[str, int]]]:
    """(reflection, SPIR-V offsets) of an HLSL pixel shader, from one glslang run."""
    result = find_tool("glslangValidator").run(
        ["-D", "-V", "-S", "frag", "-e", "main", "-l", "-q", "-H", "-o", str(path.with_suffix(
            ".spv")), str(path)])
    text = (result.stdout + result.stderr).decode(errors="replace")
    assert result.returncode == 0, f"{path.read_text()}\n{text}"
    return parse_glslang_reflection(text), parse_spirv_offsets(text)


_SCALARS = ["float", "float", "int", "uint", "bool", "half", "min16float", "min16int", "double"]


def _random_numeric(rng: random.Random) -> tuple[Type, bool]:
    kind = rng.choice(["scalar", "vector", "vector", "matrix"])
    scalar = ScalarType(rng.choice(_SCALARS))
    if kind == "scalar":
        return scalar, False
    if kind == "vector":
        return VectorType(scalar, rng.randint(1, 2 if scalar.name == "double" else 4)), False
    scalar = ScalarType(rng.choice(["float", "half"]))
    return MatrixType(scalar, rng.randint(1, 4), rng.randint(1, 4)), rng.random() < 0.5


def random_cbuffers(count: int, seed: int) -> list[tuple[str, Members]]:
    """`count` cbuffers: the first third scalars and vectors only, the rest anything."""
    rng = random.Random(seed)
    buffers = []
    for index in range(count):
        plain = index < count // 3
        members: Members = []
        for number in range(rng.randint(2, 8)):
            member_type, row_major = _random_numeric(rng)
            while plain and isinstance(member_type, MatrixType):
                member_type, row_major = _random_numeric(rng)
            roll = rng.random()
            if not plain and roll < 0.25:
                member_type = arr(member_type, rng.randint(1, 4))
            elif not plain and roll < 0.35:
                fields = tuple((f"f{i}", _random_numeric(rng)[0]) for i in range(rng.randint(1, 3)))
                member_type = StructType(f"R{index}_{number}", fields)
            members.append((f"v{number}", member_type, row_major))
        buffers.append((f"random{index}", members))
    return buffers


GLSLANG_CASES = [(name, members) for name, members, _, _, ok in CASES if ok] + \
    random_cbuffers(30, seed=20240611)


@pytest.mark.parametrize("members", [c[1] for c in GLSLANG_CASES],
                         ids=[c[0] for c in GLSLANG_CASES])
def test_glslang_honours_our_packoffsets(members: Members, tmp_path: Path) -> None:
    packed = pack_cbuffer(members)
    path = tmp_path / "packed.hlsl"
    path.write_text(cbuffer_shader("Packed", members, packed), encoding="utf-8")
    reflection, spirv = run_glslang(path)
    for member in packed.members:
        leaf = _first_leaf(member.name, member.type)
        assert reflection[leaf]["offset"] == member.offset, (leaf, member)
        if not _wide_64_bit(member.type):
            assert spirv["Packed"][member.name] == member.offset, member
        if isinstance(member.type, ArrayType) and _glslang_reports_stride(member.type.element):
            assert reflection[leaf]["arrayStride"] == member.array_stride, member
    # glslang sizes a trailing array, matrix or struct like std140; a scalar or vector is exact
    if isinstance(members[-1][1], ScalarType | VectorType):
        assert reflection["Packed"]["size"] == packed.size
    # inside a struct glslang lays scalars and vectors out by HLSL's rules as well
    for struct in _structs([m[1] for m in members]):
        if all(_is_plain(f) for _, f in struct.fields):
            expected = pack_cbuffer([(n, f, False) for n, f in struct.fields])
            assert spirv[struct.name] == {m.name: m.offset for m in expected.members}


PLAIN_CASES = [(name, members) for name, members in GLSLANG_CASES
               if all(_is_plain(m[1]) for m in members)]


@pytest.mark.parametrize("members", [c[1] for c in PLAIN_CASES], ids=[c[0] for c in PLAIN_CASES])
def test_glslang_implicit_layout_of_scalars_and_vectors(members: Members, tmp_path: Path) -> None:
    path = tmp_path / "implicit.hlsl"
    path.write_text(cbuffer_shader("Implicit", members, None), encoding="utf-8")
    _, spirv = run_glslang(path)
    expected = pack_cbuffer(members)
    assert spirv["Implicit"] == {m.name: m.offset for m in expected.members}


@pytest.mark.parametrize("members", [c[1] for c in GLSLANG_CASES],
                         ids=[c[0] for c in GLSLANG_CASES])
def test_layout_invariants(members: Members) -> None:
    """What the rules promise, checked apart from how the offsets are found."""
    end = 0
    for member in pack_cbuffer(members).members:
        assert member.offset >= end  # in order, no overlap
        start, last = member.offset // 16, (member.offset + member.size - 1) // 16
        if isinstance(member.type, ScalarType | VectorType) and member.size <= 16:
            assert start == last  # never straddles a register
        else:
            assert member.offset % 16 == 0  # starts a register
        end = member.offset + member.size


def test_parse_glslang_reflection() -> None:
    text = "\n".join([
        "Uniform reflection:",
        "uvs: offset 0, type 8b50, size 2, index 0, binding -1, stages 16, arrayStride 16, "
        "topLevelArrayStride 16",
        "",
        "Uniform block reflection:",
        "Material: offset -1, type ffffffff, size 196, index 0, binding 2, stages 1, numMembers 6",
        "",
        "Pipeline output reflection:",
        "@entryPointOutput: offset 0, type 8b52, size 1, index 0, binding -1, stages 16",
    ])
    parsed = parse_glslang_reflection(text)
    assert parsed["uvs"] == {"offset": 0, "type": 0x8B50, "size": 2, "index": 0, "binding": -1,
                             "stages": 16, "arrayStride": 16, "topLevelArrayStride": 16}
    assert parsed["Material"]["size"] == 196 and parsed["Material"]["type"] == 0xFFFFFFFF
    assert "@entryPointOutput" not in parsed
