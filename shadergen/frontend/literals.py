"""The values of HLSL's integer literal spellings, by C's rules (as FXC, DXC and glslang
read them): `0x` hexadecimal, `0b` binary, a leading `0` octal, otherwise decimal; the
`u`/`l` suffixes name the type, not the value.  Python's `int(text, 0)` differs: it
rejects `010`, where C reads 8."""

from __future__ import annotations

import re

_OCTAL = re.compile(r"0[0-9]+")
_SUFFIX = "uUlL"
# The characters after a leading `0` of a spelling that is binary or octal.
_BINARY_OR_OCTAL = frozenset("bB0123456789")


def _digits(text: str) -> str:
    """The literal without its suffix."""
    return text.rstrip(_SUFFIX)


def kept_as_written(text: str) -> bool:
    """Whether an integer literal's spelling is neither binary (which the tree holds as hex)
    nor octal (whose digits 8 and 9 are an error): its node then holds the text as it is."""
    return text[0] != "0" or text[1:2] not in _BINARY_OR_OCTAL


def bad_octal_digit(text: str) -> str | None:
    """The first digit an octal spelling (`0` then digits) cannot hold, or None."""
    body = _digits(text)
    if _OCTAL.fullmatch(body) is None:
        return None
    return next((d for d in body if d in "89"), None)


def int_value(text: str) -> int:
    """The value of an integer literal's text; ValueError if it is not one."""
    body = _digits(text)
    if _OCTAL.fullmatch(body) is not None:
        return int(body, 8)
    return int(body, 0)
