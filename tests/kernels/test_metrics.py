"""metrics: non-finite detection, falls, stair success flags and cost of transport (eq. 10) vs NumPy."""

import math

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.height_scan import HeightGrid
from newton_stairs.kernels.metrics import (
    accumulate_joint_energy,
    compute_cost_of_transport,
    compute_fall,
    count_solver_overflows,
    detect_nonfinite,
    reset_episode_metrics,
    update_stair_progress,
)

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
MAX_TILT = 0.8  # rad
MIN_HEIGHT = 0.25  # m


def i32(values, device):
    return wp.array(np.asarray(values, np.int32), dtype=wp.int32, device=device)


def f32(values, device):
    return wp.array(np.asarray(values, np.float32), dtype=wp.float32, device=device)


def poses_on(device, pose):
    return wp.array(np.asarray(pose, np.float32), dtype=wp.transform, device=device)


def reference_upright(npref, pose, terrain_z):
    gravity_b = npref.rotate_inv(pose[:, 3:], np.tile([0.0, 0.0, -1.0], (len(pose), 1)))
    height = pose[:, 2].astype(np.float64) - terrain_z
    return (-gravity_b[:, 2] >= math.cos(MAX_TILT)) & (height >= MIN_HEIGHT)


# A two-level height grid (5 cm cells; lane of level L at grid y in [2L, 2L + 2), world y = 0 at its centre):
# ground 0, a tread of 0.15 m at grid x in [1.5, 2.0), the top landing of 0.30 m from x = 2.0 (the last
# riser) to 3.0, on |world y| < 0.5; level 1 is the same 10 cm lower.
CELL = 0.05
GRID_ORIGIN = (0.0, 0.0)
LANDING_Z = np.array([0.225, 0.125], np.float32)  # half a riser below each level's landing
BODIES = 4  # per world: base, left foot, right foot, a body the test never names
FEET = (1, 2)


def stair_heights() -> np.ndarray:
    centre = (np.arange(80) + 0.5) * CELL
    profile = np.select([(centre >= 1.5) & (centre < 2.0), (centre >= 2.0) & (centre < 3.0)], [0.15, 0.30], 0.0)
    heights = np.zeros((80, 80), np.float32)
    for level in (0, 1):
        lane = np.abs(centre - (2 * level + 1)) < 0.5
        heights[:, lane] = (profile - 0.1 * level * (profile > 0))[:, None]
    return heights


def grid_on(device) -> HeightGrid:
    return HeightGrid(wp.array(stair_heights(), dtype=float, device=device), GRID_ORIGIN, CELL)


def reference_over_landing(feet_xy: np.ndarray, level: np.ndarray) -> np.ndarray:
    """(worlds, feet, 2) world-frame foot xy -> every foot over its level's landing (NaN: not)."""
    heights = stair_heights()
    f = np.float32  # the kernel's float32 arithmetic, so that a point near a cell edge resolves alike
    gx = feet_xy[..., 0].astype(f)
    gy = feet_xy[..., 1].astype(f) + (2 * level + 1)[:, None].astype(f)  # world -> grid: the level's lane
    with np.errstate(invalid="ignore"):
        i = np.clip(np.floor(gx / f(CELL) + f(1e-3)), 0, 79)
        j = np.clip(np.floor(gy / f(CELL) + f(1e-3)), 0, 79)
        finite = np.isfinite(gx) & np.isfinite(gy)
        z = np.where(finite, heights[np.nan_to_num(i).astype(int), np.nan_to_num(j).astype(int)], np.nan)
        return (z >= LANDING_Z[level][:, None]).all(axis=1)


def landing_args(device, feet_xy, level, feet_z=0.35):
    """The body_q, contact_bodies, grid_offset, grid, level and level_landing_z arguments for feet at feet_xy."""
    feet_xy = np.asarray(feet_xy, np.float32)
    level = np.asarray(level, np.int32)
    n = len(level)
    body_q = np.zeros((n, BODIES, 7), np.float32)
    body_q[..., 6] = 1.0
    body_q[:, 3, :3] = np.nan  # an unnamed body: never read
    for k, b in enumerate(FEET):
        body_q[:, b, :2] = feet_xy[:, k]
        body_q[:, b, 2] = feet_z
    offset = np.zeros((n, 3), np.float32)
    offset[:, 1] = 2 * level + 1
    return (
        wp.array(body_q, dtype=wp.transform, device=device),
        i32(FEET, device),
        wp.array(offset, dtype=wp.vec3, device=device),
        grid_on(device),
        i32(level, device),
        f32(LANDING_Z, device),
    )


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_detect_nonfinite(device, npref, world_count, world_mask):
    """Each of the four inputs poisoned (NaN or inf) in its own worlds flags exactly those worlds."""
    rng = np.random.default_rng(world_count)
    pose = npref.random_poses(rng, world_count)
    vel = rng.normal(size=(world_count, 6)).astype(np.float32)
    q = rng.normal(size=(world_count, 15)).astype(np.float32)
    qd = rng.normal(size=(world_count, 14)).astype(np.float32)
    want = np.zeros(world_count, np.int32)
    for k, world in enumerate(rng.choice(world_count, size=min(world_count, 8), replace=False)):
        target = (pose, vel, q, qd)[k % 4]
        target[world, rng.integers(target.shape[1])] = np.nan if k % 2 == 0 else -np.inf
        want[world] = 1
    mask_np, mask = world_mask(world_count, device)
    out = i32(np.full(world_count, -7), device)
    detect_nonfinite(
        poses_on(device, pose),
        wp.array(vel, dtype=wp.spatial_vector, device=device),
        f32(q, device),
        f32(qd, device),
        out,
        mask=mask,
    )
    got = out.numpy()
    np.testing.assert_array_equal(got[mask_np != 0], want[mask_np != 0])
    np.testing.assert_array_equal(got[mask_np == 0], -7)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_detect_nonfinite_flags_diverged_worlds(device, npref, world_count, world_mask):
    """Finite states beyond the bounds are flagged 2 against a NumPy reference: a joint speed |qd| above
    max_joint_speed (either sign), a base linear speed |v| above max_base_speed (the angular part of base_vel
    is not bounded); a speed exactly at a bound is not; a NaN anywhere in the world wins (1)."""
    rng = np.random.default_rng(world_count + 1)
    pose = npref.random_poses(rng, world_count)
    vel = rng.normal(size=(world_count, 6)).astype(np.float32)
    q = rng.normal(size=(world_count, 15)).astype(np.float32)
    qd = rng.normal(size=(world_count, 14)).astype(np.float32)
    bound_qd, bound_v = 50.0, 20.0
    for world in rng.choice(world_count, size=min(world_count, 12), replace=False):
        case = rng.integers(6)
        if case == 0:
            qd[world, rng.integers(14)] = rng.choice([-1.0, 1.0]) * rng.uniform(50.5, 1e5)
        elif case == 1:
            qd[world, rng.integers(14)] = rng.choice([-1.0, 1.0]) * bound_qd  # at the bound: sound
        elif case == 2:
            vel[world, :3] = rng.normal(size=3) * 100.0 + 30.0
        elif case == 3:
            vel[world, 3:] = 1e4  # a spinning base is not bounded
        elif case == 4:
            qd[world, 0], q[world, 1] = 1e5, np.nan  # non-finite and diverged: non-finite
        else:
            vel[world, :3] = (bound_v, 0.0, 0.0)  # at the bound: sound
    nonfinite = ~(np.isfinite(pose).all(1) & np.isfinite(vel).all(1) & np.isfinite(q).all(1) & np.isfinite(qd).all(1))
    diverged = (np.abs(qd) > bound_qd).any(1) | (np.linalg.norm(vel[:, :3].astype(np.float64), axis=1) > bound_v)
    want = np.where(nonfinite, 1, np.where(diverged, 2, 0))
    mask_np, mask = world_mask(world_count, device)
    out = i32(np.full(world_count, -7), device)
    args = (poses_on(device, pose), wp.array(vel, dtype=wp.spatial_vector, device=device), f32(q, device))
    detect_nonfinite(*args, f32(qd, device), out, max_joint_speed=bound_qd, max_base_speed=bound_v, mask=mask)
    got = out.numpy()
    np.testing.assert_array_equal(got[mask_np != 0], want[mask_np != 0])
    np.testing.assert_array_equal(got[mask_np == 0], -7)
    # the default bounds are inf: no finite state is flagged
    detect_nonfinite(*args, f32(qd, device), out)
    np.testing.assert_array_equal(out.numpy(), nonfinite.astype(np.int32))
    for name in ("max_joint_speed", "max_base_speed"):
        for bad in (0.0, -1.0, float("nan")):
            with pytest.raises(ValueError, match=f"^{name}: must be > 0"):
                detect_nonfinite(*args, f32(qd, device), out, **{name: bad})


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_solver_overflows_accumulate_nonzero_bitmasks(device, world_count):
    """The running total grows by the number of worlds with any overflow bit set (sign bit included), over
    three launches (three substeps), on top of its starting value."""
    rng = np.random.default_rng(30 + world_count)
    total = i32([5], device)
    want = 5
    for _ in range(3):
        bits = np.where(rng.random(world_count) < 0.3, rng.integers(1, 1 << 17, world_count), 0).astype(np.int32)
        bits[rng.integers(world_count)] = np.int32(-(1 << 31))  # bit 31 alone: still an overflow
        want += int((bits != 0).sum())
        count_solver_overflows(i32(bits, device), total)
    assert total.numpy()[0] == want


def test_solver_overflows_count_only_the_given_bits(device):
    """With ``bits`` a world counts only if its mask shares a bit with them: the scene's pattern, every bit but
    the iteration limits (1 << 9, 1 << 10), skips a world that only hit those."""
    capacity = ~((1 << 9) | (1 << 10))
    masks = np.array([0, 1 << 9, 1 << 10, (1 << 9) | (1 << 10), 1, (1 << 10) | (1 << 3), 1 << 16, -(1 << 31)])
    total = i32([0], device)
    count_solver_overflows(i32(masks, device), total, bits=capacity)
    assert total.numpy()[0] == 4  # NEFC; NARROWPHASE with LS; Newton's bit 16; bit 31
    count_solver_overflows(i32(masks, device), total, bits=1 << 10)
    assert total.numpy()[0] == 4 + 3


def test_solver_overflows_edge_cases(device):
    """No overflow leaves the total; no worlds launches nothing; wrong dtype, shape or bits name the argument."""
    total = i32([2], device)
    count_solver_overflows(i32(np.zeros(9), device), total)
    count_solver_overflows(wp.zeros(0, dtype=wp.int32, device=device), total)
    assert total.numpy()[0] == 2
    for bits in (2**31, True, 1.0):
        with pytest.raises(ValueError, match="^bits: must be an int32 bit pattern"):
            count_solver_overflows(i32(np.zeros(3), device), total, bits=bits)
    with pytest.raises(ValueError, match="^overflow: expected dtype int32, got float32"):
        count_solver_overflows(wp.zeros(3, dtype=float, device=device), total)
    with pytest.raises(ValueError, match=r"^overflow_count: expected shape \(1,\), got \(3,\)"):
        count_solver_overflows(i32(np.zeros(3), device), i32(np.zeros(3), device))


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_fall_matches_reference(device, npref, world_count, world_mask):
    rng = np.random.default_rng(10 + world_count)
    pose = npref.random_poses(rng, world_count, low=(0, 0, 0.0), high=(1, 1, 0.8), max_tilt=1.2)
    terrain_z = rng.uniform(0.0, 0.3, world_count).astype(np.float32)
    forbidden = rng.normal(0.0, 1.0, (world_count, 3, 3)) * (rng.random((world_count, 3, 1)) < 0.1) * 20
    mask_np, mask = world_mask(world_count, device)
    out = i32(np.full(world_count, -7), device)
    compute_fall(
        poses_on(device, pose),
        f32(terrain_z, device),
        out,
        max_tilt=MAX_TILT,
        min_base_height=MIN_HEIGHT,
        forbidden_forces=wp.array(forbidden.astype(np.float32), dtype=wp.vec3, device=device),
        contact_threshold=1.0,
        mask=mask,
    )
    want = ~reference_upright(npref, pose, terrain_z) | (np.linalg.norm(forbidden, axis=-1) > 1.0).any(axis=1)
    got = out.numpy()
    np.testing.assert_array_equal(got[mask_np != 0], want[mask_np != 0].astype(np.int32))
    np.testing.assert_array_equal(got[mask_np == 0], -7)


def test_fall_hand_cases(device, npref):
    """Upright at 0.5 m: standing. Tilt 0.7 rad (< 0.8): standing; 0.9 rad: fallen. 0.2 m above a
    0.3 m tread (z = 0.5): fallen. NaN pose: fallen. Forbidden contact of 5 N (> 1 N): fallen."""
    quats = npref.quat_from_rpy([0, 0.7, 0.9, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0])
    pose = np.concatenate([np.tile([0.0, 0.0, 0.5], (6, 1)), quats], 1).astype(np.float32)
    pose[4] = np.nan
    terrain_z = np.array([0, 0, 0, 0.3, 0, 0], np.float32)
    forbidden = np.zeros((6, 1, 3), np.float32)
    forbidden[5, 0] = [3.0, 0.0, 4.0]
    out = i32(np.zeros(6), device)
    compute_fall(
        poses_on(device, pose),
        f32(terrain_z, device),
        out,
        max_tilt=MAX_TILT,
        min_base_height=MIN_HEIGHT,
        forbidden_forces=wp.array(forbidden, dtype=wp.vec3, device=device),
    )
    np.testing.assert_array_equal(out.numpy(), [0, 0, 1, 1, 1, 1])
    compute_fall(
        poses_on(device, pose[:3]),
        f32(terrain_z[:3], device),
        out[:3],
        max_tilt=MAX_TILT,
        min_base_height=0.25,
    )
    np.testing.assert_array_equal(out.numpy()[:3], [0, 0, 1])  # without the optional forbidden contacts


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_stair_progress_matches_reference(device, npref, world_count, world_mask):
    """One step from random prior flags against the latch rules written out in NumPy."""
    rng = np.random.default_rng(20 + world_count)
    pose = npref.random_poses(rng, world_count, low=(0, -1, 0.1), high=(4, 1, 0.8), max_tilt=1.0)
    terrain_z = rng.uniform(0.0, 0.3, world_count).astype(np.float32)
    riser_x = rng.uniform(1.0, 3.0, world_count).astype(np.float32)
    climbed0 = (rng.random(world_count) < 0.5).astype(np.int32)
    fell0 = ((rng.random(world_count) < 0.3) & (climbed0 == 1)).astype(np.int32)
    mask_np, mask = world_mask(world_count, device)
    # feet anywhere from the ground before the tread to beside the landing, a few of them NaN
    feet = np.stack([rng.uniform(1.0, 3.5, (world_count, 2)), rng.uniform(-0.9, 0.9, (world_count, 2))], -1)
    feet[rng.random((world_count, 2)) < 0.05] = np.nan
    level = rng.integers(0, 2, world_count)
    climbed, fell, success = i32(climbed0, device), i32(fell0, device), i32(np.full(world_count, -7), device)
    update_stair_progress(
        poses_on(device, pose),
        f32(terrain_z, device),
        f32(riser_x, device),
        *landing_args(device, feet, level),
        climbed,
        fell,
        success,
        max_tilt=MAX_TILT,
        min_base_height=MIN_HEIGHT,
        climb_margin=0.1,
        mask=mask,
    )
    upright = reference_upright(npref, pose, terrain_z)
    over_landing = reference_over_landing(feet, level)
    assert 0 < over_landing.sum() < world_count or world_count == 1  # both outcomes are exercised
    want_fell = fell0 | ((climbed0 == 1) & ~upright)
    want_climbed = climbed0 | (upright & (pose[:, 0] >= riser_x + np.float32(0.1)) & over_landing)
    want_success = want_climbed & (want_fell == 0)
    a = mask_np != 0
    np.testing.assert_array_equal(climbed.numpy()[a], want_climbed[a])
    np.testing.assert_array_equal(fell.numpy()[a], want_fell[a])
    np.testing.assert_array_equal(success.numpy()[a], want_success[a])
    np.testing.assert_array_equal(climbed.numpy()[~a], climbed0[~a])
    np.testing.assert_array_equal(success.numpy()[~a], -7)


def test_stair_success_episode(device, npref):
    """Three worlds through an episode (last riser at x = 2 m):

    0: drives past the riser upright and stays upright -> success.
    1: climbs, then tips over (tilt 1.2 rad) and is upright again later -> latched failure.
    2: crosses the riser while tilted, never upright past it -> never climbed.
    A reset then clears every flag and stores the new start x.
    """
    level = npref.quat_from_rpy(0, 0, 0)[0]
    tipped = npref.quat_from_rpy(1.2, 0, 0)[0]
    xs = [1.0, 1.9, 2.1, 2.5, 3.0]
    rot = [[level] * 5, [level, level, level, tipped, level], [tipped] * 5]
    climbed, fell, success = (i32(np.zeros(3), device) for _ in range(3))
    history = []
    for step, x in enumerate(xs):
        pose = np.array([[x, 0, 0.5, *rot[w][step]] for w in range(3)], np.float32)
        feet = np.array([[[x - 0.05, -0.1], [x + 0.05, 0.1]]] * 3, np.float32)  # under the base
        update_stair_progress(
            poses_on(device, pose),
            f32(np.zeros(3), device),
            f32(np.full(3, 2.0), device),
            *landing_args(device, feet, [0, 0, 0]),
            climbed,
            fell,
            success,
            max_tilt=MAX_TILT,
            min_base_height=MIN_HEIGHT,
        )
        history.append((climbed.numpy().copy(), fell.numpy().copy(), success.numpy().copy()))
    np.testing.assert_array_equal([h[2][0] for h in history], [0, 0, 1, 1, 1])
    np.testing.assert_array_equal([h[2][1] for h in history], [0, 0, 1, 0, 0])
    np.testing.assert_array_equal([h[1][1] for h in history], [0, 0, 0, 1, 1])
    np.testing.assert_array_equal([h[0][2] for h in history], [0, 0, 0, 0, 0])

    x_start, e_signed, e_pos = (f32(np.full(3, 9.0), device) for _ in range(3))
    start = np.array([[0.25, 0, 0.5, *level]] * 3, np.float32)
    reset_episode_metrics(
        poses_on(device, start), i32([1, 1, 0], device), x_start, e_signed, e_pos, climbed, fell, success
    )
    np.testing.assert_array_equal(x_start.numpy(), [0.25, 0.25, 9.0])
    np.testing.assert_array_equal(e_signed.numpy(), [0, 0, 9.0])
    np.testing.assert_array_equal(success.numpy(), [0, 0, 0])
    np.testing.assert_array_equal(fell.numpy(), [0, 0, 0])  # world 2 never fell after climbing


def test_base_past_the_riser_climbs_only_with_every_foot_on_the_landing(device, npref):
    """Base upright at x = 2.1 m, past the last riser (x = 2.0) in every world; the feet decide:

    0: both on the landing -> climbed. 1: walked around the side of the stairs, feet on the ground beside
    them -> not. 2: leans its base over the top riser, feet on the tread below -> not. 3: one foot up, one
    below -> not. 4: level 1 (its landing 10 cm lower), both on it -> climbed. 5: level 1, on its tread ->
    not. 6: one foot NaN -> not.
    """
    feet = [
        [[2.05, -0.1], [2.15, 0.1]],
        [[2.05, 0.7], [2.15, 0.8]],
        [[1.85, -0.1], [1.9, 0.1]],
        [[1.9, -0.1], [2.1, 0.1]],
        [[2.05, -0.1], [2.15, 0.1]],
        [[1.8, -0.1], [1.9, 0.1]],
        [[2.05, -0.1], [np.nan, np.nan]],
    ]
    level = [0, 0, 0, 0, 1, 1, 0]
    pose = np.array([[2.1, 0.0, 0.9, *npref.quat_from_rpy(0, 0, 0)[0]]] * 7, np.float32)
    climbed, fell, success = (i32(np.zeros(7), device) for _ in range(3))
    update_stair_progress(
        poses_on(device, pose),
        f32(np.full(7, 0.3), device),
        f32(np.full(7, 2.0), device),
        *landing_args(device, feet, level),
        climbed,
        fell,
        success,
        max_tilt=MAX_TILT,
        min_base_height=MIN_HEIGHT,
    )
    np.testing.assert_array_equal(climbed.numpy(), [1, 0, 0, 0, 1, 0, 0])
    np.testing.assert_array_equal(success.numpy(), [1, 0, 0, 0, 1, 0, 0])
    np.testing.assert_array_equal(reference_over_landing(np.array(feet), np.array(level)), climbed.numpy() == 1)


def test_nan_pose_never_climbs_and_fails_after_climb(device):
    pose = np.full((2, 7), np.nan, np.float32)
    climbed, fell, success = i32([0, 1], device), i32([0, 0], device), i32([0, 1], device)
    update_stair_progress(
        poses_on(device, pose),
        f32([0, 0], device),
        f32([-10, -10], device),
        *landing_args(device, [[[2.5, 0.0], [2.5, 0.1]]] * 2, [0, 0]),
        climbed,
        fell,
        success,
        max_tilt=MAX_TILT,
        min_base_height=MIN_HEIGHT,
    )
    np.testing.assert_array_equal(climbed.numpy(), [0, 1])
    np.testing.assert_array_equal(fell.numpy(), [0, 1])
    np.testing.assert_array_equal(success.numpy(), [0, 0])


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_joint_energy_matches_reference(device, world_count, world_mask):
    """Three steps of signed (eq. 10) and positive-only joint work, including strided joint views."""
    rng = np.random.default_rng(30 + world_count)
    mask_np, mask = world_mask(world_count, device)
    signed, positive = f32(np.zeros(world_count), device), f32(np.zeros(world_count), device)
    want_signed = np.zeros(world_count)
    want_positive = np.zeros(world_count)
    dt = 0.005
    for _ in range(3):
        tau = rng.normal(0.0, 20.0, (world_count, 14)).astype(np.float32)
        qd = rng.normal(0.0, 3.0, (world_count, 14)).astype(np.float32)
        power = tau[:, 6:].astype(np.float64) * qd[:, 6:]
        want_signed += power.sum(1) * dt
        want_positive += np.maximum(power, 0).sum(1) * dt
        accumulate_joint_energy(f32(tau, device)[:, 6:], f32(qd, device)[:, 6:], signed, positive, dt=dt, mask=mask)
    a = mask_np != 0
    np.testing.assert_allclose(signed.numpy()[a], want_signed[a], rtol=1e-4, atol=1e-4)
    np.testing.assert_allclose(positive.numpy()[a], want_positive[a], rtol=1e-4, atol=1e-4)
    np.testing.assert_array_equal(signed.numpy()[~a], 0.0)
    assert (positive.numpy() >= signed.numpy() - 1e-6).all()


def test_joint_energy_nan_propagates(device):
    signed, positive = f32([0, 0], device), f32([0, 0], device)
    accumulate_joint_energy(
        f32([[np.nan, 1.0], [1.0, 1.0]], device),
        f32([[1.0, 1.0], [2.0, -1.0]], device),
        signed,
        positive,
        dt=0.5,
    )
    assert np.isnan(signed.numpy()[0]) and np.isnan(positive.numpy()[0])
    np.testing.assert_array_equal(signed.numpy()[1], 0.5)  # (2 - 1) * 0.5
    np.testing.assert_array_equal(positive.numpy()[1], 1.0)  # 2 * 0.5


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_cost_of_transport_matches_reference(device, world_count, world_mask):
    rng = np.random.default_rng(40 + world_count)
    energy = rng.uniform(-5.0, 200.0, world_count).astype(np.float32)
    x_start = rng.uniform(-1.0, 1.0, world_count).astype(np.float32)
    pose = np.zeros((world_count, 7), np.float32)
    pose[:, 6] = 1.0
    pose[:, 0] = rng.uniform(-1.0, 5.0, world_count)
    pose[0, 0] = x_start[0]  # zero distance
    mask_np, mask = world_mask(world_count, device)
    out = f32(np.full(world_count, -7.0), device)
    compute_cost_of_transport(
        f32(energy, device), f32(x_start, device), poses_on(device, pose), out, mass=12.5, mask=mask
    )
    distance = pose[:, 0].astype(np.float64) - x_start
    with np.errstate(divide="ignore", invalid="ignore"):
        want = np.where(distance > 0, energy / (12.5 * 9.81 * distance), np.nan)
    a = mask_np != 0
    np.testing.assert_allclose(out.numpy()[a], want[a], rtol=1e-4)  # NaN where distance <= 0, both sides
    np.testing.assert_array_equal(out.numpy()[~a], -7.0)


def test_cost_of_transport_hand_value(device):
    """98.1 J over 1 m at 10 kg: 98.1 / (10 * 9.81 * 1) = 1. Backwards or in place: NaN."""
    pose = np.array([[1.5, 0, 0, 0, 0, 0, 1], [0.5, 0, 0, 0, 0, 0, 1], [0.0, 0, 0, 0, 0, 0, 1]], np.float32)
    out = f32(np.zeros(3), device)
    compute_cost_of_transport(
        f32([98.1, 98.1, 98.1], device), f32([0.5, 0.5, 0.5], device), poses_on(device, pose), out, mass=10.0
    )
    got = out.numpy()
    np.testing.assert_allclose(got[0], 1.0, rtol=1e-6)
    assert np.isnan(got[1]) and np.isnan(got[2])


def test_launcher_validation(device):
    pose = wp.zeros(7, dtype=wp.transform, device=device)
    z7 = wp.zeros(7, dtype=float, device=device)
    flags = [wp.zeros(7, dtype=wp.int32, device=device) for _ in range(3)]
    with pytest.raises(ValueError, match=r"^nonfinite: expected dtype int32, got float32"):
        detect_nonfinite(
            pose,
            wp.zeros(7, dtype=wp.spatial_vector, device=device),
            wp.zeros((7, 3), dtype=float, device=device),
            wp.zeros((7, 3), dtype=float, device=device),
            z7,
        )
    with pytest.raises(ValueError, match=r"^joint_qd: expected shape \(7, \*\), got \(6, 3\)"):
        detect_nonfinite(
            pose,
            wp.zeros(7, dtype=wp.spatial_vector, device=device),
            wp.zeros((7, 3), dtype=float, device=device),
            wp.zeros((6, 3), dtype=float, device=device),
            flags[0],
        )
    with pytest.raises(ValueError, match="^max_tilt: must be > 0"):
        compute_fall(pose, z7, flags[0], max_tilt=0.0, min_base_height=0.2)
    with pytest.raises(ValueError, match="^max_tilt: must be <= pi"):
        compute_fall(pose, z7, flags[0], max_tilt=4.0, min_base_height=0.2)
    with pytest.raises(ValueError, match="^forbidden_forces: expected dtype vec3f"):
        compute_fall(
            pose,
            z7,
            flags[0],
            max_tilt=1.0,
            min_base_height=0.2,
            forbidden_forces=wp.zeros((7, 2), dtype=float, device=device),
        )
    landing = landing_args(device, np.full((7, 2, 2), 2.5), np.zeros(7))
    with pytest.raises(ValueError, match=r"^last_riser_x: expected shape \(7,\), got \(3,\)"):
        update_stair_progress(
            pose, z7, wp.zeros(3, dtype=float, device=device), *landing, *flags, max_tilt=1.0, min_base_height=0.2
        )
    with pytest.raises(ValueError, match="^success: expected dtype int32"):
        update_stair_progress(pose, z7, z7, *landing, *flags[:2], z7, max_tilt=1.0, min_base_height=0.2)
    bad = [
        (0, wp.zeros(7, dtype=wp.transform, device=device), r"^body_q: expected shape \(7, \*\), got \(7,\)"),
        (1, wp.zeros(0, dtype=wp.int32, device=device), "^contact_bodies: expected at least one body index"),
        (2, wp.zeros(6, dtype=wp.vec3, device=device), r"^grid_offset: expected shape \(7,\)"),
        (3, stair_heights(), "^grid: expected a HeightGrid"),
        (4, wp.zeros(7, dtype=float, device=device), "^level: expected dtype int32"),
        (5, wp.zeros(0, dtype=float, device=device), "^level_landing_z: expected at least one level"),
    ]
    for index, value, message in bad:
        args = list(landing)
        args[index] = value
        with pytest.raises(ValueError, match=message):
            update_stair_progress(pose, z7, z7, *args, *flags, max_tilt=1.0, min_base_height=0.2)
    with pytest.raises(ValueError, match="^dt: must be > 0"):
        accumulate_joint_energy(
            wp.zeros((7, 2), dtype=float, device=device),
            wp.zeros((7, 2), dtype=float, device=device),
            z7,
            z7,
            dt=-0.1,
        )
    with pytest.raises(ValueError, match=r"^joint_qd: expected shape \(7, 2\), got \(7, 3\)"):
        accumulate_joint_energy(
            wp.zeros((7, 2), dtype=float, device=device),
            wp.zeros((7, 3), dtype=float, device=device),
            z7,
            z7,
            dt=0.1,
        )
    with pytest.raises(ValueError, match="^mass: must be > 0"):
        compute_cost_of_transport(z7, z7, pose, z7, mass=0.0)
    with pytest.raises(ValueError, match=r"^mask: expected shape \(7,\)"):
        reset_episode_metrics(pose, wp.zeros(3, dtype=wp.int32, device=device), z7, z7, z7, *flags)
