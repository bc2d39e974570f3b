"""Material parameters (with UI metadata) and render state, read from a surface file's blocks.

The reflection JSON and material editors need to know which constants a material exposes,
how to show them and how the surface is blended, so this module turns the `ShaderConstant`,
`TextureResource` and `RenderType` blocks into plain data.  Bad metadata is reported as a
diagnostic rather than dropped, so that a typo never silently hides a slider.

Widgets (`MaterialParam.widget`), the documented list:

- `slider`: a bounded numeric control; needs a numeric scalar or vector, a minimum and a
  maximum, minimum < maximum; an optional positive step.
- `drag`: an unbounded (or half-bounded) numeric control; numeric scalar or vector.
- `color`: a colour picker; needs a float-like 3- or 4-vector (`float3`, `half4`, ...).
- `checkbox`: needs a scalar `bool`, integer (`int`, `uint`, ...) or float (0 or 1, as
  Unity's `[Toggle]` float properties).
- `texture`: a texture slot; every `TextureResource` member, and only textures.
- `none`: present in the reflection, shown without a control.

Semantic form (the seed's), on a `ShaderConstant` or `TextureResource` member::

    ui_slider_<min>_<max>_<Label>        ui_slider_<min>_<max>_<step>_<Label>
    ui_drag_<min>_<max>_<Label>          ui_drag_<min>_<max>_<step>_<Label>
    ui_color_<Label>    ui_checkbox_<Label>    ui_texture_<Label>    ui_none[_<Label>]

Unity's property drawers as aliases: `ui_toggle_<Label>` is `checkbox`,
`ui_intrange_<min>_<max>_<Label>` a `slider` with step 1, and
`ui_powerslider_<power>_<min>_<max>_<Label>` a `slider` with `extra.power`; `UIWidget`
takes `toggle`, `intrange` and `powerslider` too.  `enum` has no widget: the error says
what to write instead.

Identifiers cannot hold `-` or `.`, so numbers are spelled with `m` for a leading minus and
`p` for the decimal point: `0`, `255`, `m1` (-1), `0p5` (0.5), `m0p25` (-0.25).  After the
widget, up to three leading number-shaped parts are the numbers; the rest is the label, its
underscores read as spaces (`ui_slider_0_1_Wind_Strength` -> "Wind Strength").  The `ui_`
prefix and the widget name are matched case-insensitively (HLSL semantics are), the label
keeps its case.  Other semantics (`: WORLD`, registers) are ignored.

FX form: an annotation block `<string UIName = "Gloss"; float UIMin = 0; ...>`.  The known
entries, matched case-insensitively, are `UIName` (string: the label), `UIWidget` (string:
a widget above, case-insensitive; `Spinner` is read as `drag`), `UIMin`, `UIMax`, `UIStep`
(numeric scalars).  Any other entry goes to `MaterialParam.extra` after its value has been
checked against its declared type (string, bool, a numeric scalar, or a numeric vector).

Both forms on one declarator are allowed: the annotation block wins field by field, and a
warning names the fields where the two disagree.  Without an explicit widget the widget is
inferred: textures -> `texture`, both bounds -> `slider`, one bound or a step -> `drag`,
`bool` -> `checkbox`, other numeric scalars/vectors -> `drag`, anything else -> `none`.
The label defaults to the variable's name.  `static` members are not parameters.

Render state: `RenderType { <type>; <option>; ... }` with exactly one type out of `opaque`,
`alphatest`, `transparent` and options out of `twosided` (no culling) and `additive`
(transparent only: add instead of alpha-blend).  Words are case-insensitive.  Derived:
`blend` is "none" for opaque and alphatest, "alpha" for transparent, "additive" for
transparent + additive; `depth_write` is False for transparent, True otherwise; `cull` is
"none" with twosided, "back" otherwise.  No `RenderType` block means opaque.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from shadergen.frontend import ast
from shadergen.frontend.literals import int_value
from shadergen.util.diagnostics import Diagnostic, Note
from shadergen.util.source import Location, Span

WIDGETS: tuple[str, ...] = ("checkbox", "color", "drag", "none", "slider", "texture")
RENDER_TYPES: tuple[str, ...] = ("opaque", "alphatest", "transparent")
RENDER_OPTIONS: tuple[str, ...] = ("twosided", "additive")

_WIDGET_ALIASES = {"spinner": "drag", "toggle": "checkbox", "intrange": "slider",
                   "powerslider": "slider"}
# Unity property drawers with no widget of their own: what to write instead
_UNITY_SUGGESTIONS = {
    "enum": "Unity's [Enum] has no widget here: use ui_intrange_<min>_<max>_<Label> (an int "
            "slider) or ui_checkbox_<Label> for two states",
    "keywordenum": "Unity's [KeywordEnum] has no widget here: use ui_intrange_<min>_<max>_<Label>",
    "range": "Unity's Range(min, max) is ui_slider_<min>_<max>_<Label>",
}
_FLOAT_SCALARS = frozenset({
    "float", "half", "double", "min16float", "min10float",
    "float16_t", "float32_t", "float64_t",
})
_INT_SCALARS = frozenset({
    "int", "uint", "dword", "min16int", "min12int", "min16uint",
    "int16_t", "int32_t", "int64_t", "uint16_t", "uint32_t", "uint64_t",
})
_NUMERIC_SCALARS = _FLOAT_SCALARS | _INT_SCALARS
_SCALARS = _NUMERIC_SCALARS | {"bool"}
_SHAPED = re.compile(r"^([a-z0-9_]+?)([1-4])?(?:x([1-4]))?$")
_NUMBER = re.compile(r"^(m)?(\d+)(?:p(\d+))?$")
_ANNOTATION_TYPES = "string, bool, a numeric scalar (float, half, double, int, uint) or a vector"
_KNOWN_ENTRIES = {"uiname": "UIName", "uiwidget": "UIWidget", "uimin": "UIMin",
                  "uimax": "UIMax", "uistep": "UIStep"}
_FIELD_OF_ENTRY = {"UIName": "label", "UIWidget": "widget", "UIMin": "minimum",
                   "UIMax": "maximum", "UIStep": "step"}


@dataclass(frozen=True)
class MaterialParam:
    """One material constant or texture slot as a material editor shows it."""

    name: str
    type_name: str
    widget: str
    label: str
    minimum: float | None = None
    maximum: float | None = None
    step: float | None = None
    default: object | None = None
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """Reflection form; every key is always present (null when unset) for stable output."""
        return {
            "name": self.name, "type": self.type_name, "widget": self.widget,
            "label": self.label, "min": self.minimum, "max": self.maximum, "step": self.step,
            "default": self.default, "extra": dict(self.extra),
        }


@dataclass(frozen=True)
class RenderState:
    """The fixed-function state a surface's `RenderType` block implies."""

    type: str = "opaque"
    options: tuple[str, ...] = ()
    blend: str = "none"
    depth_write: bool = True
    cull: str = "back"

    def to_json(self) -> dict:
        """Reflection form."""
        return {"type": self.type, "options": list(self.options), "blend": self.blend,
                "depth_write": self.depth_write, "cull": self.cull}


# ---------------------------------------------------------------- helpers


class _NotConstant(Exception):
    """An expression that the small evaluator below cannot fold."""


def _where(node: ast.Node | None) -> Span | None:
    return node.span if node is not None else None


def _loc(node: ast.Node | None) -> Location | None:
    return node.span.begin if node is not None and node.span is not None else None


def _type_text(spec: ast.TypeSpec) -> str:
    if not spec.args:
        return spec.name
    parts = [str(a) if isinstance(a, int) else _type_text(a) for a in spec.args]
    return f"{spec.name}<{', '.join(parts)}>"


def _shape(spec: ast.TypeSpec) -> tuple[str, int, bool] | None:
    """(scalar base, component count, is matrix) of a numeric/bool type, else None."""
    name = spec.name
    if name in ("vector", "matrix"):
        base = spec.args[0].name if spec.args and isinstance(spec.args[0], ast.TypeSpec) \
            else "float"
        dims = [a for a in spec.args if isinstance(a, int)]
        if base not in _SCALARS:
            return None
        if name == "vector":
            return base, dims[0] if dims else 4, False
        rows, cols = (dims + [4, 4])[:2] if len(dims) != 1 else (dims[0], 4)
        return base, rows * cols, True
    if spec.args:
        return None
    if name in _SCALARS:
        return name, 1, False
    match = _SHAPED.match(name)
    if match is None or match.group(1) not in _SCALARS or match.group(2) is None:
        return None
    rows = int(match.group(2))
    if match.group(3) is None:
        return match.group(1), rows, False
    return match.group(1), rows * int(match.group(3)), True


def _is_texture(spec: ast.TypeSpec) -> bool:
    return spec.name.startswith(("Texture", "RWTexture")) or spec.name.lower() == "texture"


def _literal(node: ast.Literal) -> Any:
    try:
        if node.kind == "int":
            return int_value(node.text)
        if node.kind == "float":
            return float(node.text.rstrip("fFhHlL"))
    except ValueError:
        raise _NotConstant from None
    if node.kind == "bool":
        return node.text == "true"
    if node.kind == "string":
        return re.sub(r"\\(.)", r"\1", node.text[1:-1])
    raise _NotConstant


def _flatten(values: list[Any]) -> list[Any]:
    out: list[Any] = []
    for value in values:
        out += value if isinstance(value, list) else [value]
    return out


def _const(node: ast.Node) -> Any:
    """Fold literals, +/- and + - * / on numbers, numeric constructors and `{...}` lists."""
    if isinstance(node, ast.Convert):  # semantic analysis made an implicit conversion explicit
        return _const(node.operand)
    if isinstance(node, ast.Literal):
        return _literal(node)
    if isinstance(node, ast.Unary) and node.op in ("-", "+"):
        value = _const(node.operand)
        if not _is_number(value):
            raise _NotConstant
        return -value if node.op == "-" else value
    if isinstance(node, ast.Binary) and node.op in ("+", "-", "*", "/"):
        left, right = _const(node.left), _const(node.right)
        if not (_is_number(left) and _is_number(right)):
            raise _NotConstant
        if node.op == "/":
            if right == 0:
                raise _NotConstant
            return left // right if isinstance(left, int) and isinstance(right, int) \
                else left / right
        return {"+": left + right, "-": left - right, "*": left * right}[node.op]
    if isinstance(node, ast.InitList):
        return _flatten([_const(item) for item in node.items])
    if isinstance(node, ast.Construct) and _shape(node.type) is not None:
        return _flatten([_const(arg) for arg in node.args])
    raise _NotConstant


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _coerce(value: Any, spec: ast.TypeSpec) -> Any:
    """Give a folded initializer the shape and element type of the declared type."""
    shape = _shape(spec)
    if shape is None:
        return value
    base, count, _ = shape
    items = value if isinstance(value, list) else [value]
    if not all(isinstance(v, int | float) for v in items):
        return value
    if len(items) == 1 and count > 1:
        items = items * count
    if base in _FLOAT_SCALARS:
        items = [float(v) for v in items]
    elif base == "bool":
        items = [bool(v) for v in items]
    else:
        items = [int(v) for v in items]
    if count == 1 and len(items) == 1:
        return items[0]
    return items


def _format_number(value: float) -> str:
    return str(int(value)) if float(value).is_integer() else str(value)


# ---------------------------------------------------------------- one declarator's UI fields


@dataclass
class _Fields:
    """UI fields gathered from one source, with the node each came from (for locations)."""

    values: dict[str, Any] = field(default_factory=dict)
    nodes: dict[str, ast.Node] = field(default_factory=dict)

    def set(self, name: str, value: Any, node: ast.Node) -> None:
        self.values[name] = value
        self.nodes[name] = node


def _semantic_usage(widget: str) -> str:
    if widget == "powerslider":
        return ("ui_powerslider_<power>_<min>_<max>_<Label> (numbers spelled 0, 255, m1 for -1, "
                "0p5 for 0.5)")
    if widget == "intrange":
        return "ui_intrange_<min>_<max>_<Label>"
    if widget in ("slider", "drag"):
        return (f"ui_{widget}_<min>_<max>_<Label> or ui_{widget}_<min>_<max>_<step>_<Label>"
                " (numbers spelled 0, 255, m1 for -1, 0p5 for 0.5)")
    if widget == "none":
        return "ui_none or ui_none_<Label>"
    return f"ui_{widget}_<Label>"


def _parse_number(part: str) -> float | None:
    match = _NUMBER.match(part)
    if match is None:
        return None
    text = match.group(2) + ("." + match.group(3) if match.group(3) else "")
    return -float(text) if match.group(1) else float(text)


def _from_semantic(semantic: ast.Semantic, diags: list[Diagnostic]) -> _Fields | None:
    """Read `ui_<widget>_<args...>_<Label>`; None (with an error) when it is malformed."""
    text = semantic.name
    parts = text[3:].split("_")
    spelled = parts[0].lower()
    widget = _WIDGET_ALIASES.get(spelled, spelled)
    if widget not in WIDGETS:
        hint = _UNITY_SUGGESTIONS.get(spelled)
        diags.append(Diagnostic.error(
            f"unknown UI widget '{parts[0]}' in '{text}'; known widgets: {', '.join(WIDGETS)} "
            f"(and Unity's toggle, intrange, powerslider)", semantic.span,
            [Note(hint)] if hint else []))
        return None
    rest = parts[1:]
    bad = Diagnostic.error(
        f"malformed UI annotation '{text}': expected {_semantic_usage(spelled)}", semantic.span)
    fields = _Fields()
    fields.set("widget", widget, semantic)
    if widget in ("slider", "drag"):
        wanted = {"intrange": 2, "powerslider": 3}.get(spelled, 3)
        numbers: list[float] = []
        while rest and len(numbers) < wanted and (number := _parse_number(rest[0])) is not None:
            numbers.append(number)
            rest = rest[1:]
        if spelled == "powerslider":  # Unity's [PowerSlider(p)]: the power first
            if len(numbers) < 3 or numbers[0] <= 0:
                diags.append(bad)
                return None
            fields.set("power", numbers.pop(0), semantic)
        if len(numbers) < 2:
            diags.append(bad)
            return None
        fields.set("minimum", numbers[0], semantic)
        fields.set("maximum", numbers[1], semantic)
        if len(numbers) == 3:
            fields.set("step", numbers[2], semantic)
        if spelled == "intrange":  # Unity's [IntRange]: whole steps
            fields.set("step", 1.0, semantic)
    if widget == "none" and not rest:
        return fields
    if not rest or any(not part for part in rest):
        diags.append(bad)
        return None
    fields.set("label", " ".join(rest), semantic)
    return fields


def _check_annotation_value(entry: ast.Annotation, diags: list[Diagnostic]) -> tuple[bool, Any]:
    """(ok, python value) of an annotation entry whose value must match its declared type."""
    spec = entry.type
    try:
        value = _const(entry.value)
    except _NotConstant:
        value = None
    if spec.name == "string" and not spec.args:
        expected, ok = "a string", isinstance(value, str)
    else:
        shape = _shape(spec)
        if shape is None or shape[2]:
            diags.append(Diagnostic.error(
                f"annotation '{entry.name}' has unknown type '{_type_text(spec)}'; expected "
                f"{_ANNOTATION_TYPES}", entry.span))
            return False, None
        base, count, _ = shape
        items = value if isinstance(value, list) else [value]
        if base == "bool":
            expected = "true or false"
            ok = all(isinstance(v, bool) for v in items)
        else:
            expected = "a number"
            ok = all(_is_number(v) for v in items)
        if count > 1:
            expected = f"{count} {'booleans' if base == 'bool' else 'numbers'}"
            ok = ok and len(items) in (1, count)
        else:
            ok = ok and len(items) == 1
        if ok:
            value = _coerce(value, spec)
    if not ok:
        diags.append(Diagnostic.error(
            f"annotation '{entry.name}' is declared {_type_text(spec)} but its value is not "
            f"{expected}", entry.value.span or entry.span))
        return False, None
    return True, value


def _from_annotations(decl_name: str, entries: list[ast.Annotation],
                      diags: list[Diagnostic]) -> tuple[_Fields, dict]:
    """Read an FX annotation block into UI fields and the extra entries."""
    fields = _Fields()
    extra: dict[str, Any] = {}
    seen: dict[str, ast.Annotation] = {}
    for entry in entries:
        known = _KNOWN_ENTRIES.get(entry.name.lower())
        key = known or entry.name
        if key in seen:
            diags.append(Diagnostic.error(
                f"duplicate annotation '{entry.name}' on '{decl_name}'", entry.span,
                [Note(f"'{seen[key].name}' first given here", _loc(seen[key]))]))
            continue
        seen[key] = entry
        if known in ("UIName", "UIWidget") and (entry.type.name != "string" or entry.type.args):
            diags.append(Diagnostic.error(
                f"annotation '{entry.name}' must be declared string, not "
                f"{_type_text(entry.type)}", entry.span))
            continue
        if known in ("UIMin", "UIMax", "UIStep"):
            shape = _shape(entry.type)
            if shape is None or shape[0] not in _NUMERIC_SCALARS or shape[1] != 1:
                diags.append(Diagnostic.error(
                    f"annotation '{entry.name}' must be declared as a numeric scalar "
                    f"(float, int, ...), not {_type_text(entry.type)}", entry.span))
                continue
        ok, value = _check_annotation_value(entry, diags)
        if not ok:
            continue
        if known is None:
            extra[entry.name] = value
        elif known == "UIWidget":
            widget = _WIDGET_ALIASES.get(value.lower(), value.lower())
            if widget not in WIDGETS:
                hint = _UNITY_SUGGESTIONS.get(value.lower())
                diags.append(Diagnostic.error(
                    f"unknown UIWidget '{value}' on '{decl_name}'; known widgets: "
                    f"{', '.join(WIDGETS)} (and Unity's toggle, intrange, powerslider)",
                    entry.value.span or entry.span, [Note(hint)] if hint else []))
                continue
            fields.set("widget", widget, entry)
            if value.lower() == "intrange" and "step" not in fields.values:
                fields.set("step", 1.0, entry)
        else:
            number_or_text = value if known == "UIName" else float(value)
            fields.set(_FIELD_OF_ENTRY[known], number_or_text, entry)
    return fields, extra


def _infer_widget(spec: ast.TypeSpec, values: dict[str, Any]) -> str:
    if _is_texture(spec):
        return "texture"
    if "minimum" in values and "maximum" in values:
        return "slider"
    shape = _shape(spec)
    if shape is None or shape[2]:
        return "none"
    if shape[0] == "bool":
        return "checkbox" if shape[1] == 1 else "none"
    return "drag"


def _check_widget(name: str, spec: ast.TypeSpec, values: dict[str, Any], at: ast.Node | None,
                  nodes: dict[str, ast.Node], diags: list[Diagnostic]) -> bool:
    """Whether the widget suits the type and the range is sound; errors say what was expected."""
    widget = values["widget"]
    shape = _shape(spec)
    type_text = _type_text(spec)
    need = None
    if widget in ("slider", "drag"):
        if shape is None or shape[2] or shape[0] not in _NUMERIC_SCALARS:
            need = "a numeric scalar or vector parameter"
    elif widget == "color":
        if shape is None or shape[2] or shape[0] not in _FLOAT_SCALARS or shape[1] not in (3, 4):
            need = "a float3 or float4 parameter"
    elif widget == "checkbox":  # a float toggle too, as Unity's [Toggle] float properties
        if shape is None or shape[1] != 1 or shape[0] not in _SCALARS:
            need = "a scalar (bool, int or float) parameter"
    elif widget == "texture" and not _is_texture(spec):
        need = "a texture resource"
    if need is not None:
        diags.append(Diagnostic.error(
            f"UI widget '{widget}' needs {need}, but '{name}' is {type_text}",
            _where(nodes.get("widget", at))))
        return False
    lo, hi, step = values.get("minimum"), values.get("maximum"), values.get("step")
    if widget == "slider" and (lo is None or hi is None):
        diags.append(Diagnostic.error(
            f"UI widget 'slider' on '{name}' needs both a minimum and a maximum "
            "(UIMin and UIMax)", _where(nodes.get("widget", at))))
        return False
    if lo is not None and hi is not None and not lo < hi:
        diags.append(Diagnostic.error(
            f"UI range of '{name}' is empty: minimum {_format_number(lo)} must be less than "
            f"maximum {_format_number(hi)}", _where(nodes.get("maximum", at))))
        return False
    if step is not None and step <= 0:
        diags.append(Diagnostic.error(
            f"UI step of '{name}' must be positive, got {_format_number(step)}",
            _where(nodes.get("step", at))))
        return False
    return True


def _param(decl: ast.VarDecl, declarator: ast.Declarator,
           diags: list[Diagnostic]) -> MaterialParam | None:
    """One declarator's parameter, or None when its UI metadata is in error."""
    name = declarator.name
    ui_semantics = [q for q in declarator.qualifiers
                    if isinstance(q, ast.Semantic) and q.name.lower().startswith("ui_")]
    failed = False
    semantic_fields = _Fields()
    for extra_semantic in ui_semantics[1:]:
        diags.append(Diagnostic.error(
            f"'{name}' has more than one UI semantic; '{extra_semantic.name}' is one too many",
            extra_semantic.span, [Note("first UI semantic here", _loc(ui_semantics[0]))]))
        failed = True
    if ui_semantics:
        parsed = _from_semantic(ui_semantics[0], diags)
        if parsed is None:
            failed = True
        else:
            semantic_fields = parsed
    fx_fields, extra = _from_annotations(name, declarator.annotations or [], diags)
    overridden = [key for key, value in fx_fields.values.items()
                  if key in semantic_fields.values and semantic_fields.values[key] != value]
    if overridden:
        first = fx_fields.nodes[overridden[0]]
        diags.append(Diagnostic.warning(
            f"the annotation block of '{name}' overrides {', '.join(overridden)} from UI "
            f"semantic '{ui_semantics[0].name}'", first.span,
            [Note("UI semantic here", _loc(ui_semantics[0]))]))
    values = {**semantic_fields.values, **fx_fields.values}
    nodes = {**semantic_fields.nodes, **fx_fields.nodes}
    if failed:
        return None
    values.setdefault("widget", _infer_widget(decl.type, values))
    if not _check_widget(name, decl.type, values, declarator, nodes, diags):
        return None
    return MaterialParam(
        name=name, type_name=_type_text(decl.type) + _dims_text(declarator),
        widget=values["widget"], label=values.get("label", name),
        minimum=values.get("minimum"), maximum=values.get("maximum"), step=values.get("step"),
        default=_default(decl, declarator, diags),
        extra={**({"power": values["power"]} if "power" in values else {}), **extra})


def _dims_text(declarator: ast.Declarator) -> str:
    text = ""
    for dim in declarator.array_dims:
        try:
            size = _const(dim) if dim is not None else None
        except _NotConstant:
            size = None
        text += f"[{size}]" if isinstance(size, int) and not isinstance(size, bool) else "[]"
    return text


def _default(decl: ast.VarDecl, declarator: ast.Declarator, diags: list[Diagnostic]) -> Any:
    if declarator.init is None:
        return None
    try:
        value = _const(declarator.init)
    except _NotConstant:
        diags.append(Diagnostic.warning(
            f"the initializer of '{declarator.name}' is not a constant expression; the "
            "material parameter has no default", declarator.init.span))
        return None
    if declarator.array_dims:
        return value
    return _coerce(value, decl.type)


# ---------------------------------------------------------------- public entry points


def material_params(unit: ast.TranslationUnit) -> tuple[list[MaterialParam], list[Diagnostic]]:
    """Every non-static member of the `ShaderConstant` and `TextureResource` blocks, in order.

    A member with bad UI metadata is left out of the list and has an error in the diagnostics.
    """
    params: list[MaterialParam] = []
    diags: list[Diagnostic] = []
    first_seen: dict[str, ast.Declarator] = {}
    for decl in unit.decls:
        if isinstance(decl, ast.TextureResourceBlock):
            texture_block = True
        elif isinstance(decl, ast.ShaderConstantBlock):
            texture_block = False
        else:
            continue
        for member in decl.members:
            if "static" in member.modifiers:
                continue
            for declarator in member.declarators:
                if declarator.name in first_seen:
                    diags.append(Diagnostic.error(
                        f"material parameter '{declarator.name}' is declared twice",
                        declarator.span,
                        [Note("first declared here", _loc(first_seen[declarator.name]))]))
                    continue
                first_seen[declarator.name] = declarator
                if texture_block and not _is_texture(member.type):
                    diags.append(Diagnostic.error(
                        f"TextureResource member '{declarator.name}' is "
                        f"{_type_text(member.type)}; expected a texture type (Texture2D, ...)",
                        declarator.span or member.span))
                    continue
                param = _param(member, declarator, diags)
                if param is not None:
                    params.append(param)
    return params, diags


def _derive(kind: str, options: tuple[str, ...]) -> RenderState:
    blend = "none"
    if kind == "transparent":
        blend = "additive" if "additive" in options else "alpha"
    return RenderState(type=kind, options=options, blend=blend,
                       depth_write=kind != "transparent",
                       cull="none" if "twosided" in options else "back")


def render_state(unit: ast.TranslationUnit) -> tuple[RenderState, list[Diagnostic]]:
    """The state of the first `RenderType` block (opaque without one), and its errors."""
    blocks = [d for d in unit.decls if isinstance(d, ast.RenderTypeBlock)]
    diags: list[Diagnostic] = []
    if not blocks:
        return _derive("opaque", ()), diags
    for extra_block in blocks[1:]:
        diags.append(Diagnostic.error(
            "a surface has one RenderType block; this is a second one", extra_block.span,
            [Note("first RenderType block here", _loc(blocks[0]))]))
    block = blocks[0]
    kinds: list[str] = []
    options: list[str] = []
    for item in block.items:
        word = item.lower()
        if word in kinds or word in options:
            diags.append(Diagnostic.error(f"RenderType names '{item}' twice", block.span))
        elif word in RENDER_TYPES:
            kinds.append(word)
        elif word in RENDER_OPTIONS:
            options.append(word)
        else:
            diags.append(Diagnostic.error(
                f"unknown RenderType word '{item}'; known types: {', '.join(RENDER_TYPES)}; "
                f"known options: {', '.join(RENDER_OPTIONS)}", block.span))
    if not kinds:
        diags.append(Diagnostic.error(
            f"RenderType needs one of {', '.join(RENDER_TYPES)}", block.span))
    elif len(kinds) > 1:
        diags.append(Diagnostic.error(
            f"RenderType names several types ({', '.join(kinds)}); it needs exactly one of "
            f"{', '.join(RENDER_TYPES)}", block.span))
    kind = kinds[0] if kinds else "opaque"
    if "additive" in options and kind != "transparent":
        diags.append(Diagnostic.error(
            f"RenderType option 'additive' needs 'transparent', not '{kind}'", block.span))
        options.remove("additive")
    return _derive(kind, tuple(options)), diags
