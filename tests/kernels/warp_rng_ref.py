"""NumPy replicas of Warp 1.19's random numbers (native/rand.h), bit for bit, for the kernel references.

Kernels seed one stream per world and purpose (``newton_stairs.kernels._rng``): ``wp.rand_init(seed, offset)``
with ``offset = world * STREAM_COUNT + stream``. Imported by the kernel tests of this folder (pytest puts it on
``sys.path``).
"""

import numpy as np

from newton_stairs.kernels._rng import STREAM_COUNT

U32 = np.uint64(0xFFFFFFFF)


def pcg(state):
    """``rand_pcg`` on uint32 values held in uint64."""
    b = (state * np.uint64(747796405) + np.uint64(2891336453)) & U32
    c = (((b >> ((b >> np.uint64(28)) + np.uint64(4))) ^ b) * np.uint64(277803737)) & U32
    return (c >> np.uint64(22)) ^ c


def rand_init(seed: int, offsets) -> np.ndarray:
    """``wp.rand_init(seed, offset)`` per offset: ``pcg(seed + pcg(offset))``."""
    offsets = np.asarray(offsets, np.int64).astype(np.uint64) & U32
    return pcg((np.uint64(seed & 0xFFFFFFFF) + pcg(offsets)) & U32)


def warp_randi(seed: int, offsets, n: int) -> np.ndarray:
    """First ``wp.randi(state, 0, n)`` of ``wp.rand_init(seed, offset)`` per offset."""
    return (pcg(rand_init(seed, offsets)) % np.uint64(n)).astype(np.int32)


class WarpRng:
    """``wp.rand_init(seed, world * STREAM_COUNT + stream)`` per world, then successive ``wp.randf`` draws."""

    def __init__(self, seed: int, world_count: int, stream: int):
        self.state = rand_init(seed, np.arange(world_count, dtype=np.int64) * STREAM_COUNT + stream)

    def uniform(self, lo, hi) -> np.ndarray:
        """``wp.randf(state, lo, hi)`` = (hi - lo) * u + lo in float32, u = (pcg(state) >> 8) / 2^24."""
        self.state = pcg(self.state)
        u = (self.state >> np.uint64(8)).astype(np.float32) * np.float32(1.0 / 16777216.0)
        lo, hi = np.float32(lo), np.float32(hi)
        return (hi - lo) * u + lo
