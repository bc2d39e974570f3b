"""Which registers belong to whom, so that resources from different owners never collide.

The engine include's cbuffers and samplers, the surface's own declarations and the
resources a pass declares in its folder (`resources.hlsli`) each have a range per
register class; the reflection repeats this table (`register_ranges`).  D3D11's limits
bound it: 14 cbuffers, 128 textures, 16 samplers, 8 UAVs in a pixel shader.
"""

from __future__ import annotations

import re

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


_REGISTER = re.compile(r"[bcstu][0-9]+", re.IGNORECASE)
_SPACE = re.compile(r"space[0-9]+")


def _profiled(parts: list[str]) -> bool:
    """`register(ps_5_0, t0)`: a shader profile before the register (D3D9-era effects)."""
    return len(parts) >= 2 and _REGISTER.fullmatch(parts[0]) is None \
        and _REGISTER.fullmatch(parts[1]) is not None


def register_word(parts: list[str]) -> str:
    """The register of a `register(...)`'s words (`t0`), after a shader profile if one is
    written: that binds it whatever the profile, as glslang reads it."""
    return parts[1] if _profiled(parts) else parts[0]


def register_problem(parts: list[str]) -> str | None:
    """What is wrong with a `register(...)`'s words, or None: an optional shader profile,
    a class letter (b, c, s, t, u) and a number, then at most a `spaceN`."""
    written = ", ".join(parts)
    rest = parts[1:] if _profiled(parts) else parts
    if not rest or _REGISTER.fullmatch(rest[0]) is None:
        return (f"invalid register '{written}': expected a register class (b, c, s, t or u) "
                "and a number, as in register(t0)")
    if len(rest) > 2 or (len(rest) == 2 and _SPACE.fullmatch(rest[1]) is None):
        return (f"invalid register '{written}': expected register(t0) or "
                "register(t0, space1)")
    return None
