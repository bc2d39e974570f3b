"""Which registers belong to whom, so that resources from different owners never collide.

The engine include's cbuffers and samplers, the surface's own declarations and the
resources a pass declares in its folder (`resources.hlsli`) each have a range per
register class; the reflection repeats this table (`register_ranges`).  D3D11's limits
bound it: 14 cbuffers, 128 textures, 16 samplers, 8 UAVs in a pixel shader.
"""

from __future__ import annotations

# owner -> register class -> inclusive (first, last)
REGISTER_RANGES: dict[str, dict[str, tuple[int, int]]] = {
    "engine": {"b": (0, 3), "s": (0, 4)},        # b2 is the surface's ShaderConstant block
    "surface": {"b": (8, 13), "t": (0, 63), "s": (5, 11), "u": (0, 3)},
    "pass": {"b": (4, 7), "t": (64, 127), "s": (12, 15), "u": (4, 7)},
}


def owner_of(register: str) -> str | None:
    """The owner whose range holds `register` (`t64` -> "pass"), or None outside every range."""
    cls, number = register[:1], register[1:]
    if not number.isdigit():
        return None
    for owner, ranges in REGISTER_RANGES.items():
        low, high = ranges.get(cls, (1, 0))
        if low <= int(number) <= high:
            return owner
    return None


def describe(owner: str) -> str:
    """`b4-b7, t64-t127, ...`: a range for messages."""
    return ", ".join(f"{c}{lo}-{c}{hi}" for c, (lo, hi) in REGISTER_RANGES[owner].items())
