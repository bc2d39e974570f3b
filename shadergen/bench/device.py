"""The machine a benchmark ran on, as strings for its table and JSON."""

from __future__ import annotations

import os
import platform


def cpu_name() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def host() -> dict[str, str]:
    """CPU, core count and Python: every benchmark records these."""
    return {"cpu": cpu_name(), "cores": str(os.cpu_count()),
            "python": platform.python_version()}


def gl() -> dict[str, str]:
    """GL_RENDERER and GL_VERSION of the render core's context (llvmpipe here)."""
    from shadergen.render.core.context import gl_context

    info = gl_context().info
    return {"gl_renderer": info["GL_RENDERER"], "gl_version": info["GL_VERSION"]}


def tool_version(name: str) -> str:
    """The first line a tool (glslangValidator, spirv-opt, ...) prints for `--version`."""
    import subprocess

    from shadergen.tools.glslang import find_tool

    tool = find_tool(name)
    run = subprocess.run([tool.path, "--version"], capture_output=True, env=tool.env, text=True)
    lines = [line.strip() for line in (run.stdout + run.stderr).splitlines() if line.strip()]
    return lines[0].split(":", 1)[-1].strip() if lines else "unknown"
