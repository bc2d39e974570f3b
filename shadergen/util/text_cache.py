"""A least-recently-used cache of what was worked out from texts, bounded by the characters
of the texts it keeps.

The front end keeps per text what depends on the text alone (a file's lines, its reach
scan, its comments, a read file's decoded text): a batch translating many entry points of
the same files, or a build whose surfaces share includes, then works each out once.  The
bound is what keeps a long run — a build of thousands of surfaces, a resident translator —
from holding every file it ever read: the values weigh a few times their text, so a cache of
`budget` characters holds some multiple of that in memory, whatever the run reads.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from collections.abc import Hashable
from typing import Generic, TypeVar

V = TypeVar("V")
MISSING = object()  # what `get` gives for a key it does not hold (a value may be None)
_ALL: weakref.WeakSet[TextCache] = weakref.WeakSet()  # every cache made, for `clear_all`


class TextCache(Generic[V]):
    """Values by key (a text, or a key that holds one), at most `budget` characters of
    texts in all; the least recently used go first, and a text over the budget is not
    kept."""

    def __init__(self, budget: int) -> None:
        self.budget = budget
        self._entries: OrderedDict[Hashable, tuple[V, int]] = OrderedDict()
        self._size = 0
        _ALL.add(self)

    def get(self, key: Hashable) -> V | object:
        """The value kept for `key`, or MISSING."""
        entry = self._entries.get(key)
        if entry is None:
            return MISSING
        self._entries.move_to_end(key)
        return entry[0]

    def put(self, key: Hashable, value: V, size: int) -> None:
        """Keep `value` for `key`, weighing `size` characters (its text's length)."""
        if size > self.budget:
            return
        previous = self._entries.pop(key, None)
        if previous is not None:
            self._size -= previous[1]
        while self._entries and self._size + size > self.budget:
            _, (_, dropped) = self._entries.popitem(last=False)
            self._size -= dropped
        self._entries[key] = (value, size)
        self._size += size

    def clear(self) -> None:
        self._entries.clear()
        self._size = 0

    def __len__(self) -> int:
        return len(self._entries)


def clear_all() -> None:
    """Empty every text cache of the process: what the translate benchmark's cold pass
    does before each shader, so that nothing worked out for another entry point of the
    same file or for a shared include is reused."""
    for cache in list(_ALL):
        cache.clear()
