"""shadergen: surface shaders to minimal per-pass, per-mesh HLSL and GLSL."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from shadergen.util.version import __version__

__all__ = ["check", "parse", "__version__"]

if TYPE_CHECKING:
    from shadergen.frontend.parse import parse
    from shadergen.semantics.check import check


def __getattr__(name: str) -> Any:
    """`shadergen.parse`/`check` load the front end on first use, so that commands which
    need no parsing (a no-op rebuild) start without importing Lark."""
    if name == "parse":
        from shadergen.frontend.parse import parse

        return parse
    if name == "check":
        from shadergen.semantics.check import check

        return check
    raise AttributeError(f"module 'shadergen' has no attribute {name!r}")
