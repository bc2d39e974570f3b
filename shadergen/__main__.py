"""`python -m shadergen` runs the command line."""

import sys

from shadergen.cli.main import main

sys.exit(main())
