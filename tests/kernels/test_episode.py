"""episode: progress, contact features and episode snapshots against NumPy references."""

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.episode import compute_contact_features, compute_progress, snapshot_episodes

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_progress_matches_reference(device, world_count, npref, world_mask):
    rng = np.random.default_rng(world_count)
    poses = npref.random_poses(rng, world_count, low=(-2, -1, 0.3), high=(6, 1, 1.0))
    x_start = rng.uniform(-0.5, 0.5, world_count).astype(np.float32)
    commands = rng.uniform(-1.5, 1.5, (world_count, 3)).astype(np.float32)
    length = rng.integers(0, 1000, world_count).astype(np.int32)
    mask_np, mask = world_mask(world_count, device)
    distance = wp.full(world_count, -9.0, dtype=wp.float32, device=device)
    command_distance = wp.full(world_count, -9.0, dtype=wp.float32, device=device)
    compute_progress(
        wp.array(poses, dtype=wp.transform, device=device),
        wp.array(x_start, device=device),
        wp.array(commands, device=device),
        wp.array(length, dtype=wp.int32, device=device),
        distance,
        command_distance,
        dt=0.02,
        mask=mask,
    )
    active = mask_np != 0
    expect_d = np.where(active, (poses[:, 0] - x_start) * np.sign(commands[:, 0]), -9.0)
    expect_c = np.where(active, np.abs(commands[:, 0]) * length * 0.02, -9.0)
    np.testing.assert_allclose(distance.numpy(), expect_d, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(command_distance.numpy(), expect_c, rtol=1e-5, atol=1e-5)


def test_progress_counts_in_the_commanded_direction(device):
    """Forward 1 m on a forward command, back 1 m on a backward one: both +1 m; a zero command gives 0, and
    standing still on a backward command gives 0 (short of half its commanded distance)."""
    x = np.array([1.0, -1.0, 1.0, 0.0, -1.0], np.float32)
    v = np.array([0.5, -0.5, 0.0, -0.5, 0.5], np.float32)
    poses = np.zeros((5, 7), np.float32)
    poses[:, 0], poses[:, 2], poses[:, 6] = x, 0.5, 1.0
    commands = np.zeros((5, 3), np.float32)
    commands[:, 0] = v
    distance = wp.zeros(5, dtype=wp.float32, device=device)
    command_distance = wp.zeros(5, dtype=wp.float32, device=device)
    compute_progress(
        wp.array(poses, dtype=wp.transform, device=device),
        wp.zeros(5, dtype=wp.float32, device=device),
        wp.array(commands, device=device),
        wp.full(5, 100, dtype=wp.int32, device=device),
        distance,
        command_distance,
        dt=0.02,
    )
    np.testing.assert_allclose(distance.numpy(), [1.0, 1.0, 0.0, 0.0, -1.0])
    np.testing.assert_allclose(command_distance.numpy(), [1.0, 1.0, 0.0, 1.0, 1.0])


def test_progress_nan_pose_gives_nan_distance(device):
    pose = np.array([[np.nan, 0, 0.5, 0, 0, 0, 1]], np.float32)
    distance = wp.zeros(1, dtype=wp.float32, device=device)
    command_distance = wp.zeros(1, dtype=wp.float32, device=device)
    compute_progress(
        wp.array(pose, dtype=wp.transform, device=device),
        wp.zeros(1, dtype=wp.float32, device=device),
        wp.array(np.array([[0.5, 0, 0]], np.float32), device=device),
        wp.array(np.array([10], np.int32), dtype=wp.int32, device=device),
        distance,
        command_distance,
        dt=0.02,
    )
    assert np.isnan(distance.numpy()[0])
    assert command_distance.numpy()[0] == pytest.approx(0.1)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_contact_features_match_reference(device, world_count, world_mask):
    rng = np.random.default_rng(world_count + 1)
    forces = rng.uniform(-300, 300, (world_count, 2, 3)).astype(np.float32)
    forces[0, 1] = 0.0  # zero contact
    friction = rng.uniform(0.3, 1.2, world_count).astype(np.float32)
    mask_np, mask = world_mask(world_count, device)
    norm = wp.full((world_count, 2), -1.0, dtype=wp.float32, device=device)
    features = wp.full((world_count, 7), -1.0, dtype=wp.float32, device=device)
    weight = 153.0
    compute_contact_features(
        wp.array(forces, dtype=wp.vec3, device=device),
        wp.array(friction, device=device),
        norm,
        features,
        robot_weight=weight,
        mask=mask,
    )
    active = (mask_np != 0)[:, None]
    expect_norm = np.where(active, np.linalg.norm(forces, axis=-1), -1.0)
    expect_feat = np.where(
        active, np.concatenate([forces.reshape(world_count, 6) / weight, friction[:, None]], 1), -1.0
    )
    np.testing.assert_allclose(norm.numpy(), expect_norm, rtol=1e-5, atol=1e-4)
    np.testing.assert_allclose(features.numpy(), expect_feat, rtol=1e-5, atol=1e-6)
    assert norm.numpy()[0, 1] == 0.0


def test_contact_features_nan_force_is_zero_feature_and_nan_norm(device):
    forces = np.array([[[np.nan, 1.0, 2.0], [0.0, 0.0, 80.0]]], np.float32)
    norm = wp.zeros((1, 2), dtype=wp.float32, device=device)
    features = wp.zeros((1, 7), dtype=wp.float32, device=device)
    compute_contact_features(
        wp.array(forces, dtype=wp.vec3, device=device),
        wp.array(np.array([1.0], np.float32), device=device),
        norm,
        features,
        robot_weight=100.0,
    )
    assert np.isnan(norm.numpy()[0, 0]) and norm.numpy()[0, 1] == pytest.approx(80.0)
    np.testing.assert_allclose(features.numpy()[0], [0.0, 0.01, 0.02, 0.0, 0.0, 0.8, 1.0], rtol=1e-6)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_snapshot_copies_only_reset_worlds(device, world_count):
    rng = np.random.default_rng(world_count + 2)
    reset = (rng.random(world_count) < 0.4).astype(np.int32)
    sums = rng.normal(size=(world_count, 5)).astype(np.float32)
    success = rng.integers(0, 2, world_count).astype(np.int32)
    climbed = rng.integers(0, 2, world_count).astype(np.int32)
    last = wp.full((world_count, 5), 7.0, dtype=wp.float32, device=device)
    outs = [wp.full(world_count, 7.0, dtype=wp.float32, device=device) for _ in range(3)]
    snapshot_episodes(
        wp.array(reset, dtype=wp.int32, device=device),
        wp.array(sums, device=device),
        wp.array(success, dtype=wp.int32, device=device),
        wp.array(climbed, dtype=wp.int32, device=device),
        last,
        *outs,
    )
    r = reset.astype(bool)
    np.testing.assert_array_equal(last.numpy(), np.where(r[:, None], sums, 7.0))
    np.testing.assert_array_equal(outs[0].numpy(), np.where(r, success, 7.0))
    np.testing.assert_array_equal(outs[1].numpy(), np.where(r, climbed, 7.0))
    np.testing.assert_array_equal(outs[2].numpy(), np.where(r, 1.0, 7.0))


def test_launchers_name_the_bad_argument(device):
    forces = wp.zeros((3, 2), dtype=wp.vec3, device=device)
    with pytest.raises(ValueError, match="^features:"):
        compute_contact_features(
            forces,
            wp.zeros(3, dtype=wp.float32, device=device),
            wp.zeros((3, 2), dtype=wp.float32, device=device),
            wp.zeros((3, 6), dtype=wp.float32, device=device),
            robot_weight=1.0,
        )
    with pytest.raises(ValueError, match="^robot_weight:"):
        compute_contact_features(
            forces,
            wp.zeros(3, dtype=wp.float32, device=device),
            wp.zeros((3, 2), dtype=wp.float32, device=device),
            wp.zeros((3, 7), dtype=wp.float32, device=device),
            robot_weight=0.0,
        )
    with pytest.raises(ValueError, match="^episode_length:"):
        compute_progress(
            wp.zeros(3, dtype=wp.transform, device=device),
            wp.zeros(3, dtype=wp.float32, device=device),
            wp.zeros((3, 3), dtype=wp.float32, device=device),
            wp.zeros(3, dtype=wp.float32, device=device),
            wp.zeros(3, dtype=wp.float32, device=device),
            wp.zeros(3, dtype=wp.float32, device=device),
            dt=0.02,
        )
    with pytest.raises(ValueError, match="^last_sums:"):
        snapshot_episodes(
            wp.zeros(3, dtype=wp.int32, device=device),
            wp.zeros((3, 4), dtype=wp.float32, device=device),
            wp.zeros(3, dtype=wp.int32, device=device),
            wp.zeros(3, dtype=wp.int32, device=device),
            wp.zeros((3, 5), dtype=wp.float32, device=device),
            *[wp.zeros(3, dtype=wp.float32, device=device) for _ in range(3)],
        )
