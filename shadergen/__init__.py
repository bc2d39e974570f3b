"""shadergen: surface shaders to minimal per-pass, per-mesh HLSL and GLSL."""

from __future__ import annotations

__version__ = "0.1.0"

from .frontend import check, parse  # noqa: E402

__all__ = ["check", "parse", "__version__"]
