"""observations: ObsLayout offsets and the group kernel against a NumPy reference."""

import math

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.observations import OBS_TERMS, ObsLayout, ObsTerm, compute_observations

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
JOINTS, ACTIONS, RAYS = 8, 8, 33


def policy_layout(noise=False, height_scan=RAYS):
    """A policy group in the seed's state order (v, omega, g, cmd, q, qd, a_{t-1}, x_ext)."""
    n = (lambda value: value) if noise else (lambda value: 0.0)
    return ObsLayout(
        [
            ObsTerm("base_lin_vel_b", 3, scale=2.0, noise=n(0.1)),
            ObsTerm("base_ang_vel_b", 3, scale=0.25, noise=n(0.2)),
            ObsTerm("projected_gravity_b", 3, noise=n(0.05)),
            ObsTerm("commands", 3, scale=2.0),
            ObsTerm("joint_pos_rel", JOINTS, noise=n(0.01)),
            ObsTerm("joint_vel", JOINTS, scale=0.05, noise=n(1.5), clip=0.5),
            ObsTerm("last_actions", ACTIONS),
            ObsTerm("height_scan", height_scan, scale=5.0, noise=n(0.1), clip=1.0, offset=0.5),
        ]
    )


def random_inputs(rng, npref, world_count):
    f32 = np.float32
    return {
        "base_pose": npref.random_poses(rng, world_count, max_tilt=0.7),
        "base_vel": rng.normal(0.0, 1.0, (world_count, 6)).astype(f32),
        "commands": rng.uniform(-1.0, 1.0, (world_count, 3)).astype(f32),
        "joint_pos": rng.uniform(-1.0, 1.0, (world_count, JOINTS)).astype(f32),
        "joint_default_pos": rng.uniform(-0.3, 0.3, (world_count, JOINTS)).astype(f32),
        "joint_vel": rng.normal(0.0, 8.0, (world_count, JOINTS)).astype(f32),
        "last_actions": rng.normal(0.0, 1.0, (world_count, ACTIONS)).astype(f32),
        "height_scan": rng.uniform(0.0, 1.0, (world_count, RAYS)).astype(f32),
    }


def reference(npref, layout, d):
    """Each term's raw value (float64), then (raw - offset) * scale, NaN -> 0, clip."""
    pose = d.get("base_pose")
    raw = {}
    if pose is not None:
        q = pose[:, 3:]
        raw["projected_gravity_b"] = npref.rotate_inv(q, np.tile([0.0, 0.0, -1.0], (len(q), 1)))
        if "base_vel" in d:
            raw["base_lin_vel_b"] = npref.rotate_inv(q, d["base_vel"][:, :3])
            raw["base_ang_vel_b"] = npref.rotate_inv(q, d["base_vel"][:, 3:])
        if "commands" in d:
            forward = npref.quat_to_matrix(q)[:, :, 0]  # the base x axis in the world frame
            heading = np.arctan2(forward[:, 1], forward[:, 0])
            c, s = np.cos(heading), np.sin(heading)
            cx, cy = d["commands"][:, 0].astype(np.float64), d["commands"][:, 1].astype(np.float64)
            raw["commands_b"] = np.stack([cx * c + cy * s, cy * c - cx * s, d["commands"][:, 2]], axis=1)
    if "joint_pos" in d:
        raw["joint_pos_rel"] = d["joint_pos"].astype(np.float64) - d["joint_default_pos"]
    for term, key in (
        ("commands", "commands"),
        ("joint_vel", "joint_vel"),
        ("last_actions", "last_actions"),
        ("height_scan", "height_scan"),
    ):
        if key in d:
            raw[term] = d[key].astype(np.float64)
    columns = []
    for term in layout.terms:
        if term.size == 0:
            continue
        value = (raw[term.name] - term.offset) * term.scale
        value = np.where(np.isfinite(value), value, 0.0)
        columns.append(np.clip(value, -term.clip, term.clip))
    return np.concatenate(columns, axis=1)


def run(device, layout, d, seed=0, mask=None, fill=-7.0, per_column=None):
    world_count = next(iter(d.values())).shape[0]
    dtypes = {"base_pose": wp.transform, "base_vel": wp.spatial_vector}
    arrays = {k: wp.array(v, dtype=dtypes.get(k, wp.float32), device=device) for k, v in d.items()}
    obs = wp.array(np.full((world_count, layout.obs_dim), fill, np.float32), device=device)
    compute_observations(layout, obs, **arrays, seed=seed, mask=mask, per_column=per_column)
    return obs.numpy()


def test_layout_offsets_from_sizes():
    layout = policy_layout()
    sizes = [3, 3, 3, 3, JOINTS, JOINTS, ACTIONS, RAYS]
    assert layout.obs_dim == sum(sizes)
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    assert [layout.slices[t.name] for t in layout.terms] == list(zip(offsets.tolist(), sizes, strict=True))
    assert layout.slice("joint_vel") == slice(20, 28)
    assert layout.size("height_scan") == RAYS and layout.size("nonexistent") == 0
    assert tuple(t.name for t in layout.terms) == tuple(n for n in OBS_TERMS if n != "commands_b")
    assert ObsLayout([("commands", 3, 2.0, 0.1)]).terms[0] == ObsTerm("commands", 3, 2.0, 0.1)


@pytest.mark.parametrize(
    ("terms", "name"),
    [
        ([("commands", 3), ("commands", 3)], "terms"),
        ([("base_height", 1)], "name"),
        ([("projected_gravity_b", 2)], "size"),
        ([("commands_b", 2)], "size"),
        ([("joint_vel", -1)], "size"),
        ([("joint_vel", 8, 1.0, -0.1)], "noise"),
        ([("joint_vel", 8, 1.0, 0.0, 0.0)], "clip"),
        ([("joint_vel", 8, math.nan)], "scale"),
    ],
)
def test_layout_rejects(terms, name):
    with pytest.raises(ValueError, match=f"^{name}:"):
        ObsLayout(terms)


@pytest.mark.parametrize("per_column", [True, False])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_matches_reference(device, npref, world_count, per_column):
    d = random_inputs(np.random.default_rng(world_count), npref, world_count)
    layout = policy_layout()
    got = run(device, layout, d, per_column=per_column)
    np.testing.assert_allclose(got, reference(npref, layout, d), rtol=1e-5, atol=1e-6)


def world_command_layout():
    """The policy group of a world-frame command task: ``commands_b`` in place of ``commands``."""
    return ObsLayout([t if t.name != "commands" else ObsTerm("commands_b", 3, 2.0) for t in policy_layout().terms])


@pytest.mark.parametrize("per_column", [True, False])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_commands_b_matches_reference(device, npref, world_count, per_column):
    """A world-frame command rotated into the heading frame (tilted bases, any yaw), the rest unchanged."""
    d = random_inputs(np.random.default_rng(100 + world_count), npref, world_count)
    layout = world_command_layout()
    got = run(device, layout, d, per_column=per_column)
    np.testing.assert_allclose(got, reference(npref, layout, d), rtol=1e-5, atol=1e-5)


def test_commands_b_hand_values(device, npref):
    """World command (1, 0.5) m/s, yaw rate 0.3: facing +x it reads as given; yawed +90 deg the +x command is
    to its right (-y); yawed 180 deg it is behind; pitched 0.5 rad it reads as given (heading only); pitched
    straight up (no heading) it falls back to heading 0."""
    quats = np.concatenate(
        [
            npref.quat_from_rpy(0.0, 0.0, 0.0),
            npref.quat_from_rpy(0.0, 0.0, np.pi / 2),
            npref.quat_from_rpy(0.0, 0.0, np.pi),
            npref.quat_from_rpy(0.0, 0.5, 0.0),
            npref.quat_from_rpy(0.0, -np.pi / 2, 0.0),
        ]
    )
    n = len(quats)
    pose = np.concatenate([np.zeros((n, 3)), quats], axis=1).astype(np.float32)
    commands = np.tile(np.float32([1.0, 0.5, 0.3]), (n, 1))
    got = run(device, ObsLayout([("commands_b", 3)]), {"base_pose": pose, "commands": commands})
    want = [[1.0, 0.5, 0.3], [0.5, -1.0, 0.3], [-1.0, -0.5, 0.3], [1.0, 0.5, 0.3], [1.0, 0.5, 0.3]]
    np.testing.assert_allclose(got, want, atol=2e-6)


def test_commands_b_beside_commands_needs_three_columns(device):
    layout = ObsLayout([("commands", 2), ("commands_b", 3)])
    obs = wp.zeros((1, layout.obs_dim), dtype=float, device=device)
    pose = wp.array(np.float32([[0, 0, 0, 0, 0, 0, 1]]), dtype=wp.transform, device=device)
    with pytest.raises(ValueError, match="^commands: commands_b reads 3 columns, the commands term has 2"):
        compute_observations(layout, obs, base_pose=pose, commands=wp.zeros((1, 2), dtype=float, device=device))


def test_thread_layouts_agree_bitwise(device, npref):
    """Per-(world, column) and per-world threads give identical buffers, noise included."""
    d = random_inputs(np.random.default_rng(9), npref, 33)
    layout = policy_layout(noise=True)
    a = run(device, layout, d, seed=5, per_column=True)
    np.testing.assert_array_equal(a, run(device, layout, d, seed=5, per_column=False))


def test_noise_is_uniform_bounded_and_seeded(device, npref):
    """Noise U(-n, n) in raw units then scaled: |noisy - clean| <= n * scale, centred, seed-dependent."""
    world_count = 512
    d = random_inputs(np.random.default_rng(1), npref, world_count)
    d["joint_vel"] *= 0.01  # keep joint_vel and height_scan away from their clips for this check
    d["height_scan"] = np.full((world_count, RAYS), 0.5, np.float32)
    clean = run(device, policy_layout(noise=False), d)
    layout = policy_layout(noise=True)
    noisy = run(device, layout, d, seed=11)
    for term in layout.terms:
        cols = layout.slice(term.name)
        delta = noisy[:, cols] - clean[:, cols]
        bound = term.noise * abs(term.scale)
        assert np.all(np.abs(delta) <= bound * (1 + 1e-5) + 1e-6), term.name
        if term.noise > 0:
            assert abs(delta.mean()) < 0.1 * bound and delta.std() > 0.45 * bound, term.name  # U: std = b / sqrt(3)
        else:
            assert np.all(delta == 0.0), term.name
    np.testing.assert_array_equal(noisy, run(device, layout, d, seed=11))
    assert not np.array_equal(noisy, run(device, layout, d, seed=12))


def test_groups_share_inputs(device, npref):
    """Policy and teacher groups from the same buffers; the teacher reads 6 leg actions via a view."""
    d = random_inputs(np.random.default_rng(2), npref, 7)
    teacher = ObsLayout([("projected_gravity_b", 3), ("commands", 3), ("last_actions", 6), ("height_scan", RAYS)])
    actions = wp.array(d["last_actions"], device=device)
    obs = wp.zeros((7, teacher.obs_dim), dtype=float, device=device)
    compute_observations(
        teacher,
        obs,
        base_pose=wp.array(d["base_pose"], dtype=wp.transform, device=device),
        commands=wp.array(d["commands"], device=device),
        last_actions=actions[:, :6],
        height_scan=wp.array(d["height_scan"], device=device),
    )
    want = reference(npref, teacher, {**d, "last_actions": d["last_actions"][:, :6]})
    np.testing.assert_allclose(obs.numpy(), want, rtol=1e-5, atol=1e-6)
    policy = policy_layout()
    np.testing.assert_allclose(run(device, policy, d), reference(npref, policy, d), rtol=1e-5, atol=1e-6)


def test_height_scan_without_prior_knowledge(device, npref):
    """P_x = 0: the height_scan term has 0 columns, needs no input, and the rest is unchanged."""
    d = random_inputs(np.random.default_rng(3), npref, 7)
    layout = policy_layout(height_scan=0)
    assert layout.obs_dim == 3 * 4 + 2 * JOINTS + ACTIONS
    del d["height_scan"]
    np.testing.assert_allclose(run(device, layout, d), reference(npref, layout, d), rtol=1e-5, atol=1e-6)


def test_nonfinite_values_become_zero(device, npref):
    """NaN velocity and inf joint velocity: those columns read 0 (not NaN, not the clip bound)."""
    d = random_inputs(np.random.default_rng(4), npref, 3)
    d["base_vel"][0] = np.nan
    d["joint_vel"][1, 2] = np.inf
    d["height_scan"][2, 5] = np.nan
    layout = policy_layout()
    got = run(device, layout, d)
    assert np.isfinite(got).all()
    np.testing.assert_array_equal(got[0, layout.slice("base_lin_vel_b")], 0.0)
    np.testing.assert_array_equal(got[0, layout.slice("base_ang_vel_b")], 0.0)
    assert got[1, layout.slice("joint_vel")][2] == 0.0
    assert got[2, layout.slice("height_scan")][5] == 0.0
    np.testing.assert_allclose(got, reference(npref, layout, d), rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("per_column", [True, False])
def test_masked_world_not_written(device, npref, world_mask, per_column):
    d = random_inputs(np.random.default_rng(5), npref, 7)
    mask_np, mask = world_mask(7, device)
    layout = policy_layout(noise=True)
    got = run(device, layout, d, seed=3, mask=mask, per_column=per_column)
    active = mask_np != 0
    np.testing.assert_array_equal(got[~active], -7.0)
    np.testing.assert_array_equal(got[active], run(device, layout, d, seed=3)[active])


def test_launcher_validation(device, npref):
    d = random_inputs(np.random.default_rng(6), npref, 7)
    dtypes = {"base_pose": wp.transform, "base_vel": wp.spatial_vector}
    arrays = {k: wp.array(v, dtype=dtypes.get(k, wp.float32), device=device) for k, v in d.items()}
    layout = policy_layout()
    obs = wp.zeros((7, layout.obs_dim), dtype=float, device=device)
    with pytest.raises(ValueError, match="^joint_pos: required by the layout's 'joint_pos_rel' term"):
        compute_observations(layout, obs, **{**arrays, "joint_pos": None})
    with pytest.raises(ValueError, match="^base_vel: required by the layout's 'base_lin_vel_b' term"):
        compute_observations(layout, obs, **{**arrays, "base_vel": None})
    with pytest.raises(ValueError, match=r"^last_actions: expected shape \(7, 8\), got \(7, 6\)"):
        compute_observations(layout, obs, **{**arrays, "last_actions": arrays["last_actions"][:, :6]})
    with pytest.raises(ValueError, match=rf"^obs: expected shape \(\*, {layout.obs_dim}\)"):
        compute_observations(layout, wp.zeros((7, 5), dtype=float, device=device), **arrays)
    with pytest.raises(ValueError, match=r"^height_scan: expected shape \(7, 33\), got \(6, 33\)"):
        compute_observations(layout, obs, **{**arrays, "height_scan": arrays["height_scan"][:6]})
    with pytest.raises(ValueError, match="^layout: expected an ObsLayout"):
        compute_observations([("commands", 3)], obs, **arrays)
    with pytest.raises(ValueError, match="^seed: must fit in int32"):
        compute_observations(layout, obs, **arrays, seed=2**40)
