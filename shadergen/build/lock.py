"""One build at a time per manifest: an advisory POSIX lock (fcntl) on a file beside it.

A second build of the same output waits, saying so once, or with `wait=False`
fails at once; it never interleaves its writes with the first one's.  The kernel
drops the lock when its holder exits, killed or not, so a crashed build never
blocks the next.  A POSIX record lock (`lockf`), unlike `flock`, is not inherited
by forked children: generator workers orphaned by a killed build cannot hold it.
The lock file is never written (its mtime stays put, a no-op build changes
nothing under OUT).  Where fcntl is missing (Windows) builds are not serialised.
"""

from __future__ import annotations

import errno
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

from shadergen.util.atomic import remove_stale_temporaries

try:
    import fcntl
except ImportError:  # pragma: no cover - not on POSIX
    fcntl = None


class Busy(Exception):
    """Another build holds the lock and the caller would not wait."""


def lock_path(manifest: Path) -> Path:
    return manifest.parent / f".{manifest.name}.lock"


@contextmanager
def exclusive(manifest: Path, wait: bool, say: Callable[[str], None],
              cancelled: Callable[[], bool]) -> Iterator[None]:
    """Hold the lock for `manifest` for the `with` block.

    Waiting polls, so that Ctrl-C (`cancelled`) stops a waiting build too.
    """
    path = lock_path(manifest)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        if fcntl is not None and not _try(handle):
            if not wait:
                raise Busy(f"another shadergen build is writing {manifest.parent} "
                           f"(it holds {path}); not waiting (--no-wait)")
            say(f"shadergen: waiting for another build of {manifest.parent} to finish\n")
            while not _try(handle):
                if cancelled():
                    raise KeyboardInterrupt
                time.sleep(0.05)
        # a build killed while writing the manifest left its temporary file; with
        # the lock held no other build writes one
        remove_stale_temporaries(manifest)
        yield
    finally:
        os.close(handle)  # closing the last descriptor releases the lock


def _try(handle: int) -> bool:
    try:
        fcntl.lockf(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as error:
        if error.errno in (errno.EACCES, errno.EAGAIN):
            return False
        raise
    return True
