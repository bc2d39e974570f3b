"""Golden-file testing of a user's surfaces: the `shader_golden` pytest fixture.

Installed with the package as a pytest plugin (entry point `pytest11`), so a project
that depends on shadergen has the fixture and `pytest --update-golden` at once.
"""

from shadergen.testing.golden import HdrTolerance, ShaderGolden, Tolerance

__all__ = ["HdrTolerance", "ShaderGolden", "Tolerance"]
