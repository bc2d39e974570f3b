"""The sparse work of the VCT volumes: per anisotropic level, the list of its non-empty
2x2x2 blocks (shaders/blocks.hlsli), so that the optimised mip kernel's threads land on
occupied voxels only (llvmpipe runs a vector of lanes whenever one of them is busy: a
sweep over the whole volume pays for the empty lanes beside each wall).

Each injection begins a generation: shaders/list_blocks.cs.hlsl stamps the blocks that
hold a voxel and the 4x4x4 bricks that hold a block (`stamps` 0 and 1, r32ui, the
generation that last found each non-empty) and lists each once; the optimised mip
kernel lists each level's from the one below (from the bricks up).  The lists are kept
for two generations (by parity), so that a changed scene's blocks that emptied -- in the
previous generation's lists but not stamped now -- are zeroed; what no list names is
zero already.  `covered` says which lists cover every non-zero voxel of the anisotropic
volumes: `EMPTY` (none is), a generation, or `UNKNOWN` (the volumes are cleared whole).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from shadergen.render.vct.clear import clear_level

EMPTY = 0
UNKNOWN = -1
ROW = 65536  # threads in one row of a list's dispatch (shaders/blocks.hlsli `listEntry`)


def list_threads(count: int) -> tuple[int, int, int]:
    """The dispatch of `count` threads over a list: rows of ROW (GL allows 65535 work
    groups along an axis; a 256^3 volume's injection runs 16M threads)."""
    return (min(count, ROW), -(-count // ROW), 1)


class BlockLists:
    """Stamps, lists and list lengths of `levels` levels of blocks, the first (N/2)^3."""

    def __init__(self, ctx: Any, voxels: int, levels: int, keep: list[Any]) -> None:
        self.sizes = [max(voxels >> (k + 1), 1) for k in range(levels)]
        self.stamps = [ctx.texture3d((s, s, s), 1, dtype="u4") for s in self.sizes]
        for stamp in self.stamps:
            clear_level(stamp)
        self.lists = [[ctx.buffer(reserve=4 * s ** 3) for s in self.sizes] for _ in range(2)]
        self.counts = [ctx.buffer(reserve=4 * levels) for _ in range(2)]
        keep += [*self.stamps, *self.lists[0], *self.lists[1], *self.counts]
        self.generation = 0
        self.complete = 0       # the latest generation whose lists of every level are made
        self.covered = EMPTY

    def begin(self) -> int:
        """A new generation (an injection): its lists start empty."""
        self.generation += 1
        self.counts[self.generation % 2].write(bytes(4 * len(self.sizes)))
        return self.generation

    def count(self, level: int, generation: int) -> int:
        data = self.counts[generation % 2].read(4, offset=4 * level)
        return int(np.frombuffer(data, np.uint32)[0])

    def list(self, level: int, generation: int) -> Any:
        return self.lists[generation % 2][min(level, len(self.sizes) - 1)]

    def counts_of(self, generation: int) -> Any:
        return self.counts[generation % 2]

    def stale(self) -> int | None:
        """The generation whose lists name the voxels to zero before this generation's
        optimised mips (None: nothing to zero); UNKNOWN: clear the volumes whole."""
        g = self.generation
        if self.covered in (EMPTY, g):
            return None
        return g - 1 if self.covered == g - 1 else UNKNOWN
