"""The process's Ctrl-C flag, in a module of its own: the command line sets it, the build
and the merge poll it, and a command that builds nothing (`translate`) need not import
the build driver to have it."""

from __future__ import annotations

import threading

# Set on Ctrl-C: the build stops at the next surface, writes no manifest and no cache
# entry it has not finished, and raises KeyboardInterrupt.
CANCELLED = threading.Event()
