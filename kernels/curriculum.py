"""Terrain-level and command-range curricula, updated on device at reset (prior-knowledge seed, Sec. II-E).

Terrain levels (legged_gym's ``_update_terrain_curriculum``): when a world is reset, before its state is
reset, it moves up one level if it climbed the stairs this episode (``metrics.update_stair_progress``'s
latched ``climbed``), down one level (floor 0) if its base travelled less than half the distance its
command asked for (``distance < 0.5 * command_distance``, distance counted in the commanded direction:
``episode.compute_progress``), else it stays. A world commanded backwards, away from the stairs, that walks
back as asked keeps its level (legged_gym's norm of the travelled distance would move it up on its
pyramids, where every direction meets stairs; here only a climb does). A world at the top level that
climbed again goes to a uniformly random level in [0, L-1], so that the top level does not collect every
world and the easy levels stay visited. The current level is clamped to [0, L-1] before the update.
NaN policy: a non-finite distance or command distance (a world that blew up) leaves the level as it was:
the episode says nothing about the robot's skill.

Command range (the seed: "We enlarge the speed command sampling range once the reward of tracking linear
velocity has reached 80% of its maximum"; initial range [-0.5, 0.5] m/s, each bound moved out by 0.5
m/s; legged_gym's ``update_command_curriculum``): over the worlds reset this step, the mean of
``episode_tracking_sum[w] / max_episode_length`` (the tracking term's per-step average over a full-length
episode, so an early fall counts as low tracking) is compared with ``threshold * max_reward``; at or
above it, ``command_range = [max(lo - step, limit_lo), min(hi + step, limit_hi)]``. The bounds only ever
move outwards: a bound already beyond the limit is left where it is rather than pulled in. The default
``limit = (-1.0, 1.0)`` is the seed's single enlargement of [-0.5, 0.5].
Two kernels so that the mean needs no host sync: one thread per world atomically adds (sum, count) into
a 2-float ``accumulator``, then a single thread decides, widens and zeroes the accumulator. No reset
world (count 0) changes nothing. NaN policy: a non-finite episode sum is left out of both the sum and the
count (a blown-up world says nothing about tracking); the reward kernels already write non-finite terms
as 0, so this is a second line of defence.

Randomness (the random level) reads ``seed`` (1,) from the device (see ``_rng``), so these launches can
be captured in a CUDA graph and replayed.
"""

from __future__ import annotations

from collections.abc import Sequence

import warp as wp

from ._checks import check_array, check_finite, check_non_negative, check_positive
from ._rng import STREAM_TERRAIN_LEVEL, world_rng


@wp.kernel(enable_backward=False)
def update_terrain_levels_kernel(
    reset_mask: wp.array[wp.int32],
    distance: wp.array[float],
    command_distance: wp.array[float],
    climbed: wp.array[wp.int32],
    seed: wp.array[wp.int32],
    num_levels: int,
    # outputs (updated in place)
    level: wp.array[wp.int32],
):
    """Move a reset world's terrain level up, down or (top level climbed) to a random level.

    Launch with dim=(world_count,).
    reset_mask: (world_count,), nonzero = the world is reset this step. distance: [m], base x travelled
    this episode in the commanded x direction, (world_count,). command_distance: [m], |commanded forward
    speed| * episode time, (world_count,). climbed: (world_count,) int32 flag. seed: (1,) device RNG seed.
    num_levels: L >= 1. level: (world_count,) in [0, L-1].
    """
    world = wp.tid()
    if reset_mask[world] == 0:
        return
    d = distance[world]
    c = command_distance[world]
    if not (wp.isfinite(d) and wp.isfinite(c)):
        return  # NaN policy: level unchanged
    current = wp.clamp(level[world], 0, num_levels - 1)
    new_level = current
    if climbed[world] != 0:
        if current >= num_levels - 1:
            state = world_rng(seed, world, STREAM_TERRAIN_LEVEL)
            new_level = wp.randi(state, 0, num_levels)
        else:
            new_level = current + 1
    elif d < 0.5 * c:
        new_level = wp.max(current - 1, 0)
    level[world] = new_level


@wp.kernel(enable_backward=False)
def accumulate_tracking_kernel(
    reset_mask: wp.array[wp.int32],
    episode_tracking_sum: wp.array[float],
    # outputs (accumulated in place)
    accumulator: wp.array[float],
):
    """Add a reset world's episode tracking sum and a count of 1 into ``accumulator``.

    Launch with dim=(world_count,).
    reset_mask: (world_count,), nonzero = reset this step. episode_tracking_sum: [-], the per-step linear
    velocity tracking reward summed over the episode, (world_count,). accumulator: (2,) = (sum, count).
    """
    world = wp.tid()
    if reset_mask[world] == 0:
        return
    value = episode_tracking_sum[world]
    if not wp.isfinite(value):
        return  # NaN policy: not counted
    wp.atomic_add(accumulator, 0, value)
    wp.atomic_add(accumulator, 1, 1.0)


@wp.kernel(enable_backward=False)
def update_command_range_kernel(
    max_episode_length: float,
    threshold: float,
    max_reward: float,
    step: float,
    limit_lo: float,
    limit_hi: float,
    # outputs (updated in place)
    command_range: wp.array[float],
    accumulator: wp.array[float],
):
    """Widen ``command_range`` if the reset worlds' mean per-step tracking reached threshold * max_reward.

    Launch with dim=(1,).
    max_episode_length: [steps]. threshold: [-]. max_reward: the tracking term's per-step maximum.
    step: [m/s]. limit_lo, limit_hi: [m/s]. command_range: [m/s] (2,) = (lo, hi).
    accumulator: (2,) = (sum, count), zeroed here.
    """
    count = accumulator[1]
    if count > 0.0:
        mean = accumulator[0] / (count * max_episode_length)
        if mean >= threshold * max_reward:
            lo = command_range[0]
            hi = command_range[1]
            # min/max with the current bound: widening never pulls a bound that is beyond the limit back in.
            command_range[0] = wp.min(lo, wp.max(lo - step, limit_lo))
            command_range[1] = wp.max(hi, wp.min(hi + step, limit_hi))
    accumulator[0] = 0.0
    accumulator[1] = 0.0


def _check_reset_inputs(reset_mask, name: str, values) -> tuple[int, wp.Device]:
    (world_count,) = check_array("reset_mask", reset_mask, wp.int32, (None,))
    device = reset_mask.device
    check_array(name, values, wp.float32, (world_count,), device)
    return world_count, device


def update_terrain_levels(
    reset_mask: wp.array,
    distance: wp.array,
    command_distance: wp.array,
    climbed: wp.array,
    level: wp.array,
    seed: wp.array,
    *,
    num_levels: int,
) -> None:
    """Terrain curriculum for the worlds being reset (``reset_mask`` != 0); call before their state reset.

    distance: ``wp.array[float]`` (world_count,) [m], base x travelled this episode in the commanded x
    direction (``episode.compute_progress``). command_distance:
    ``wp.array[float]`` (world_count,) [m], |commanded speed| * episode time. climbed: ``wp.array[wp.int32]``
    (world_count,). level: ``wp.array[wp.int32]`` (world_count,), updated in place. seed:
    ``wp.array[wp.int32]`` (1,), read on device. num_levels: L >= 1.
    """
    world_count, device = _check_reset_inputs(reset_mask, "distance", distance)
    check_array("command_distance", command_distance, wp.float32, (world_count,), device)
    check_array("climbed", climbed, wp.int32, (world_count,), device)
    check_array("level", level, wp.int32, (world_count,), device)
    check_array("seed", seed, wp.int32, (1,), device)
    if isinstance(num_levels, bool) or not isinstance(num_levels, int) or num_levels < 1:
        raise ValueError(f"num_levels: must be an int >= 1, got {num_levels!r}")
    if world_count == 0:
        return
    wp.launch(
        update_terrain_levels_kernel,
        dim=world_count,
        inputs=[reset_mask, distance, command_distance, climbed, seed, num_levels],
        outputs=[level],
        device=device,
    )


def update_command_range(
    reset_mask: wp.array,
    episode_tracking_sum: wp.array,
    command_range: wp.array,
    accumulator: wp.array,
    *,
    max_episode_length: float,
    threshold: float = 0.8,
    max_reward: float = 1.0,
    step: float = 0.5,
    limit: Sequence[float] = (-1.0, 1.0),
) -> None:
    """Command curriculum: widen ``command_range`` by ``step`` on both sides (within ``limit``) when the
    reset worlds' mean of ``episode_tracking_sum / max_episode_length`` is >= ``threshold * max_reward``.

    reset_mask: ``wp.array[wp.int32]`` (world_count,). episode_tracking_sum: ``wp.array[float]``
    (world_count,), the finished episodes' sums of the per-step linear tracking reward (read before the
    reset clears them). command_range: ``wp.array[float]`` (2,) = (lo, hi) [m/s], updated in place.
    accumulator: ``wp.array[float]`` (2,), scratch, zero between calls (``wp.zeros``; the second kernel
    zeroes it). max_episode_length: [control steps]. max_reward: the per-step maximum of the summed term
    (1 for the raw exp term, its weight if the sum is weighted). step, limit: [m/s].
    """
    world_count, device = _check_reset_inputs(reset_mask, "episode_tracking_sum", episode_tracking_sum)
    check_array("command_range", command_range, wp.float32, (2,), device)
    check_array("accumulator", accumulator, wp.float32, (2,), device)
    max_episode_length = check_positive("max_episode_length", max_episode_length)
    threshold = check_finite("threshold", threshold)
    max_reward = check_positive("max_reward", max_reward)
    step = check_non_negative("step", step)
    limit_lo, limit_hi = _check_limit(limit)
    if world_count == 0:
        return
    wp.launch(
        accumulate_tracking_kernel,
        dim=world_count,
        inputs=[reset_mask, episode_tracking_sum],
        outputs=[accumulator],
        device=device,
    )
    wp.launch(
        update_command_range_kernel,
        dim=1,
        inputs=[max_episode_length, threshold, max_reward, step, limit_lo, limit_hi],
        outputs=[command_range, accumulator],
        device=device,
    )


def _check_limit(limit) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in limit)
    except (TypeError, ValueError):
        raise ValueError(f"limit: expected (lo, hi) [m/s], got {limit!r}") from None
    lo = check_finite("limit", lo)
    hi = check_finite("limit", hi)
    if hi < lo:
        raise ValueError(f"limit: expected lo <= hi, got {limit!r}")
    return lo, hi
