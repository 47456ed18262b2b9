"""curriculum: terrain levels and the command range, against NumPy references (RNG replicated bitwise)."""

import numpy as np
import pytest
import warp as wp
from warp_rng_ref import warp_randi

from newton_stairs.kernels._rng import STREAM_COUNT, STREAM_TERRAIN_LEVEL
from newton_stairs.kernels.curriculum import update_command_range, update_terrain_levels
from newton_stairs.kernels.resets import advance_seed

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
LEVEL_COUNT = 10


def reference_levels(reset_mask, distance, command_distance, climbed, level, seed):
    """legged_gym's terrain curriculum with this module's NaN rule (non-finite distance -> unchanged)."""
    out = level.copy()
    worlds = np.arange(level.shape[0])
    random_level = warp_randi(seed, worlds * STREAM_COUNT + STREAM_TERRAIN_LEVEL, LEVEL_COUNT)
    for w in worlds:
        if not reset_mask[w] or not (np.isfinite(distance[w]) and np.isfinite(command_distance[w])):
            continue
        current = int(np.clip(level[w], 0, LEVEL_COUNT - 1))
        if climbed[w]:
            out[w] = random_level[w] if current == LEVEL_COUNT - 1 else current + 1
        elif distance[w] < np.float32(0.5) * command_distance[w]:
            out[w] = max(current - 1, 0)
        else:
            out[w] = current
    return out


def random_episode_ends(rng, world_count):
    command_distance = rng.uniform(0.0, 20.0, world_count).astype(np.float32)
    return {
        "reset_mask": (rng.random(world_count) < 0.6).astype(np.int32),
        "distance": (command_distance * rng.uniform(-0.2, 1.2, world_count)).astype(np.float32),
        "command_distance": command_distance,
        "climbed": (rng.random(world_count) < 0.4).astype(np.int32),
        # a quarter of the worlds sit on the top level, so the random-level rule is exercised
        "level": np.where(rng.random(world_count) < 0.25, LEVEL_COUNT - 1, rng.integers(0, LEVEL_COUNT, world_count)),
    }


def run_levels(d, device, seed=0):
    level = wp.array(d["level"].astype(np.int32), device=device)
    update_terrain_levels(
        *(wp.array(d[k], device=device) for k in ("reset_mask", "distance", "command_distance", "climbed")),
        level,
        wp.array([seed], dtype=wp.int32, device=device),
        num_levels=LEVEL_COUNT,
    )
    return level.numpy()


def test_backward_command_walked_back_keeps_its_level(device):
    """compute_progress -> update_terrain_levels: a world commanded backwards (away from the stairs) that
    walked back as asked keeps its level; one that stood still, or walked forward against the command
    without climbing, moves down; a forward world that walked on without climbing keeps its level."""
    from newton_stairs.kernels.episode import compute_progress

    x = np.array([-2.0, 0.0, 2.0, 2.0], np.float32)
    v = np.array([-0.5, -0.5, -0.5, 0.5], np.float32)
    poses = np.zeros((4, 7), np.float32)
    poses[:, 0], poses[:, 2], poses[:, 6] = x, 0.5, 1.0
    commands = np.zeros((4, 3), np.float32)
    commands[:, 0] = v
    distance = wp.zeros(4, dtype=wp.float32, device=device)
    command_distance = wp.zeros(4, dtype=wp.float32, device=device)
    compute_progress(
        wp.array(poses, dtype=wp.transform, device=device),
        wp.zeros(4, dtype=wp.float32, device=device),
        wp.array(commands, device=device),
        wp.full(4, 200, dtype=wp.int32, device=device),  # 4 s: 2 m asked for
        distance,
        command_distance,
        dt=0.02,
    )
    level = wp.full(4, 3, dtype=wp.int32, device=device)
    update_terrain_levels(
        wp.ones(4, dtype=wp.int32, device=device),
        distance,
        command_distance,
        wp.zeros(4, dtype=wp.int32, device=device),
        level,
        wp.zeros(1, dtype=wp.int32, device=device),
        num_levels=LEVEL_COUNT,
    )
    np.testing.assert_array_equal(level.numpy(), [3, 2, 2, 3])


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_terrain_levels_match_reference(device, world_count):
    rng = np.random.default_rng(world_count)
    d = random_episode_ends(rng, world_count)
    for seed in (0, 12345):
        want = reference_levels(
            *(d[k] for k in ("reset_mask", "distance", "command_distance", "climbed")), d["level"], seed
        )
        np.testing.assert_array_equal(run_levels(d, device, seed), want)


def test_terrain_level_rules(device):
    """One world per rule; command distance 10 m, so 'too short' means < 5 m (strict).

    0: climbed at level 3 -> 4.  1: 4.9 m at level 3 -> 2.  2: exactly 5 m -> stays 3.  3: 4.9 m at
    level 0 -> stays 0 (floor).  4: climbed beats too short -> 4.  5: not reset -> untouched (3).
    6: 8 m -> stays 3.  7: NaN distance and climbed -> unchanged 3.  8: inf command distance -> 3.
    9: level -4 (out of range), too short -> clamped to 0, floor 0.  10: level 42, stays -> clamped to 9.
    """
    d = {
        "reset_mask": np.array([1, 1, 1, 1, 1, 0, 1, 1, 1, 1, 1], np.int32),
        "distance": np.float32([0.0, 4.9, 5.0, 4.9, 1.0, 0.0, 8.0, np.nan, 1.0, 1.0, 8.0]),
        "command_distance": np.float32([10.0] * 8 + [np.inf, 10.0, 10.0]),
        "climbed": np.array([1, 0, 0, 0, 1, 1, 0, 1, 0, 0, 0], np.int32),
        "level": np.array([3, 3, 3, 0, 3, 3, 3, 3, 3, -4, 42]),
    }
    np.testing.assert_array_equal(run_levels(d, device), [4, 2, 3, 0, 4, 3, 3, 3, 3, 0, 9])


def test_top_level_climbers_are_spread(device):
    """1024 worlds that all climbed the top level land on every level in [0, L-1], near-uniformly,
    and a different device seed gives a different assignment."""
    n = 1024
    d = {
        "reset_mask": np.ones(n, np.int32),
        "distance": np.full(n, 10.0, np.float32),
        "command_distance": np.full(n, 10.0, np.float32),
        "climbed": np.ones(n, np.int32),
        "level": np.full(n, LEVEL_COUNT - 1),
    }
    first = run_levels(d, device, seed=1)
    counts = np.bincount(first, minlength=LEVEL_COUNT)
    assert counts.shape == (LEVEL_COUNT,) and counts.min() > 60 and counts.max() < 150, counts
    assert not np.array_equal(first, run_levels(d, device, seed=2))


def test_single_level(device):
    """L = 1: a top-level climber draws from [0, 0]; too short stays at the floor."""
    level = wp.array([0, 0], dtype=wp.int32, device=device)
    update_terrain_levels(
        wp.array([1, 1], dtype=wp.int32, device=device),
        wp.array([1.0, 0.0], dtype=float, device=device),
        wp.array([1.0, 1.0], dtype=float, device=device),
        wp.array([1, 0], dtype=wp.int32, device=device),
        level,
        wp.zeros(1, dtype=wp.int32, device=device),
        num_levels=1,
    )
    np.testing.assert_array_equal(level.numpy(), [0, 0])


def run_range(device, sums, reset_mask, command_range=(-0.5, 0.5), max_episode_length=10, **kwargs):
    cmd = wp.array(np.float32(command_range), device=device)
    acc = wp.zeros(2, dtype=float, device=device)
    update_command_range(
        wp.array(np.asarray(reset_mask, np.int32), device=device),
        wp.array(np.float32(sums), device=device),
        cmd,
        acc,
        max_episode_length=max_episode_length,
        **kwargs,
    )
    return cmd.numpy(), acc.numpy()


def reference_range(sums, reset_mask, command_range, max_episode_length, threshold=0.8, step=0.5, limit=(-1, 1)):
    sums = np.asarray(sums, np.float64)
    take = (np.asarray(reset_mask) != 0) & np.isfinite(sums)
    lo, hi = command_range
    if take.any() and sums[take].mean() / max_episode_length >= threshold:
        lo, hi = min(lo, max(lo - step, limit[0])), max(hi, min(hi + step, limit[1]))
    return np.float32([lo, hi])


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_command_range_matches_reference(device, world_count):
    """Per-step tracking means drawn around the threshold, so both outcomes occur over the seeds."""
    outcomes = set()
    for seed in range(6):
        rng = np.random.default_rng(1000 * world_count + seed)
        sums = rng.uniform(0.65, 0.95, world_count) * 1000.0
        reset_mask = rng.random(world_count) < 0.5
        reset_mask[0] = True
        got, acc = run_range(device, sums, reset_mask, max_episode_length=1000, limit=(-2.0, 2.0))
        want = reference_range(sums, reset_mask, (-0.5, 0.5), 1000, limit=(-2.0, 2.0))
        np.testing.assert_array_equal(got, want)
        np.testing.assert_array_equal(acc, 0.0)
        outcomes.add(bool(got[1] > 0.5))
    assert outcomes == {True, False}


def test_command_range_threshold_is_inclusive(device):
    """Mean per-step tracking exactly 0.8 (sums of 8 over 10 steps, float32-exact) widens the range;
    0.79 does not."""
    got, _ = run_range(device, [8.0, 8.0, 8.0], [1, 1, 1])
    np.testing.assert_array_equal(got, [-1.0, 1.0])
    got, _ = run_range(device, [7.9, 7.9], [1, 1])
    np.testing.assert_array_equal(got, [-0.5, 0.5])


def test_command_range_max_reward_scales_threshold(device):
    """A weighted sum (weight 2, so max 2 per step): a mean of 1.7 per step is >= 0.8 * 2 = 1.6."""
    got, _ = run_range(device, [17.0], [1], max_reward=2.0)
    np.testing.assert_array_equal(got, [-1.0, 1.0])
    got, _ = run_range(device, [15.0], [1], max_reward=2.0)
    np.testing.assert_array_equal(got, [-0.5, 0.5])


def test_command_range_limits(device):
    """Widening stops at the limit; a bound already beyond the limit is not pulled back in."""
    got, _ = run_range(device, [10.0], [1], command_range=(-0.8, 0.9), limit=(-1.0, 1.0))
    np.testing.assert_array_equal(got, [-1.0, 1.0])
    got, _ = run_range(device, [10.0], [1], command_range=(-1.0, 1.0), limit=(-1.0, 1.0))
    np.testing.assert_array_equal(got, [-1.0, 1.0])
    got, _ = run_range(device, [10.0], [1], command_range=(-3.0, 0.5), limit=(-1.0, 1.0))
    np.testing.assert_array_equal(got, [-3.0, 1.0])
    got, _ = run_range(device, [10.0], [1], command_range=(0.0, 0.5), step=0.25, limit=(0.0, 2.0))
    np.testing.assert_array_equal(got, [0.0, 0.75])


def test_command_range_no_reset_world(device):
    """No world reset this step: nothing changes, even when the (unreset) sums are high."""
    got, acc = run_range(device, [10.0, 10.0], [0, 0])
    np.testing.assert_array_equal(got, [-0.5, 0.5])
    np.testing.assert_array_equal(acc, 0.0)


def test_command_range_ignores_unreset_and_nonfinite_sums(device):
    """Only reset worlds count, and a NaN/inf sum is left out of both the sum and the count: the mean
    of the remaining reset worlds is 0.9 -> widen (a NaN in the mean would never widen)."""
    got, _ = run_range(device, [9.0, 0.0, np.nan, np.inf, 9.0], [1, 0, 1, 1, 1])
    np.testing.assert_array_equal(got, [-1.0, 1.0])
    got, _ = run_range(device, [np.nan], [1])
    np.testing.assert_array_equal(got, [-0.5, 0.5])


def test_captured_graph_replays_fresh(device):
    """Graph capture of a reset-time curriculum update plus ``advance_seed``: each replay reads the device
    seed (0, then 1), so top-level climbers get fresh random levels, and the command range widens once per
    replay from what the previous replay left, because the accumulator was zeroed in between."""
    n = 256
    d = {
        "reset_mask": np.ones(n, np.int32),
        "distance": np.full(n, 10.0, np.float32),
        "command_distance": np.full(n, 10.0, np.float32),
        "climbed": np.ones(n, np.int32),
        "level": np.full(n, LEVEL_COUNT - 1),
    }
    arrays = {
        k: wp.array(v.astype(np.int32 if v.dtype.kind == "i" else np.float32), device=device) for k, v in d.items()
    }
    seed = wp.zeros(1, dtype=wp.int32, device=device)
    tracking = wp.full(n, 9.0, dtype=float, device=device)
    cmd = wp.array(np.float32([-0.5, 0.5]), device=device)
    acc = wp.zeros(2, dtype=float, device=device)
    fresh_level = wp.empty(n, dtype=wp.int32, device=device)

    def step():
        wp.copy(arrays["level"], fresh_level)  # every replay starts from the top level
        update_terrain_levels(
            *(arrays[k] for k in ("reset_mask", "distance", "command_distance", "climbed")),
            arrays["level"],
            seed,
            num_levels=LEVEL_COUNT,
        )
        update_command_range(arrays["reset_mask"], tracking, cmd, acc, max_episode_length=10, limit=(-2.0, 2.0))
        advance_seed(seed)

    wp.copy(fresh_level, arrays["level"])
    with wp.ScopedCapture(device=device) as capture:
        step()
    want_args = (d["reset_mask"], d["distance"], d["command_distance"], d["climbed"], d["level"])
    for replay in range(2):
        wp.capture_launch(capture.graph)
        np.testing.assert_array_equal(arrays["level"].numpy(), reference_levels(*want_args, seed=replay))
        np.testing.assert_array_equal(cmd.numpy(), [-0.5 - 0.5 * (replay + 1), 0.5 + 0.5 * (replay + 1)])
    assert seed.numpy()[0] == 2


def test_launcher_validation(device):
    n = 7
    f = wp.zeros(n, dtype=float, device=device)
    i = wp.zeros(n, dtype=wp.int32, device=device)
    seed = wp.zeros(1, dtype=wp.int32, device=device)
    with pytest.raises(ValueError, match=r"^distance: expected shape \(7,\), got \(6,\)"):
        update_terrain_levels(i, f[:6], f, i, i, seed, num_levels=3)
    with pytest.raises(ValueError, match="^climbed: expected dtype int32, got float32"):
        update_terrain_levels(i, f, f, f, i, seed, num_levels=3)
    with pytest.raises(ValueError, match=r"^seed: expected shape \(1,\), got \(2,\)"):
        update_terrain_levels(i, f, f, i, i, wp.zeros(2, dtype=wp.int32, device=device), num_levels=3)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="^num_levels: must be an int >= 1"):
            update_terrain_levels(i, f, f, i, i, seed, num_levels=bad)

    two = wp.zeros(2, dtype=float, device=device)
    with pytest.raises(ValueError, match=r"^command_range: expected shape \(2,\), got \(3,\)"):
        update_command_range(i, f, wp.zeros(3, dtype=float, device=device), two, max_episode_length=10)
    with pytest.raises(ValueError, match="^accumulator: expected dtype float32, got int32"):
        update_command_range(i, f, two, wp.zeros(2, dtype=wp.int32, device=device), max_episode_length=10)
    with pytest.raises(ValueError, match="^episode_tracking_sum: expected dtype float32"):
        update_command_range(i, i, two, two, max_episode_length=10)
    with pytest.raises(ValueError, match="^max_episode_length: must be > 0"):
        update_command_range(i, f, two, two, max_episode_length=0)
    with pytest.raises(ValueError, match="^max_reward: must be > 0"):
        update_command_range(i, f, two, two, max_episode_length=10, max_reward=0.0)
    with pytest.raises(ValueError, match="^step: must be >= 0"):
        update_command_range(i, f, two, two, max_episode_length=10, step=-0.5)
    with pytest.raises(ValueError, match="^threshold: must be finite"):
        update_command_range(i, f, two, two, max_episode_length=10, threshold=float("nan"))
    for bad in ((1.0, -1.0), (0.0,), (0.0, float("inf")), 1.0):
        with pytest.raises(ValueError, match="^limit: "):
            update_command_range(i, f, two, two, max_episode_length=10, limit=bad)
