"""The state each sampler stands for: filter, address mode, comparison.

HLSL source (outside effect files) cannot state a sampler's state; the application
creates it.  The engine's samplers (templates/engine.hlsli) have fixed states, listed
here and in every variant's reflection (`samplers[].state`), so an engine, the render
harness and a user all read one table.  A sampler the surface declares itself has the
state `null`: the engine sets it.
"""

from __future__ import annotations

from typing import Any

# name -> (filter, address, comparison); comparison None for an ordinary sampler
ENGINE_SAMPLER_STATES: dict[str, tuple[str, str, str | None]] = {
    "samplerLinear": ("linear", "wrap", None),
    "samplerPoint": ("point", "wrap", None),
    "samplerLinearClamp": ("linear", "clamp", None),
    "samplerPointClamp": ("point", "clamp", None),
    "samplerShadow": ("linear", "clamp", "less_equal"),
}


def sampler_state(name: str) -> dict[str, Any] | None:
    """The reflection's `state` of sampler `name`: None where the engine does not fix it."""
    found = ENGINE_SAMPLER_STATES.get(name)
    if found is None:
        return None
    filter_, address, comparison = found
    return {"filter": filter_, "address": address, "comparison": comparison}
