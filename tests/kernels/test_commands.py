"""commands: the heading-hold yaw-rate command, with and without lane keeping, against a NumPy reference and hand
values."""

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.commands import compute_heading_commands

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
FILL = (0.7, -0.2, 9.0)


def reference(npref, pose, stiffness, max_yaw_rate, target, lookahead=0.0):
    """Heading from the base x axis on the ground plane, error wrapped to [-pi, pi], then clipped; with lane
    keeping the target turns by -atan2(offset left of the line through the origin along target, lookahead)."""
    forward = npref.quat_to_matrix(pose[:, 3:])[:, :, 0]
    yaw = np.arctan2(forward[:, 1], forward[:, 0])
    if lookahead > 0:
        offset = np.cos(target) * pose[:, 1] - np.sin(target) * pose[:, 0]
        target = target - np.arctan2(offset, lookahead)
    error = np.angle(np.exp(1j * (target - yaw)))
    return np.clip(stiffness * error, -max_yaw_rate, max_yaw_rate)


def run(device, pose, **kwargs):
    commands = wp.array(np.tile(np.float32(FILL), (len(pose), 1)), device=device)
    compute_heading_commands(wp.array(pose, dtype=wp.transform, device=device), commands, **kwargs)
    return commands.numpy()


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
@pytest.mark.parametrize(("stiffness", "target"), [(0.5, 0.0), (3.0, 0.0), (0.5, 2.5)])
def test_matches_reference(device, npref, world_count, stiffness, target):
    """Tilted bases of any yaw: column 2 is the clipped heading feedback, columns 0 and 1 are untouched."""
    pose = npref.random_poses(np.random.default_rng(world_count), world_count, max_tilt=0.7)
    got = run(device, pose, stiffness=stiffness, max_yaw_rate=1.0, target_heading=target)
    np.testing.assert_allclose(got[:, 2], reference(npref, pose, stiffness, 1.0, target), atol=2e-5)
    np.testing.assert_array_equal(got[:, :2], np.tile(np.float32(FILL[:2]), (world_count, 1)))


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
@pytest.mark.parametrize(("lookahead", "target"), [(2.0, 0.0), (0.5, 0.0), (1.0, 2.5)])
def test_lane_keeping_matches_reference(device, npref, world_count, lookahead, target):
    """Bases scattered up to 2 m from the origin, tilted, of any yaw: the target turns toward the centreline."""
    rng = np.random.default_rng(world_count + 11)
    pose = npref.random_poses(rng, world_count, max_tilt=0.7)
    pose[:, :3] = rng.uniform(-2.0, 2.0, (world_count, 3))
    got = run(device, pose, stiffness=0.5, max_yaw_rate=1.0, target_heading=target, lane_lookahead=lookahead)
    want = reference(npref, pose, 0.5, 1.0, target, lookahead)
    np.testing.assert_allclose(got[:, 2], want, atol=2e-5)
    np.testing.assert_array_equal(got[:, :2], np.tile(np.float32(FILL[:2]), (world_count, 1)))


def test_lane_keeping_hand_values(device, npref):
    """Stiffness 1 1/s, limit 1 rad/s, target 0, lookahead 2 m. On the centreline at yaw 0 -> 0; y = 0.5 m
    (left of it) at yaw 0 -> target -atan(0.25) = -0.245 rad -> -0.245 (turn right, back to it); y = -0.5 ->
    +0.245; y = 0.5 m already turned right by atan(0.25) -> 0 (on course back); y = 2 m at yaw 0 -> -pi/4; x
    alone (along the line) changes nothing; y = 1000 m -> target near -pi/2 -> -1 (clipped). Target heading
    pi/2 (the line is the y axis): x = 0.5 m is right of it -> target pi/2 + atan(0.25), at yaw pi/2 -> +0.245.
    A NaN position falls back to the plain heading hold."""
    rows = [  # x, y, yaw, target heading
        (0.0, 0.0, 0.0, 0.0), (0.0, 0.5, 0.0, 0.0), (0.0, -0.5, 0.0, 0.0), (0.0, 0.5, -np.arctan(0.25), 0.0),
        (0.0, 2.0, 0.0, 0.0), (7.0, 0.0, 0.0, 0.0), (0.0, 1000.0, 0.0, 0.0), (0.5, 0.0, np.pi / 2, np.pi / 2),
        (np.nan, 0.0, 0.3, 0.0),
    ]  # fmt: skip
    want = [0.0, -0.2450, 0.2450, 0.0, -np.pi / 4, 0.0, -1.0, 0.2450, -0.3]
    for (x, y, yaw, target), w in zip(rows, want, strict=True):
        pose = np.concatenate([[x, y, 0.0], npref.quat_from_rpy(0.0, 0.0, yaw)[0]])[None].astype(np.float32)
        got = run(device, pose, stiffness=1.0, max_yaw_rate=1.0, target_heading=target, lane_lookahead=2.0)
        np.testing.assert_allclose(got[0, 2], w, atol=2e-4, err_msg=f"x {x} y {y} yaw {yaw} target {target}")


def test_hand_values(device, npref):
    """Stiffness 0.5 1/s, limit 1 rad/s, target 0. Yaw 0 -> 0; yaw 0.3 -> -0.15 (turn back right);
    yaw -0.3 -> +0.15; yaw 3 rad -> error -3 rad -> clipped to -1; yaw -3 rad -> +1; yaw 3.2 rad is -3.083 rad
    wrapped, so the error is +3.083 and the short way back is a left turn: +1; pitched 0.5 rad at yaw 0.3 the
    heading is still 0.3 -> -0.15; pitched straight up (no heading) falls back to heading 0 -> 0."""
    rpy = [(0, 0, 0), (0, 0, 0.3), (0, 0, -0.3), (0, 0, 3.0), (0, 0, -3.0), (0, 0, 3.2), (0, 0.5, 0.3)]
    quats = np.concatenate([npref.quat_from_rpy(*a) for a in rpy] + [npref.quat_from_rpy(0.0, -np.pi / 2, 0.0)])
    pose = np.concatenate([np.zeros((len(quats), 3)), quats], axis=1).astype(np.float32)
    got = run(device, pose, stiffness=0.5, max_yaw_rate=1.0)
    np.testing.assert_allclose(got[:, 2], [0.0, -0.15, 0.15, -1.0, 1.0, 1.0, -0.15, 0.0], atol=2e-6)


def test_zero_stiffness_writes_zero_and_nan_pose_stays_finite(device, npref):
    """Stiffness 0 gives a zero yaw-rate command at any yaw; a NaN pose gives heading 0, a finite command."""
    pose = npref.random_poses(np.random.default_rng(3), 5)
    np.testing.assert_array_equal(run(device, pose, stiffness=0.0, max_yaw_rate=1.0)[:, 2], np.zeros(5))
    pose[1, 3:] = np.nan
    pose[2, 0] = np.inf
    got = run(device, pose, stiffness=0.5, max_yaw_rate=1.0)
    assert np.isfinite(got).all()
    assert got[1, 2] == 0.0


def test_launcher_validation(device, npref):
    pose = wp.array(npref.random_poses(np.random.default_rng(0), 2), dtype=wp.transform, device=device)
    commands = wp.zeros((2, 3), dtype=float, device=device)
    ok = {"stiffness": 0.5, "max_yaw_rate": 1.0}
    with pytest.raises(ValueError, match=r"^commands: expected shape \(2, 3\), got \(2, 2\)"):
        compute_heading_commands(pose, wp.zeros((2, 2), dtype=float, device=device), **ok)
    with pytest.raises(ValueError, match="^base_pose: expected dtype transform"):
        compute_heading_commands(wp.zeros(2, dtype=wp.vec3, device=device), commands, **ok)
    with pytest.raises(ValueError, match="^stiffness: must be >= 0, got -0.1"):
        compute_heading_commands(pose, commands, stiffness=-0.1, max_yaw_rate=1.0)
    with pytest.raises(ValueError, match="^max_yaw_rate: must be > 0, got 0.0"):
        compute_heading_commands(pose, commands, stiffness=0.5, max_yaw_rate=0.0)
    with pytest.raises(ValueError, match="^target_heading: must be finite, got nan"):
        compute_heading_commands(pose, commands, **ok, target_heading=float("nan"))
    with pytest.raises(ValueError, match="^lane_lookahead: must be >= 0, got -1.0"):
        compute_heading_commands(pose, commands, **ok, lane_lookahead=-1.0)
    empty = wp.zeros(0, dtype=wp.transform, device=device)
    compute_heading_commands(empty, wp.zeros((0, 3), dtype=float, device=device), **ok)
