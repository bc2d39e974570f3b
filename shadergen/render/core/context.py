"""The GL context: one headless moderngl context per thread (GL 4.5 core on EGL).

EGL needs no display; Mesa's llvmpipe is fine (compute, geometry and tessellation
stages all work there).
"""

from __future__ import annotations

import threading
from typing import Any


class HarnessError(Exception):
    """The program and the reflection do not fit together, or GL refused something."""


_contexts = threading.local()


def gl_context() -> Any:
    """This thread's moderngl context (GL 4.5 core, headless EGL), created on first use.

    A GL context is current in one thread only; the CLI runs its work on a worker
    thread, tests on the main one, so each thread gets its own.
    """
    context = getattr(_contexts, "context", None)
    if context is None:
        import moderngl
        try:
            context = moderngl.create_standalone_context(backend="egl", require=450)
        except Exception as error:   # moderngl raises plain Exception for EGL failures
            raise HarnessError(f"no headless OpenGL 4.5 context: {error}") from error
        _contexts.context = context
    return context


def gl_strings() -> tuple[str, str]:
    """(GL_RENDERER, GL_VERSION) of this thread's context."""
    info = gl_context().info
    return info["GL_RENDERER"], info["GL_VERSION"]
