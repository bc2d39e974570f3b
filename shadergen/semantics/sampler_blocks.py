"""A surface's own sampler states, from the FX block the front end parses:

    SamplerState detailSampler { Filter = MIN_MAG_MIP_POINT; AddressU = Clamp; AddressV = Clamp; };

The block is what an engine creates the sampler from; the reflection states it as
`samplers[].state` (as for the engine's samplers, codegen/sampler_states.py), so the
render harness binds it so.  What the reflection's state cannot say (mirror or border
addressing, per-axis modes that differ, comparisons other than <=) is an error at its
entry; D3D keys the state does not carry (MaxAnisotropy, MipLODBias, MinLOD, MaxLOD,
BorderColor) are warned about.
"""

from __future__ import annotations

from typing import Any

from shadergen.frontend import ast
from shadergen.util.diagnostics import Diagnostic

_ADDRESS = {"wrap": "wrap", "clamp": "clamp"}
_UNSUPPORTED_ADDRESS = {"mirror", "mirroronce", "border"}
_COMPARISONS = {"less_equal": "less_equal"}
_IGNORED = {"maxanisotropy", "miplodbias", "minlod", "maxlod", "bordercolor"}
_KEYS = ("Filter", "AddressU", "AddressV", "AddressW", "ComparisonFunc")


def _value(entry: ast.SamplerStateEntry) -> str | None:
    value = entry.value
    return value.name if isinstance(value, ast.Identifier) else None


def _state(decl: ast.VarDecl, declarator: ast.Declarator,
           problems: list[Diagnostic]) -> dict[str, Any] | None:
    comparison_type = decl.type.name == "SamplerComparisonState"
    state: dict[str, Any] = {"filter": "linear", "address": "wrap",
                             "comparison": "less_equal" if comparison_type else None}
    addresses: dict[str, str] = {}
    for entry in declarator.sampler_state or ():
        key, value = entry.name.lower(), _value(entry)
        if key in _IGNORED:
            problems.append(Diagnostic.warning(
                f"'{entry.name}' of sampler '{declarator.name}' is not part of shadergen's "
                "sampler state (filter, address, comparison): the reflection leaves it out",
                entry.span))
            continue
        if value is None:
            problems.append(Diagnostic.error(
                f"'{entry.name}' of sampler '{declarator.name}' takes a state name "
                "(e.g. Wrap, MIN_MAG_MIP_LINEAR)", entry.span))
            continue
        lowered = value.lower()
        if key == "filter":
            comparing = lowered.startswith("comparison_")
            if comparing and not comparison_type:
                problems.append(Diagnostic.error(
                    f"filter '{value}' compares: declare '{declarator.name}' as "
                    "SamplerComparisonState", entry.span))
            state["filter"] = "point" if "point" in lowered and "linear" not in lowered \
                and "anisotropic" not in lowered else "linear"
        elif key in ("addressu", "addressv", "addressw"):
            if lowered in _UNSUPPORTED_ADDRESS:
                problems.append(Diagnostic.error(
                    f"address mode '{value}' of sampler '{declarator.name}': shadergen's "
                    "sampler states have Wrap and Clamp", entry.span))
            elif lowered not in _ADDRESS:
                problems.append(Diagnostic.error(
                    f"unknown address mode '{value}'; expected Wrap or Clamp", entry.span))
            else:
                addresses[entry.name] = _ADDRESS[lowered]
        elif key == "comparisonfunc":
            if not comparison_type:
                problems.append(Diagnostic.error(
                    f"'ComparisonFunc' needs '{declarator.name}' to be a "
                    "SamplerComparisonState", entry.span))
            elif lowered not in _COMPARISONS:
                problems.append(Diagnostic.error(
                    f"comparison '{value}' of sampler '{declarator.name}': shadergen's sampler "
                    "states compare with LESS_EQUAL", entry.span))
        else:
            problems.append(Diagnostic.error(
                f"unknown sampler state '{entry.name}'; known: {', '.join(_KEYS)}",
                entry.span))
    if len(set(addresses.values())) > 1:
        problems.append(Diagnostic.error(
            f"sampler '{declarator.name}' addresses its axes differently "
            f"({', '.join(f'{k} = {v}' for k, v in addresses.items())}); shadergen's sampler "
            "states have one address mode", declarator.span))
    elif addresses:
        state["address"] = next(iter(addresses.values()))
    return state


def surface_sampler_states(unit: ast.TranslationUnit
                           ) -> tuple[dict[str, dict[str, Any]], list[Diagnostic]]:
    """Sampler name -> the reflection state its FX block states; and what is wrong."""
    states: dict[str, dict[str, Any]] = {}
    problems: list[Diagnostic] = []
    for decl in unit.decls:
        if not isinstance(decl, ast.VarDecl) or decl.type.name not in (
                "SamplerState", "SamplerComparisonState"):
            continue
        for declarator in decl.declarators:
            if declarator.sampler_state is not None:
                found = _state(decl, declarator, problems)
                if found is not None:
                    states[declarator.name] = found
    return states, problems
