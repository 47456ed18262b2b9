"""resets: world resets, done flags, pushes and the device seed, against NumPy references.

The random draws are checked bitwise-or-1-ulp against a NumPy replica of Warp 1.19's PCG generator
(``native/rand.h``), with the draw order that the module docstring documents; the statistical tests
(bounds, spread) say what the numbers mean independently of that replica.
"""

import numpy as np
import pytest
import warp as wp
from warp_rng_ref import WarpRng

from newton_stairs.kernels._rng import STREAM_PUSH, STREAM_RESET
from newton_stairs.kernels.resets import advance_seed, apply_pushes, compute_dones, reset_worlds, solver_world_mask

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
JOINT_COUNT = 8
COORDS = 7 + JOINT_COUNT
DOFS = 6 + JOINT_COUNT
FILL = -7.0
NOISE = {"spawn_xy_noise": 0.3, "spawn_yaw_noise": 0.6, "joint_pos_noise": 0.1}
RANGES = {"lin_vel_y_range": (-0.2, 0.3), "yaw_rate_range": (-0.5, 0.5)}
COMMAND_RANGE = (-0.5, 1.0)


def quat_mul(a, b):
    """Hamilton product of (n, 4) quaternions (x, y, z, w), float64."""
    ax, ay, az, aw = np.moveaxis(np.asarray(a, np.float64), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.asarray(b, np.float64), -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def random_spawn(rng, npref):
    """A spawn state: base 0.8 m up with a small resting pitch (not identity), joints at some pose."""
    q = np.zeros(COORDS, np.float32)
    q[:3] = [0.2, -0.1, 0.8]
    q[3:7] = npref.quat_from_rpy(0.0, 0.1, 0.0)[0]
    q[7:] = rng.uniform(-0.5, 0.5, JOINT_COUNT)
    return q


def reference_reset(mask, spawn_q, seed, joint_q, joint_qd, commands, episode_length, joint_start=7):
    """The module's reset in NumPy with the documented draw order."""
    world_count = mask.shape[0]
    rng = WarpRng(seed, world_count, STREAM_RESET)
    n = NOISE
    dx = rng.uniform(-n["spawn_xy_noise"], n["spawn_xy_noise"])
    dy = rng.uniform(-n["spawn_xy_noise"], n["spawn_xy_noise"])
    yaw = rng.uniform(-n["spawn_yaw_noise"], n["spawn_yaw_noise"]).astype(np.float64)
    joint_noise = np.stack(
        [rng.uniform(-n["joint_pos_noise"], n["joint_pos_noise"]) for _ in range(joint_start, COORDS)], axis=-1
    ).reshape(world_count, COORDS - joint_start)
    cmd = np.stack(
        [
            rng.uniform(*COMMAND_RANGE),
            rng.uniform(*RANGES["lin_vel_y_range"]),
            rng.uniform(*RANGES["yaw_rate_range"]),
        ],
        axis=-1,
    )
    q_yaw = np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2), np.cos(yaw / 2)], axis=-1)

    joint_q, joint_qd = joint_q.astype(np.float64), joint_qd.astype(np.float64)
    commands, episode_length = commands.copy(), episode_length.copy()
    active = mask != 0
    spawn = np.tile(spawn_q.astype(np.float64), (world_count, 1))
    spawn[:, 0] += dx
    spawn[:, 1] += dy
    spawn[:, 3:7] = quat_mul(q_yaw, spawn_q[3:7])
    spawn[:, joint_start:] += joint_noise
    joint_q[active] = spawn[active]
    joint_qd[active] = 0.0
    commands[active] = cmd[active]
    episode_length[active] = 0
    return joint_q, joint_qd, commands, episode_length


def random_state(rng, world_count):
    return {
        "joint_q": rng.normal(size=(world_count, COORDS)).astype(np.float32),
        "joint_qd": rng.normal(size=(world_count, DOFS)).astype(np.float32),
        "commands": rng.normal(size=(world_count, 3)).astype(np.float32),
        "episode_length": rng.integers(0, 1000, world_count).astype(np.int32),
    }


def run_reset(mask, spawn_q, seed, state, device, noise=NOISE, ranges=RANGES, command_range=COMMAND_RANGE, **kw):
    arrays = {k: wp.array(v, device=device) for k, v in state.items()}
    reset_worlds(
        wp.array(mask.astype(np.int32), device=device),
        wp.array([seed], dtype=wp.int32, device=device),
        wp.array(spawn_q, device=device),
        arrays["joint_q"],
        arrays["joint_qd"],
        arrays["commands"],
        wp.array(np.float32(command_range), device=device),
        arrays["episode_length"],
        **noise,
        **ranges,
        **kw,
    )
    return [arrays[k].numpy() for k in ("joint_q", "joint_qd", "commands", "episode_length")]


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_reset_worlds_matches_reference(device, npref, world_count):
    rng = np.random.default_rng(world_count)
    spawn_q = random_spawn(rng, npref)
    state = random_state(rng, world_count)
    mask = rng.random(world_count) < 0.5
    mask[0] = True
    for seed in (0, -77):
        got = run_reset(mask, spawn_q, seed, state, device)
        want = reference_reset(mask, spawn_q, seed, *state.values())
        for g, w in zip(got, want, strict=True):
            np.testing.assert_allclose(g, w, rtol=1e-6, atol=1e-6)


def test_reset_noise_bounds_and_spread(device):
    """Identity spawn orientation (Newton's default): the base quaternion is a pure yaw about z, the
    brief's 'replaced by a yaw'; every noise lies in its interval and fills most of it."""
    n = 1024
    spawn_q = np.zeros(COORDS, np.float32)
    spawn_q[2], spawn_q[6] = 0.8, 1.0
    q, qd, cmd, length = run_reset(np.ones(n, bool), spawn_q, 3, random_state(np.random.default_rng(0), n), device)
    yaw = 2.0 * np.arctan2(q[:, 5], q[:, 6])
    np.testing.assert_array_equal(q[:, 3:5], 0.0)
    np.testing.assert_allclose(np.linalg.norm(q[:, 3:7], axis=1), 1.0, rtol=1e-6)
    np.testing.assert_array_equal(q[:, 2], np.float32(0.8))
    for values, half in ((q[:, 0], 0.3), (q[:, 1], 0.3), (yaw, 0.6), (q[:, 7:].ravel(), 0.1)):
        assert np.all(np.abs(values) <= half * (1 + 1e-6))
        assert values.min() < -0.95 * half and values.max() > 0.95 * half
    for column, (lo, hi) in zip(cmd.T, (COMMAND_RANGE, *RANGES.values()), strict=True):
        assert column.min() >= lo and column.max() <= hi
        assert column.min() < lo + 0.05 * (hi - lo) and column.max() > hi - 0.05 * (hi - lo)
    np.testing.assert_array_equal(qd, 0.0)
    np.testing.assert_array_equal(length, 0)


def test_reset_without_noise_is_the_spawn_state(device, npref):
    """Zero noise and equal range bounds: joint_q is spawn_q (orientation included, exact up to the
    float32 product with the identity yaw) and the commands are the constants."""
    spawn_q = random_spawn(np.random.default_rng(1), npref)
    zero = dict.fromkeys(NOISE, 0.0)
    ranges = {"lin_vel_y_range": (0.25, 0.25), "yaw_rate_range": (0.0, 0.0)}
    q, qd, cmd, length = run_reset(
        np.ones(3, bool), spawn_q, 0, random_state(np.random.default_rng(2), 3), device, zero, ranges, (0.5, 0.5)
    )
    np.testing.assert_allclose(q, np.tile(spawn_q, (3, 1)), rtol=0, atol=1e-7)
    np.testing.assert_array_equal(cmd, np.tile(np.float32([0.5, 0.25, 0.0]), (3, 1)))


def test_reset_joint_start(device, npref):
    """joint_start = 9: coordinates 7 and 8 are copied without noise, the rest are noised; the draw order
    then has no draws for 7 and 8 (the reference skips them too)."""
    rng = np.random.default_rng(4)
    spawn_q = random_spawn(rng, npref)
    state = random_state(rng, 7)
    mask = np.ones(7, bool)
    got = run_reset(mask, spawn_q, 5, state, device, joint_start=9)
    want = reference_reset(mask, spawn_q, 5, *state.values(), joint_start=9)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(got[0][:, 7:9], np.tile(spawn_q[7:9], (7, 1)))


def test_reset_masked_world_untouched(device, npref, world_mask):
    rng = np.random.default_rng(6)
    state = random_state(rng, 7)
    mask_np, _ = world_mask(7, device)
    got = run_reset(mask_np, random_spawn(rng, npref), 0, state, device)
    for g, original in zip(got, state.values(), strict=True):
        np.testing.assert_array_equal(g[mask_np == 0], original[mask_np == 0])
        assert not np.array_equal(g[mask_np != 0], original[mask_np != 0])


def test_reset_state_views(device, npref):
    """joint_q / joint_qd as per-world row views of Newton's flat state arrays."""
    rng = np.random.default_rng(7)
    spawn_q = random_spawn(rng, npref)
    state = random_state(rng, 5)
    flat_q = wp.array(state["joint_q"].ravel(), device=device)
    flat_qd = wp.array(state["joint_qd"].ravel(), device=device)
    commands = wp.array(state["commands"], device=device)
    length = wp.array(state["episode_length"], device=device)
    mask = np.array([1, 0, 1, 1, 0], bool)
    reset_worlds(
        wp.array(mask.astype(np.int32), device=device),
        wp.array([9], dtype=wp.int32, device=device),
        wp.array(spawn_q, device=device),
        flat_q.reshape((5, COORDS)),
        flat_qd.reshape((5, DOFS)),
        commands,
        wp.array(np.float32(COMMAND_RANGE), device=device),
        length,
        **NOISE,
        **RANGES,
    )
    want = reference_reset(mask, spawn_q, 9, *state.values())
    np.testing.assert_allclose(flat_q.numpy().reshape(5, COORDS), want[0], rtol=1e-6, atol=1e-6)
    np.testing.assert_array_equal(flat_qd.numpy().reshape(5, DOFS), want[1])


def test_reset_worlds_validation(device):
    n = 7
    args = {
        "mask": wp.zeros(n, dtype=wp.int32, device=device),
        "seed": wp.zeros(1, dtype=wp.int32, device=device),
        "spawn_q": wp.zeros(COORDS, dtype=float, device=device),
        "joint_q": wp.zeros((n, COORDS), dtype=float, device=device),
        "joint_qd": wp.zeros((n, DOFS), dtype=float, device=device),
        "commands": wp.zeros((n, 3), dtype=float, device=device),
        "command_range": wp.zeros(2, dtype=float, device=device),
        "episode_length": wp.zeros(n, dtype=wp.int32, device=device),
    }
    reset_worlds(**args, **NOISE)  # the valid call runs
    cases = [
        ({"seed": wp.zeros(1, dtype=float, device=device)}, "^seed: expected dtype int32"),
        ({"spawn_q": wp.zeros(COORDS - 1, dtype=float, device=device)}, r"^spawn_q: expected shape \(15,\)"),
        ({"commands": wp.zeros((n, 2), dtype=float, device=device)}, r"^commands: expected shape \(7, 3\)"),
        ({"command_range": wp.zeros(3, dtype=float, device=device)}, r"^command_range: expected shape \(2,\)"),
        ({"episode_length": wp.zeros(n, dtype=float, device=device)}, "^episode_length: expected dtype int32"),
        ({"joint_qd": wp.zeros((n - 1, DOFS), dtype=float, device=device)}, r"^joint_qd: expected shape \(7, \*\)"),
        (
            {
                "joint_q": wp.zeros((n, 6), dtype=float, device=device),
                "spawn_q": wp.zeros(6, dtype=float, device=device),
            },
            "^joint_q: expected at least 7 coordinates",
        ),
    ]
    for override, pattern in cases:
        with pytest.raises(ValueError, match=pattern):
            reset_worlds(**{**args, **override}, **NOISE)
    for key in NOISE:
        for bad in (-0.1, float("nan")):
            with pytest.raises(ValueError, match=f"^{key}: must be"):
                reset_worlds(**args, **{**NOISE, key: bad})
    for bad in (6, 16, 7.0):
        with pytest.raises(ValueError, match="^joint_start: "):
            reset_worlds(**args, **NOISE, joint_start=bad)
    for key in RANGES:
        for bad in ((0.5, -0.5), (0.0, float("nan")), (1.0,), 0.5):
            with pytest.raises(ValueError, match=f"^{key}: "):
                reset_worlds(**args, **NOISE, **{key: bad})


def run_dones(length, fallen, nonfinite, device, max_episode_length=100, nan_count=0, diverged_count=0):
    n = length.shape[0]
    arrays = [wp.array(a.astype(np.int32), device=device) for a in (length, fallen, nonfinite)]
    outs = [
        wp.full(n, FILL, dtype=float, device=device),
        wp.full(n, FILL, dtype=float, device=device),
        wp.full(n, -7, dtype=wp.int32, device=device),
        wp.array([nan_count], dtype=wp.int32, device=device),
        wp.array([diverged_count], dtype=wp.int32, device=device),
    ]
    compute_dones(*arrays, *outs, max_episode_length=max_episode_length)
    return [arrays[0].numpy()] + [o.numpy() for o in outs]


def reference_dones(length, fallen, nonfinite, max_episode_length=100, nan_count=0, diverged_count=0):
    length = length + 1
    terminated = (fallen != 0) | (nonfinite != 0)
    time_out = (length >= max_episode_length) & ~terminated
    return (
        length,
        time_out.astype(np.float32),
        terminated.astype(np.float32),
        (terminated | time_out),
        nan_count + (nonfinite == 1).sum(),
        diverged_count + (nonfinite == 2).sum(),
    )


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_compute_dones_matches_reference(device, world_count):
    rng = np.random.default_rng(world_count)
    length = rng.integers(90, 101, world_count)
    fallen = (rng.random(world_count) < 0.2).astype(np.int32)
    nonfinite = rng.choice([0, 1, 2], world_count, p=[0.9, 0.05, 0.05]).astype(np.int32)  # 2: diverged
    got = run_dones(length, fallen, nonfinite, device, nan_count=11, diverged_count=3)
    want = reference_dones(length, fallen, nonfinite, nan_count=11, diverged_count=3)
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    assert got[1].dtype == np.float32 and got[2].dtype == np.float32 and got[3].dtype == np.int32


def test_compute_dones_boundaries(device):
    """max 100. Length before the step: 98 -> 99, running. 99 -> 100, time-out. 99 and fallen on that last
    step -> terminated, not a time-out. 150 (past the max) -> time-out. 0 and nonfinite -> terminated,
    counted. 99, fallen and nonfinite -> terminated, counted once. 5 and diverged (2) -> terminated, counted
    apart; 99 and diverged on the last step -> terminated, not a time-out."""
    length = np.array([98, 99, 99, 150, 0, 99, 5, 99])
    fallen = np.array([0, 0, 1, 0, 0, 1, 0, 0])
    nonfinite = np.array([0, 0, 0, 0, 1, 1, 2, 2])
    new_length, time_outs, terminated, reset_mask, nan_resets, diverged = run_dones(length, fallen, nonfinite, device)
    np.testing.assert_array_equal(new_length, [99, 100, 100, 151, 1, 100, 6, 100])
    np.testing.assert_array_equal(time_outs, [0, 1, 0, 1, 0, 0, 0, 0])
    np.testing.assert_array_equal(terminated, [0, 0, 1, 0, 1, 1, 1, 1])
    np.testing.assert_array_equal(reset_mask, [0, 1, 1, 1, 1, 1, 1, 1])
    np.testing.assert_array_equal(nan_resets, [2])
    np.testing.assert_array_equal(diverged, [2])


def test_nan_resets_is_a_running_count(device):
    """Two steps on the same arrays: the counter keeps adding."""
    n = 5
    length = wp.zeros(n, dtype=wp.int32, device=device)
    fallen = wp.zeros(n, dtype=wp.int32, device=device)
    nonfinite = wp.array([1, 0, 1, 1, 0], dtype=wp.int32, device=device)
    outs = [wp.zeros(n, dtype=float, device=device), wp.zeros(n, dtype=float, device=device)]
    reset_mask = wp.zeros(n, dtype=wp.int32, device=device)
    nan_resets, diverged = wp.zeros(1, dtype=wp.int32, device=device), wp.zeros(1, dtype=wp.int32, device=device)
    for _ in range(2):
        compute_dones(length, fallen, nonfinite, *outs, reset_mask, nan_resets, diverged, max_episode_length=10)
    assert nan_resets.numpy()[0] == 6 and diverged.numpy()[0] == 0
    np.testing.assert_array_equal(length.numpy(), 2)


def test_compute_dones_validation(device):
    i = wp.zeros(7, dtype=wp.int32, device=device)
    f = wp.zeros(7, dtype=float, device=device)
    one = wp.zeros(1, dtype=wp.int32, device=device)
    with pytest.raises(ValueError, match="^time_outs: expected dtype float32, got int32"):
        compute_dones(i, i, i, i, f, i, one, one, max_episode_length=10)
    with pytest.raises(ValueError, match="^reset_mask: expected dtype int32, got float32"):
        compute_dones(i, i, i, f, f, f, one, one, max_episode_length=10)
    with pytest.raises(ValueError, match=r"^nan_resets: expected shape \(1,\), got \(7,\)"):
        compute_dones(i, i, i, f, f, i, i, one, max_episode_length=10)
    with pytest.raises(ValueError, match=r"^diverged_resets: expected shape \(1,\), got \(7,\)"):
        compute_dones(i, i, i, f, f, i, one, i, max_episode_length=10)
    with pytest.raises(ValueError, match=r"^fallen: expected shape \(7,\)"):
        compute_dones(i, i[:6], i, f, f, i, one, one, max_episode_length=10)
    for bad in (0, 10.0, True):
        with pytest.raises(ValueError, match="^max_episode_length: must be an int >= 1"):
            compute_dones(i, i, i, f, f, i, one, one, max_episode_length=bad)


def qd_views(qd_np, device):
    """The free joint's 6 qd of each world as a strided ``wp.spatial_vector`` view of joint_qd (N, DOFS)."""
    joint_qd = wp.array(qd_np, dtype=float, device=device)
    view = wp.array(
        ptr=joint_qd.ptr,
        dtype=wp.spatial_vector,
        shape=(qd_np.shape[0],),
        strides=(joint_qd.strides[0],),
        device=device,
    )
    return joint_qd, view


def reference_pushes(length, qd, seed, interval, max_velocity):
    rng = WarpRng(seed, length.shape[0], STREAM_PUSH)
    dvx = rng.uniform(-max_velocity, max_velocity)
    dvy = rng.uniform(-max_velocity, max_velocity)
    qd = qd.copy()
    push = (length > 0) & (length % interval == 0) if interval > 0 else np.zeros(length.shape, bool)
    qd[push, 0] += dvx[push]
    qd[push, 1] += dvy[push]
    return qd


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_apply_pushes_matches_reference(device, world_count):
    """Pushes write only the free joint's linear x and y, through a strided view of joint_qd."""
    rng = np.random.default_rng(world_count)
    length = rng.integers(0, 60, world_count).astype(np.int32)
    length[0] = 15
    qd = rng.normal(size=(world_count, DOFS)).astype(np.float32)
    joint_qd, view = qd_views(qd, device)
    apply_pushes(
        wp.array(length, device=device),
        wp.array([4], dtype=wp.int32, device=device),
        view,
        interval=15,
        max_velocity=1.0,
    )
    np.testing.assert_allclose(joint_qd.numpy(), reference_pushes(length, qd, 4, 15, 1.0), rtol=1e-6, atol=1e-6)


def test_push_schedule(device):
    """interval 10: lengths 10, 20, 30 are pushed; 0, 5, 11 are not; interval 0 disables; a NaN velocity
    stays NaN; pushes are bounded by max_velocity."""
    length = np.array([0, 5, 10, 11, 20, 30, 10], np.int32)
    qd = np.zeros((7, DOFS), np.float32)
    qd[6, 0] = np.nan
    joint_qd, view = qd_views(qd, device)
    seed = wp.zeros(1, dtype=wp.int32, device=device)
    apply_pushes(wp.array(length, device=device), seed, view, interval=0, max_velocity=1.0)
    np.testing.assert_array_equal(joint_qd.numpy()[:6], 0.0)
    apply_pushes(wp.array(length, device=device), seed, view, interval=10, max_velocity=0.5)
    got = joint_qd.numpy()
    pushed = np.array([0, 0, 1, 0, 1, 1, 1], bool)
    np.testing.assert_array_equal(got[~pushed], 0.0)
    np.testing.assert_array_equal(got[:, 2:], 0.0)
    assert np.all(got[[2, 4, 5], :2] != 0.0) and np.all(np.abs(got[:6, :2]) <= 0.5)
    assert np.isnan(got[6, 0]) and 0.0 < abs(got[6, 1]) <= 0.5


def test_apply_pushes_validation(device):
    length = wp.zeros(7, dtype=wp.int32, device=device)
    seed = wp.zeros(1, dtype=wp.int32, device=device)
    view = wp.zeros(7, dtype=wp.spatial_vector, device=device)
    with pytest.raises(ValueError, match="^body_qd_base: expected dtype spatial_vector"):
        apply_pushes(length, seed, wp.zeros(7, dtype=wp.vec3, device=device), interval=5, max_velocity=1.0)
    with pytest.raises(ValueError, match=r"^body_qd_base: expected shape \(7,\)"):
        apply_pushes(length, seed, view[:6], interval=5, max_velocity=1.0)
    with pytest.raises(ValueError, match=r"^seed: expected shape \(1,\)"):
        apply_pushes(length, length, view, interval=5, max_velocity=1.0)
    with pytest.raises(ValueError, match="^max_velocity: must be >= 0"):
        apply_pushes(length, seed, view, interval=5, max_velocity=-1.0)
    with pytest.raises(ValueError, match="^interval: expected an int"):
        apply_pushes(length, seed, view, interval=2.5, max_velocity=1.0)


def test_advance_seed(device):
    seed = wp.array([41], dtype=wp.int32, device=device)
    advance_seed(seed)
    advance_seed(seed)
    assert seed.numpy()[0] == 43
    seed = wp.array([np.iinfo(np.int32).max], dtype=wp.int32, device=device)
    advance_seed(seed)
    assert seed.numpy()[0] == 0  # wraps instead of overflowing
    with pytest.raises(ValueError, match=r"^seed: expected shape \(1,\), got \(2,\)"):
        advance_seed(wp.zeros(2, dtype=wp.int32, device=device))
    with pytest.raises(ValueError, match="^seed: expected a wp.array"):
        advance_seed(np.zeros(1, np.int32))


@pytest.mark.parametrize("world_count", (0, *WORLD_COUNTS))
def test_solver_world_mask_matches_reference(device, world_count):
    """Entry w is mask[w] != 0 (any nonzero int resets), the extra last entry (Newton's global world -1) is
    False; every entry is written, whatever the output held before."""
    rng = np.random.default_rng(world_count)
    mask_np = rng.integers(-2, 3, world_count).astype(np.int32)
    mask = wp.array(mask_np, dtype=wp.int32, device=device)
    out = wp.array(np.ones(world_count + 1, bool), dtype=wp.bool, device=device)
    solver_world_mask(mask, out)
    np.testing.assert_array_equal(out.numpy(), np.append(mask_np != 0, False))
    solver_world_mask(wp.zeros(world_count, dtype=wp.int32, device=device), out)
    assert not out.numpy().any()


def test_solver_world_mask_validation(device):
    mask = wp.zeros(4, dtype=wp.int32, device=device)
    with pytest.raises(ValueError, match=r"^world_mask: expected shape \(5,\), got \(4,\)"):
        solver_world_mask(mask, wp.zeros(4, dtype=wp.bool, device=device))
    with pytest.raises(ValueError, match="^world_mask: expected dtype bool, got int32"):
        solver_world_mask(mask, wp.zeros(5, dtype=wp.int32, device=device))
    with pytest.raises(ValueError, match="^mask: expected dtype int32, got float32"):
        solver_world_mask(wp.zeros(4, dtype=wp.float32, device=device), wp.zeros(5, dtype=wp.bool, device=device))


def test_captured_step_replays_fresh_randomness(device, npref):
    """A captured reset + push + ``advance_seed`` sequence draws from seed 0 on the first replay and seed 1
    on the second (the seed lives on the device), matching the reference each time."""
    n = 64
    rng = np.random.default_rng(8)
    spawn_q = random_spawn(rng, npref)
    state = random_state(rng, n)
    mask_np = np.ones(n, bool)
    arrays = {k: wp.array(v, device=device) for k, v in state.items()}
    mask = wp.array(mask_np.astype(np.int32), device=device)
    seed = wp.zeros(1, dtype=wp.int32, device=device)
    push_length = wp.full(n, 5, dtype=wp.int32, device=device)
    joint_qd, base_qd = qd_views(np.zeros((n, DOFS), np.float32), device)
    spawn = wp.array(spawn_q, device=device)
    command_range = wp.array(np.float32(COMMAND_RANGE), device=device)

    with wp.ScopedCapture(device=device) as capture:
        reset_worlds(
            mask,
            seed,
            spawn,
            arrays["joint_q"],
            arrays["joint_qd"],
            arrays["commands"],
            command_range,
            arrays["episode_length"],
            **NOISE,
            **RANGES,
        )
        joint_qd.zero_()
        apply_pushes(push_length, seed, base_qd, interval=5, max_velocity=1.0)
        advance_seed(seed)
    for replay in range(2):
        wp.capture_launch(capture.graph)
        want = reference_reset(mask_np, spawn_q, replay, *state.values())
        np.testing.assert_allclose(arrays["joint_q"].numpy(), want[0], rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(arrays["commands"].numpy(), want[2], rtol=1e-6, atol=1e-6)
        pushes = reference_pushes(np.full(n, 5), np.zeros((n, DOFS), np.float32), replay, 5, 1.0)
        np.testing.assert_allclose(joint_qd.numpy(), pushes, rtol=1e-6, atol=1e-6)
    assert seed.numpy()[0] == 2
