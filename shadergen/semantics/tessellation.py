"""A surface's tessellation: the `Tessellation { ... }` block and the rules for `tessFunc`.

`tessFunc(TESS_FUNC_INPUT v0, v1, v2)` returns `TESS_FUNC_OUTPUT { float3 edge; float
inside; }` (edge i is the factor of the edge opposite corner i); with it the surface gets
hull and domain stages in every pass.  The optional block sets what the hull stage's
attributes and the domain stage's Phong smoothing take:

    Tessellation { partitioning = fractional_odd; phong = 0.5; };

`partitioning` is one of `integer`, `fractional_odd` (the default), `fractional_even`,
`pow2`; `phong` the Phong-tessellation strength in [0, 1] (0, the default: flat).
Factors are clamped to [1, MAX_FACTOR] by the generated hull shader and rounded to
steps of 1/FACTOR_STEPS: with fractional partitioning the tessellated vertices move
with a factor's last bits, which the two patches sharing an edge (or two compilers of
one tessFunc) may round apart -- a crack, or two renderings that disagree.
"""

from __future__ import annotations

from dataclasses import dataclass

from shadergen.frontend import ast
from shadergen.semantics import types as T
from shadergen.semantics.checker import SemanticModel
from shadergen.semantics.surface import TESS_ENTRY, SurfaceStructs
from shadergen.util.diagnostics import Diagnostic, Note

PARTITIONINGS: tuple[str, ...] = ("integer", "fractional_odd", "fractional_even", "pow2")
SETTINGS: tuple[str, ...] = ("partitioning", "phong")
MAX_FACTOR = 64.0
FACTOR_STEPS = 256  # factors are rounded to 1/FACTOR_STEPS (see frame/hs.hlsl.j2)
CONTROL_POINTS = 3


@dataclass(frozen=True)
class TessSettings:
    """The tessellator's configuration of one surface (defaults without a block)."""

    partitioning: str = "fractional_odd"
    phong: float = 0.0

    @property
    def glsl_spacing(self) -> str:
        """GLSL's spacing layout qualifier (GL has no pow2: it is integer there)."""
        return {"integer": "equal_spacing", "pow2": "equal_spacing",
                "fractional_odd": "fractional_odd_spacing",
                "fractional_even": "fractional_even_spacing"}[self.partitioning]

    def to_json(self) -> dict[str, object]:
        return {"domain": "tri", "partitioning": self.partitioning,
                "control_points": CONTROL_POINTS, "output_topology": "triangle_cw",
                "max_factor": MAX_FACTOR, "factor_steps": FACTOR_STEPS, "phong": self.phong}


def tess_settings(unit: ast.TranslationUnit) -> tuple[TessSettings | None, list[Diagnostic]]:
    """The surface's settings (None: it does not tessellate) and the block's errors."""
    has_function = any(isinstance(d, ast.FunctionDecl) and d.name == TESS_ENTRY and
                       d.body is not None for d in unit.decls)
    blocks = [d for d in unit.decls if isinstance(d, ast.TessellationBlock)]
    diags: list[Diagnostic] = []
    for extra in blocks[1:]:
        diags.append(Diagnostic.error(
            "a surface has one Tessellation block; this is a second one", extra.span,
            [Note("first Tessellation block here",
                  blocks[0].span.begin if blocks[0].span else None)]))
    if blocks and not has_function:
        diags.append(Diagnostic.error(
            f"a Tessellation block needs a '{TESS_ENTRY}': 'TESS_FUNC_OUTPUT {TESS_ENTRY}"
            "(TESS_FUNC_INPUT v0, TESS_FUNC_INPUT v1, TESS_FUNC_INPUT v2)'", blocks[0].span))
    values: dict[str, object] = {}
    for setting in blocks[0].settings if blocks else []:
        if setting.key not in SETTINGS:
            diags.append(Diagnostic.error(
                f"unknown Tessellation setting '{setting.key}'; known: {', '.join(SETTINGS)}",
                setting.span))
        elif setting.key in values:
            diags.append(Diagnostic.error(f"Tessellation sets '{setting.key}' twice",
                                          setting.span))
        elif setting.key == "partitioning":
            if setting.value not in PARTITIONINGS:
                diags.append(Diagnostic.error(
                    f"unknown partitioning '{setting.value}'; known: {', '.join(PARTITIONINGS)}",
                    setting.span))
            else:
                values["partitioning"] = setting.value
        else:
            strength = _number(setting.value)
            if strength is None or not 0.0 <= strength <= 1.0:
                diags.append(Diagnostic.error(
                    f"phong is a strength in [0, 1], not '{setting.value}'", setting.span))
            else:
                values["phong"] = strength
    if not has_function:
        return None, diags
    return TessSettings(**values), diags  # type: ignore[arg-type]


def _number(text: str) -> float | None:
    try:
        return float(text.rstrip("fFhH"))
    except ValueError:
        return None


def check_tess_function(unit: ast.TranslationUnit, model: SemanticModel,
                        structs: SurfaceStructs) -> list[Diagnostic]:
    """tessFunc writes both factors, and writes them float values (an int or bool factor
    is a conversion the tessellator would round, so it is spelled out)."""
    decl = next((d for d in unit.decls if isinstance(d, ast.FunctionDecl) and
                 d.name == TESS_ENTRY and d.body is not None), None)
    if decl is None:
        return []
    written, whole = _factor_writes(decl, model)
    problems = [] if whole else [Diagnostic.error(
        f"{TESS_ENTRY} never writes the tessellation factor '{name}' of its TESS_FUNC_OUTPUT",
        decl.span) for name in ("edge", "inside") if name not in written]
    for node in ast.walk(decl):
        if not (isinstance(node, ast.Assign) and isinstance(node.target, ast.Member)):
            continue
        base = model.type_of(node.target.object)
        if not (isinstance(base, T.StructType) and base.name == "TESS_FUNC_OUTPUT"):
            continue
        value = model.type_of(_unconverted(node.value))
        scalar = T.scalar_of(value) if value is not None else None
        if scalar is not None and scalar.kind != "float":
            problems.append(Diagnostic.error(
                f"tessellation factor '{node.target.name}' gets a '{value}' value; factors are "
                "float (convert it with (float) or write a float literal)",
                node.value.span))
    return problems


def _is_factors(t: T.Type | None) -> bool:
    return isinstance(t, T.StructType) and t.name == "TESS_FUNC_OUTPUT"


def _factor_writes(decl: ast.FunctionDecl, model: SemanticModel) -> tuple[set[str], bool]:
    """(factor fields assigned to, in whole or in part; whether a whole TESS_FUNC_OUTPUT
    value is assigned or initialised -- a helper's result -- so every field may be set)."""
    written: set[str] = set()
    whole = False
    for node in ast.walk(decl):
        if isinstance(node, ast.Assign):
            whole |= _is_factors(model.type_of(node.target))
            for part in ast.walk(node.target):
                if isinstance(part, ast.Member) and _is_factors(model.type_of(part.object)):
                    written.add(part.name)
        elif isinstance(node, ast.Declarator) and node.init is not None:
            symbol = model.symbols.get(id(node))
            whole |= symbol is not None and _is_factors(symbol.type)
    return written, whole


def _unconverted(expr: ast.Expr) -> ast.Expr:
    """The expression under the implicit conversions the checker made explicit."""
    while isinstance(expr, ast.Convert):
        expr = expr.operand
    return expr
