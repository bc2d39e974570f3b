"""The command line (`shadergen.cli.main:main`), one module per command."""
