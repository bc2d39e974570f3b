"""shadergen: surface shaders to minimal per-pass, per-mesh HLSL and GLSL."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = ["check", "parse", "__version__"]

if TYPE_CHECKING:
    from .frontend import check, parse


def __getattr__(name: str) -> Any:
    """`shadergen.parse`/`check` load the front end on first use, so that commands which
    need no parsing (a no-op rebuild) start without importing Lark."""
    if name in ("check", "parse"):
        from . import frontend

        return getattr(frontend, name)
    raise AttributeError(f"module 'shadergen' has no attribute {name!r}")
