"""Per-world random streams seeded from a device array, for graph-capturable randomness (private).

A kernel that draws random numbers reads its seed from ``seed: wp.array[wp.int32]`` of shape (1,) rather
than from a launch argument: a captured CUDA graph freezes launch arguments, so a Python-int seed would
replay the same draws at every replay, while a device seed that ``resets.advance_seed`` increments inside
the graph gives fresh draws each time.

Every kernel that draws uses its own stream index, so two kernels that run in the same step with the same
seed value (terrain level, reset noise, pushes) draw independent numbers for the same world instead of
the same ones: ``wp.rand_init(seed, offset)`` is ``pcg(seed + pcg(offset))`` (Warp 1.19 ``rand.h``), so
equal (seed, offset) pairs give equal streams.
"""

import warp as wp

STREAM_COUNT = wp.constant(4)
"""Streams reserved per world; offsets are ``world * STREAM_COUNT + stream``."""

STREAM_TERRAIN_LEVEL = wp.constant(0)
"""``curriculum.update_terrain_levels``: the random level of a world that climbed the top level."""

STREAM_RESET = wp.constant(1)
"""``resets.reset_worlds``: spawn noise and commands."""

STREAM_PUSH = wp.constant(2)
"""``resets.apply_pushes``: push velocities."""

STREAM_TERRAIN_LANE = wp.constant(3)
"""``stairs_layout.choose_stair_lanes``: the riser count of a reset world's staircase."""


@wp.func
def world_rng(seed: wp.array[wp.int32], world: int, stream: int) -> wp.uint32:
    """RNG state of ``world``'s ``stream`` for the current device seed."""
    return wp.rand_init(seed[0], world * STREAM_COUNT + stream)
