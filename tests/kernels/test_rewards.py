"""rewards: prior-knowledge terms (eqs. 1-8), contact-guided minimal reward and bookkeeping vs NumPy."""

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.rewards import (
    CONTACT_GUIDED_TERMS,
    PRIOR_KNOWLEDGE_TERMS,
    compute_contact_guided_rewards,
    compute_prior_knowledge_rewards,
    finish_rewards,
    prior_knowledge_term_names,
    reset_reward_state,
    update_reward_state,
)

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
DT = 0.02
THRESHOLD = 1.0


def random_inputs(rng, npref, world_count, joints=8, feet=2, actions=8):
    """Prior-knowledge inputs: tilted poses, commands near the velocities, some feet airborne."""
    f32 = np.float32
    shape = (world_count, feet)
    data = {
        "base_pose": npref.random_poses(rng, world_count, max_tilt=0.5),
        "base_vel": rng.normal(0.0, 0.7, (world_count, 6)).astype(f32),
        "commands": rng.uniform(-1.0, 1.0, (world_count, 3)).astype(f32),
        "joint_torque": rng.normal(0.0, 10.0, (world_count, joints)).astype(f32),
        "joint_q": rng.uniform(-1.5, 1.5, (world_count, joints)).astype(f32),
        "joint_qd": rng.normal(0.0, 2.0, (world_count, joints)).astype(f32),
        "last_joint_qd": rng.normal(0.0, 2.0, (world_count, joints)).astype(f32),
        "soft_lower": np.full((world_count, joints), -1.0, f32),
        "soft_upper": np.full((world_count, joints), 1.0, f32),
        "foot_force": (rng.uniform(0.0, 100.0, shape) * (rng.random(shape) < 0.6)).astype(f32),
        "feet_air_time": (rng.uniform(0.0, 1.0, shape) * (rng.random(shape) < 0.5)).astype(f32),
        "actions": rng.normal(0.0, 1.0, (world_count, actions)).astype(f32),
        "last_actions": rng.normal(0.0, 1.0, (world_count, actions)).astype(f32),
    }
    data["soft_upper"][:, -1] = np.inf  # a continuous (wheel) joint never hits its limit
    data["soft_lower"][:, -1] = -np.inf
    return data


def reference_tracking(npref, pose, vel, commands, sigma=0.25, frame="base"):
    lin_b = npref.rotate_inv(pose[:, 3:], vel[:, :3]) if frame == "base" else vel[:, :3].astype(np.float64)
    ang_b = npref.rotate_inv(pose[:, 3:], vel[:, 3:])
    lin = np.exp(-np.sum((commands[:, :2] - lin_b[:, :2]) ** 2, axis=1) / sigma)
    ang = np.exp(-((commands[:, 2] - ang_b[:, 2]) ** 2) / sigma)
    return lin, ang, ang_b


def reference_prior(npref, d, torque_term="joint_torque_l2", no_fly="at_least_one", air_target=0.5, frame="base"):
    """Eqs. 2-8 as documented in the module (positive magnitudes; weights carry the sign)."""
    g = {k: np.asarray(v, dtype=np.float64) for k, v in d.items()}
    lin, ang, _ = reference_tracking(npref, g["base_pose"], g["base_vel"], g["commands"], frame=frame)
    tau = g["joint_torque"]
    torque = (tau**2).sum(1) if torque_term == "joint_torque_l2" else tau.sum(1) ** 2
    acc = (((g["joint_qd"] - g["last_joint_qd"]) / DT) ** 2).sum(1)
    q = g["joint_q"]
    limits = (np.maximum(q - g["soft_upper"], 0) + np.maximum(g["soft_lower"] - q, 0)).sum(1)
    contact = g["foot_force"] > THRESHOLD
    first = contact & (g["feet_air_time"] > 0)
    air = (first * (g["feet_air_time"] + DT - air_target) ** 2).sum(1)
    count = contact.sum(1)
    fly = (count >= 1) if no_fly == "at_least_one" else (count == 1)
    rate = ((g["actions"] - g["last_actions"]) ** 2).sum(1)
    return np.stack([lin, ang, torque, acc, limits, air, fly.astype(np.float64), rate], axis=1)


def run_prior(device, d, weights, mask=None, fill=-7.0, **kwargs):
    world_count = d["base_pose"].shape[0]
    dtypes = {"base_pose": wp.transform, "base_vel": wp.spatial_vector}
    arrays = {k: wp.array(v, dtype=dtypes.get(k, wp.float32), device=device) for k, v in d.items()}
    terms = wp.array(np.full((world_count, 8), fill, np.float32), device=device)
    total = wp.array(np.full(world_count, fill, np.float32), device=device)
    compute_prior_knowledge_rewards(
        **arrays,
        weights=wp.array(weights, dtype=float, device=device),
        terms=terms,
        total=total,
        dt=DT,
        contact_threshold=THRESHOLD,
        mask=mask,
        **kwargs,
    )
    return terms.numpy(), total.numpy()


PRIOR_WEIGHTS = np.array([1.0, 0.5, -1e-4, -2.5e-7, -1.0, -1.0, 0.25, -0.01], np.float32)


@pytest.mark.parametrize("no_fly", ["at_least_one", "exactly_one"])
@pytest.mark.parametrize("torque_term", ["joint_torque_l2", "joint_torque_sum_sq"])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_prior_knowledge_matches_reference(device, npref, world_count, torque_term, no_fly):
    d = random_inputs(np.random.default_rng(world_count), npref, world_count)
    terms, total = run_prior(device, d, PRIOR_WEIGHTS, torque_term=torque_term, no_fly=no_fly)
    want = reference_prior(npref, d, torque_term, no_fly)
    np.testing.assert_allclose(terms, want, rtol=2e-5, atol=1e-5)
    np.testing.assert_allclose(total, want @ PRIOR_WEIGHTS.astype(np.float64), rtol=2e-5, atol=1e-4)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_prior_knowledge_world_frame_matches_reference(device, npref, world_count):
    d = random_inputs(np.random.default_rng(200 + world_count), npref, world_count)
    terms, total = run_prior(device, d, PRIOR_WEIGHTS, command_frame="world")
    want = reference_prior(npref, d, frame="world")
    np.testing.assert_allclose(terms, want, rtol=2e-5, atol=1e-5)
    np.testing.assert_allclose(total, want @ PRIOR_WEIGHTS.astype(np.float64), rtol=2e-5, atol=1e-4)


def test_term_names():
    assert prior_knowledge_term_names() == PRIOR_KNOWLEDGE_TERMS
    names = prior_knowledge_term_names("joint_torque_sum_sq")
    assert names[2] == "joint_torque_sum_sq" and names[:2] == PRIOR_KNOWLEDGE_TERMS[:2]
    with pytest.raises(ValueError, match="^torque_term:"):
        prior_knowledge_term_names("joint_torque_l1")


def one_world(npref, **overrides):
    """A resting world (zero velocity, command, actions), with fields replaced by ``overrides``."""
    d = random_inputs(np.random.default_rng(0), npref, 1, joints=2, feet=2, actions=2)
    d.update(
        base_pose=np.array([[0, 0, 0.5, 0, 0, 0, 1]], np.float32),
        base_vel=np.zeros((1, 6), np.float32),
        commands=np.zeros((1, 3), np.float32),
        joint_torque=np.zeros((1, 2), np.float32),
        joint_q=np.zeros((1, 2), np.float32),
        joint_qd=np.zeros((1, 2), np.float32),
        last_joint_qd=np.zeros((1, 2), np.float32),
        soft_lower=np.full((1, 2), -1.0, np.float32),
        soft_upper=np.full((1, 2), 1.0, np.float32),
        foot_force=np.full((1, 2), 50.0, np.float32),
        feet_air_time=np.zeros((1, 2), np.float32),
        actions=np.zeros((1, 2), np.float32),
        last_actions=np.zeros((1, 2), np.float32),
    )
    d.update({k: np.asarray(v, np.float32).reshape(d[k].shape) for k, v in overrides.items()})
    return d


def test_torque_forms_hand_values(device, npref):
    """Opposing torques +-50 N m: sum of squares 5000; eq. 3 as printed (50 - 50)^2 = 0."""
    d = one_world(npref, joint_torque=[50.0, -50.0])
    l2 = run_prior(device, d, np.ones(8, np.float32))[0][0, 2]
    sum_sq = run_prior(device, d, np.ones(8, np.float32), torque_term="joint_torque_sum_sq")[0][0, 2]
    assert (l2, sum_sq) == (5000.0, 0.0)


def test_joint_limits_hand_values(device, npref):
    """q = 1.25 above a soft limit of 1 and q = -1.5 below -1: 0.25 + 0.5 = 0.75 rad (eq. 5)."""
    d = one_world(npref, joint_q=[1.25, -1.5])
    assert run_prior(device, d, np.ones(8, np.float32))[0][0, 4] == 0.75


def test_acc_and_action_rate_hand_values(device, npref):
    """qd (0, 1) -> (0.02, 1) in 0.02 s: acc 1 rad/s^2 -> 1; actions (0.5, 0) -> (0.2, 0.4): 0.09 + 0.16."""
    d = one_world(npref, joint_qd=[0.02, 1.0], last_joint_qd=[0.0, 1.0], actions=[0.2, 0.4], last_actions=[0.5, 0])
    terms = run_prior(device, d, np.ones(8, np.float32))[0][0]
    np.testing.assert_allclose(terms[[3, 7]], [1.0, 0.25], rtol=1e-5)


@pytest.mark.parametrize(
    ("forces", "at_least_one", "exactly_one"),
    [([0.0, 0.0], 0.0, 0.0), ([50.0, 0.0], 1.0, 1.0), ([0.0, 50.0], 1.0, 1.0), ([50.0, 50.0], 1.0, 0.0)],
)
def test_no_fly(device, npref, forces, at_least_one, exactly_one):
    """Eq. 7: 1 with a foot in contact (the paper's text); "exactly_one" is legged_gym's single contact."""
    d = one_world(npref, foot_force=forces)
    assert run_prior(device, d, np.ones(8, np.float32))[0][0, 6] == at_least_one
    assert run_prior(device, d, np.ones(8, np.float32), no_fly="exactly_one")[0][0, 6] == exactly_one


@pytest.mark.parametrize(("swing_steps", "want"), [(24, 0.0), (14, 0.04), (39, 0.09)])
def test_feet_air_time_evaluated_at_touchdown(device, npref, swing_steps, want):
    """Eq. 6 through the bookkeeping: foot 0 lifts for ``swing_steps`` steps, then lands.

    The air time at touchdown is (swing_steps + 1) * dt (legged_gym's count): 0.5 s -> 0, 0.3 s ->
    (0.3 - 0.5)^2 = 0.04, 0.8 s -> 0.09. The term is 0 on every other step (stance and swing alike).
    """
    d = one_world(npref)
    arrays = {k: wp.array(v, dtype=wp.float32, device=device) for k, v in d.items() if k != "base_pose"}
    arrays["base_pose"] = wp.array(d["base_pose"], dtype=wp.transform, device=device)
    arrays["base_vel"] = wp.array(d["base_vel"], dtype=wp.spatial_vector, device=device)
    weights = wp.array(np.ones(8, np.float32), device=device)
    terms = wp.zeros((1, 8), dtype=float, device=device)
    total = wp.zeros(1, dtype=float, device=device)
    sums = wp.zeros((1, 8), dtype=float, device=device)
    air_terms = []
    schedule = [[50.0, 50.0]] * 3 + [[0.0, 50.0]] * swing_steps + [[50.0, 50.0]] * 3
    for forces in schedule:
        arrays["foot_force"].assign(np.array([forces], np.float32))
        compute_prior_knowledge_rewards(**arrays, weights=weights, terms=terms, total=total, dt=DT)
        update_reward_state(
            dt=DT,
            foot_force=arrays["foot_force"],
            feet_air_time=arrays["feet_air_time"],
            terms=terms,
            weights=weights,
            episode_sums=sums,
        )
        air_terms.append(terms.numpy()[0, 5])
    touchdown = 3 + swing_steps
    np.testing.assert_allclose(air_terms[touchdown], want, atol=1e-6)
    assert all(v == 0.0 for i, v in enumerate(air_terms) if i != touchdown)
    np.testing.assert_allclose(sums.numpy()[0, 5], want, atol=1e-6)


def test_nonfinite_terms_written_as_zero(device, npref):
    """NaN velocity -> both tracking terms 0; inf torque -> torque term 0; total stays finite.

    The other terms keep their values: resting world, feet in contact -> no_fly = 1, everything else 0.
    """
    d = one_world(npref, base_vel=[np.nan] * 6, joint_torque=[np.inf, 1.0])
    terms, total = run_prior(device, d, np.ones(8, np.float32))
    np.testing.assert_array_equal(terms[0], [0, 0, 0, 0, 0, 0, 1, 0])
    assert total[0] == 1.0


def test_masked_world_not_written(device, npref, world_mask):
    d = random_inputs(np.random.default_rng(1), npref, 7)
    mask_np, mask = world_mask(7, device)
    terms, total = run_prior(device, d, PRIOR_WEIGHTS, mask=mask)
    active = mask_np != 0
    np.testing.assert_array_equal(terms[~active], -7.0)
    np.testing.assert_array_equal(total[~active], -7.0)
    np.testing.assert_allclose(terms[active], reference_prior(npref, d)[active], rtol=2e-5, atol=1e-5)


def test_strided_joint_views(device, npref):
    """Joint arrays as column views of wider per-world arrays (free-joint columns first) read correctly."""
    d = random_inputs(np.random.default_rng(2), npref, 7)
    want = reference_prior(npref, d)
    dtypes = {"base_pose": wp.transform, "base_vel": wp.spatial_vector}
    arrays = {}
    for key, value in d.items():
        if value.ndim == 2 and key not in dtypes:
            wide = np.concatenate([np.full((7, 7), 99.0, np.float32), value], axis=1)
            arrays[key] = wp.array(wide, device=device)[:, 7:]
        else:
            arrays[key] = wp.array(value, dtype=dtypes.get(key, wp.float32), device=device)
    terms = wp.zeros((7, 8), dtype=float, device=device)
    total = wp.zeros(7, dtype=float, device=device)
    weights = wp.array(PRIOR_WEIGHTS, device=device)
    compute_prior_knowledge_rewards(**arrays, weights=weights, terms=terms, total=total, dt=DT)
    np.testing.assert_allclose(terms.numpy(), want, rtol=2e-5, atol=1e-5)


def reference_contact_guided(npref, pose, vel, commands, terrain_z, target, frame="base"):
    lin, ang, ang_b = reference_tracking(npref, pose, vel, commands, frame=frame)
    gravity_b = npref.rotate_inv(pose[:, 3:], np.tile([0.0, 0.0, -1.0], (pose.shape[0], 1)))
    height = (pose[:, 2].astype(np.float64) - terrain_z - target) ** 2
    return np.stack([lin, ang, (gravity_b[:, :2] ** 2).sum(1), height, (ang_b[:, :2] ** 2).sum(1)], axis=1)


def run_contact_guided(device, pose, vel, commands, terrain_z, weights, target=0.45, mask=None, frame="base"):
    world_count = pose.shape[0]
    terms = wp.array(np.full((world_count, 5), -7.0, np.float32), device=device)
    total = wp.array(np.full(world_count, -7.0, np.float32), device=device)
    compute_contact_guided_rewards(
        base_pose=wp.array(pose, dtype=wp.transform, device=device),
        base_vel=wp.array(vel, dtype=wp.spatial_vector, device=device),
        commands=wp.array(commands, device=device),
        terrain_z=wp.array(terrain_z, device=device),
        weights=wp.array(weights, device=device),
        terms=terms,
        total=total,
        base_height_target=target,
        command_frame=frame,
        mask=mask,
    )
    return terms.numpy(), total.numpy()


CONTACT_WEIGHTS = np.array([1.0, 0.5, -2.0, -10.0, -0.05], np.float32)


@pytest.mark.parametrize("frame", ["base", "world"])
@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_contact_guided_matches_reference(device, npref, world_count, world_mask, frame):
    rng = np.random.default_rng(50 + world_count)
    pose = npref.random_poses(rng, world_count, max_tilt=0.6)
    vel = rng.normal(0.0, 0.7, (world_count, 6)).astype(np.float32)
    commands = rng.uniform(-1.0, 1.0, (world_count, 3)).astype(np.float32)
    terrain_z = rng.uniform(0.0, 0.45, world_count).astype(np.float32)
    mask_np, mask = world_mask(world_count, device)
    terms, total = run_contact_guided(device, pose, vel, commands, terrain_z, CONTACT_WEIGHTS, mask=mask, frame=frame)
    want = reference_contact_guided(npref, pose, vel, commands, terrain_z, 0.45, frame=frame)
    active = mask_np != 0
    np.testing.assert_allclose(terms[active], want[active], rtol=2e-5, atol=1e-6)
    np.testing.assert_allclose(total[active], (want @ CONTACT_WEIGHTS.astype(np.float64))[active], rtol=1e-4, atol=1e-5)
    np.testing.assert_array_equal(terms[~active], -7.0)
    assert CONTACT_GUIDED_TERMS[3] == "base_height_l2"


def test_world_frame_command_is_not_met_by_driving_sideways(device):
    """Command 0.6 m/s, robots moving at 0.6 m/s along their heading: facing +x both frames pay fully; yawed
    +90 deg (driving along world +y, as on a circle) the base frame still pays fully, the world frame pays
    exp(-(0.6^2 + 0.6^2) / 0.25); facing -x (driving away) it pays exp(-1.2^2 / 0.25)."""
    yaw = np.array([0.0, np.pi / 2, np.pi])
    pose = np.zeros((3, 7), np.float32)
    pose[:, 2] = 0.45
    pose[:, 5], pose[:, 6] = np.sin(yaw / 2), np.cos(yaw / 2)
    vel = np.zeros((3, 6), np.float32)
    vel[:, 0], vel[:, 1] = 0.6 * np.cos(yaw), 0.6 * np.sin(yaw)
    commands = np.tile(np.float32([0.6, 0.0, 0.0]), (3, 1))
    args = (device, pose, vel, commands, np.zeros(3, np.float32), np.ones(5, np.float32))
    base, _ = run_contact_guided(*args, frame="base")
    world, _ = run_contact_guided(*args, frame="world")
    np.testing.assert_allclose(base[:, 0], 1.0, atol=1e-6)
    np.testing.assert_allclose(world[:, 0], [1.0, np.exp(-0.72 / 0.25), np.exp(-1.44 / 0.25)], rtol=1e-5, atol=1e-7)


def test_base_height_is_relative_to_terrain(device, npref):
    """Base 0.45 m above a tread at 0.3 m: base_height_l2 = 0 for target 0.45, as on flat ground."""
    pose = np.array([[0, 0, 0.75, 0, 0, 0, 1], [0, 0, 0.45, 0, 0, 0, 1]], np.float32)
    terms, _ = run_contact_guided(
        device,
        pose,
        np.zeros((2, 6), np.float32),
        np.zeros((2, 3), np.float32),
        np.array([0.3, 0.0], np.float32),
        np.ones(5, np.float32),
    )
    np.testing.assert_allclose(terms[:, 3], 0.0, atol=1e-12)
    np.testing.assert_allclose(terms[:, [0, 1, 2, 4]], [[1, 1, 0, 0]] * 2, atol=1e-7)


def test_contact_guided_nan_terms_zero(device):
    """NaN pose: every term is written as 0 and the total is 0 (finite)."""
    pose = np.full((1, 7), np.nan, np.float32)
    terms, total = run_contact_guided(
        device,
        pose,
        np.zeros((1, 6), np.float32),
        np.zeros((1, 3), np.float32),
        np.zeros(1, np.float32),
        np.ones(5, np.float32),
    )
    np.testing.assert_array_equal(terms, 0.0)
    np.testing.assert_array_equal(total, 0.0)


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_update_reward_state_matches_reference(device, world_count, world_mask):
    rng = np.random.default_rng(70 + world_count)
    f32 = np.float32
    foot_force = (rng.uniform(0, 50, (world_count, 2)) * (rng.random((world_count, 2)) < 0.5)).astype(f32)
    air = rng.uniform(0, 1, (world_count, 2)).astype(f32)
    actions, last_actions = rng.normal(size=(2, world_count, 8)).astype(f32)
    qd, last_qd = rng.normal(size=(2, world_count, 8)).astype(f32)
    terms = rng.normal(size=(world_count, 8)).astype(f32)
    weights = rng.normal(size=8).astype(f32)
    sums = rng.normal(size=(world_count, 8)).astype(f32)
    mask_np, mask = world_mask(world_count, device)
    state = {
        k: wp.array(v, device=device)
        for k, v in (("air", air), ("last_actions", last_actions), ("last_qd", last_qd), ("sums", sums))
    }
    update_reward_state(
        dt=DT,
        foot_force=wp.array(foot_force, device=device),
        feet_air_time=state["air"],
        actions=wp.array(actions, device=device),
        last_actions=state["last_actions"],
        joint_qd=wp.array(qd, device=device),
        last_joint_qd=state["last_qd"],
        terms=wp.array(terms, device=device),
        weights=wp.array(weights, device=device),
        episode_sums=state["sums"],
        mask=mask,
    )
    a = mask_np != 0
    want_air = np.where(foot_force > THRESHOLD, 0.0, air + np.float32(DT))
    np.testing.assert_allclose(state["air"].numpy()[a], want_air[a], rtol=1e-6)
    np.testing.assert_array_equal(state["last_actions"].numpy()[a], actions[a])
    np.testing.assert_array_equal(state["last_qd"].numpy()[a], qd[a])
    np.testing.assert_allclose(state["sums"].numpy()[a], (sums + weights * terms)[a], rtol=1e-5, atol=1e-6)
    for key, before in (("air", air), ("last_actions", last_actions), ("last_qd", last_qd), ("sums", sums)):
        np.testing.assert_array_equal(state[key].numpy()[~a], before[~a])


def test_update_reward_state_skips_unsound_sums(device):
    """Worlds flagged unsound (NaN 1 or diverged 2) keep their episode sums; their other state and every
    sound world's sums update as usual, even when the unsound world's terms are NaN."""
    f32 = np.float32
    terms = np.array([[1, 2, 3], [np.nan, 1, 1], [1e12, 5, 6], [7, 8, 9]], f32)
    weights = np.array([1.0, -2.0, 0.5], f32)
    sums = np.arange(12, dtype=f32).reshape(4, 3)
    actions = np.arange(8, dtype=f32).reshape(4, 2)
    state = {"sums": wp.array(sums, device=device), "last_actions": wp.zeros((4, 2), dtype=float, device=device)}
    update_reward_state(
        dt=DT,
        actions=wp.array(actions, device=device),
        last_actions=state["last_actions"],
        terms=wp.array(terms, device=device),
        weights=wp.array(weights, device=device),
        episode_sums=state["sums"],
        unsound=wp.array([0, 1, 2, 0], dtype=wp.int32, device=device),
    )
    got = state["sums"].numpy()
    np.testing.assert_array_equal(got[[1, 2]], sums[[1, 2]])
    np.testing.assert_allclose(got[[0, 3]], (sums + weights * terms)[[0, 3]], rtol=1e-6)
    np.testing.assert_array_equal(state["last_actions"].numpy(), actions)
    with pytest.raises(ValueError, match=r"^unsound: expected shape \(4,\)"):
        update_reward_state(
            dt=DT, terms=wp.array(terms, device=device), weights=wp.array(weights, device=device),
            episode_sums=state["sums"], unsound=wp.zeros(3, dtype=wp.int32, device=device),
        )  # fmt: skip


def test_update_reward_state_partial(device):
    """Only the pairs given are updated (the contact-guided preset has no feet and no action-rate term)."""
    sums = wp.zeros((3, 5), dtype=float, device=device)
    terms = wp.array(np.ones((3, 5), np.float32), device=device)
    update_reward_state(
        dt=DT, terms=terms, weights=wp.array(np.arange(5, dtype=np.float32), device=device), episode_sums=sums
    )
    np.testing.assert_array_equal(sums.numpy(), np.tile(np.arange(5, dtype=np.float32), (3, 1)))


def test_reset_reward_state_only_masked(device):
    arrays = {
        k: wp.array(np.ones((4, n), np.float32), device=device)
        for k, n in (("feet_air_time", 2), ("last_actions", 8), ("last_joint_qd", 8), ("episode_sums", 5))
    }
    reset_reward_state(mask=wp.array([0, 1, 0, 1], dtype=wp.int32, device=device), **arrays)
    for array in arrays.values():
        np.testing.assert_array_equal(array.numpy()[:, 0], [1, 0, 1, 0])
    reset_reward_state(mask=wp.array([1, 1, 1, 1], dtype=wp.int32, device=device), episode_sums=arrays["episode_sums"])
    np.testing.assert_array_equal(arrays["episode_sums"].numpy(), 0.0)


def test_launcher_validation(device, npref):
    d = random_inputs(np.random.default_rng(3), npref, 7)
    dtypes = {"base_pose": wp.transform, "base_vel": wp.spatial_vector}
    arrays = {k: wp.array(v, dtype=dtypes.get(k, wp.float32), device=device) for k, v in d.items()}
    out = {
        "weights": wp.zeros(8, dtype=float, device=device),
        "terms": wp.zeros((7, 8), dtype=float, device=device),
        "total": wp.zeros(7, dtype=float, device=device),
    }

    def call(**changes):
        compute_prior_knowledge_rewards(**{**arrays, **out, "dt": DT, **changes})

    with pytest.raises(ValueError, match=r"^weights: expected shape \(8,\), got \(5,\)"):
        call(weights=wp.zeros(5, dtype=float, device=device))
    with pytest.raises(ValueError, match=r"^joint_q: expected shape \(7, 8\), got \(7, 9\)"):
        call(joint_q=wp.zeros((7, 9), dtype=float, device=device))
    with pytest.raises(ValueError, match=r"^last_actions: expected shape \(7, 8\), got \(7, 6\)"):
        call(last_actions=wp.zeros((7, 6), dtype=float, device=device))
    with pytest.raises(ValueError, match=r"^commands: expected shape \(7, 3\)"):
        call(commands=wp.zeros((7, 2), dtype=float, device=device))
    with pytest.raises(ValueError, match="^base_vel: expected dtype spatial_vectorf"):
        call(base_vel=wp.zeros(7, dtype=wp.vec3, device=device))
    with pytest.raises(ValueError, match="^dt: must be > 0"):
        call(dt=0.0)
    with pytest.raises(ValueError, match="^sigma: must be > 0"):
        call(sigma=-1.0)
    with pytest.raises(ValueError, match="^torque_term:"):
        call(torque_term="joint_torque_abs")
    with pytest.raises(ValueError, match="^no_fly:"):
        call(no_fly="never")
    with pytest.raises(ValueError, match="^command_frame:"):
        call(command_frame="heading")
    with pytest.raises(ValueError, match="^last_actions: required when actions is given"):
        update_reward_state(dt=DT, actions=arrays["actions"])
    with pytest.raises(ValueError, match="^feet_air_time: nothing to update"):
        update_reward_state(dt=DT)
    with pytest.raises(ValueError, match="^weights: expected a wp.array"):
        update_reward_state(dt=DT, terms=out["terms"], episode_sums=wp.zeros((7, 8), dtype=float, device=device))
    with pytest.raises(ValueError, match="^episode_sums: expected shape"):
        reset_reward_state(
            mask=wp.zeros(7, dtype=wp.int32, device=device),
            episode_sums=wp.zeros((6, 8), dtype=float, device=device),
        )

    def contact_guided(**overrides):
        compute_contact_guided_rewards(
            **{
                "base_pose": arrays["base_pose"],
                "base_vel": arrays["base_vel"],
                "commands": arrays["commands"],
                "terrain_z": wp.zeros(7, dtype=float, device=device),
                "weights": wp.zeros(5, dtype=float, device=device),
                "terms": wp.zeros((7, 5), dtype=float, device=device),
                "total": out["total"],
                "base_height_target": 0.4,
                **overrides,
            }
        )

    with pytest.raises(ValueError, match="^terrain_z: expected shape"):
        contact_guided(terrain_z=wp.zeros(3, dtype=float, device=device))
    with pytest.raises(ValueError, match="^command_frame:"):
        contact_guided(command_frame="heading")


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
@pytest.mark.parametrize("only_positive", [False, True])
def test_finish_rewards_matches_reference(device, world_count, only_positive):
    rng = np.random.default_rng(world_count)
    total = rng.normal(0.0, 1.0, world_count).astype(np.float32)
    terminated = (rng.random(world_count) < 0.3).astype(np.float32)
    want = np.maximum(total, 0.0) if only_positive else total.copy()
    want = want + np.float32(-5.0) * terminated
    out = wp.array(total, device=device)
    finish_rewards(out, wp.array(terminated, device=device), termination_penalty=-5.0, only_positive=only_positive)
    np.testing.assert_allclose(out.numpy(), want, rtol=1e-6, atol=1e-6)


def test_finish_rewards_edge_cases(device):
    # a time-out (terminated 0) gets no penalty; clipping happens before the penalty (legged_gym order),
    # so a terminated world's reward can be below 0 even with only_positive; penalty 0 changes nothing.
    total = wp.array(np.array([-1.0, -1.0, 2.0, 0.0], np.float32), device=device)
    terminated = wp.array(np.array([0.0, 1.0, 1.0, 0.0], np.float32), device=device)
    finish_rewards(total, terminated, termination_penalty=-3.0, only_positive=True)
    np.testing.assert_array_equal(total.numpy(), [0.0, -3.0, -1.0, 0.0])
    finish_rewards(total, terminated, termination_penalty=0.0)
    np.testing.assert_array_equal(total.numpy(), [0.0, -3.0, -1.0, 0.0])
    empty = wp.zeros(0, dtype=float, device=device)
    finish_rewards(empty, empty, termination_penalty=-1.0)  # no worlds: no launch
    # an unsound world (non-finite 1, diverged 2) earns 0 before the clip and the penalty: a diverged world's
    # finite terms are garbage (here -1e6); a sound one keeps its total
    total = wp.array(np.array([-1e6, -1e6, 2.0, 3.0], np.float32), device=device)
    terminated = wp.array(np.array([1.0, 1.0, 0.0, 1.0], np.float32), device=device)
    unsound = wp.array(np.array([2, 1, 0, 0], np.int32), device=device)
    finish_rewards(total, terminated, termination_penalty=-3.0, unsound=unsound)
    np.testing.assert_array_equal(total.numpy(), [-3.0, -3.0, 2.0, 0.0])


def test_finish_rewards_validation(device):
    total = wp.zeros(3, dtype=float, device=device)
    with pytest.raises(ValueError, match=r"^terminated: expected shape \(3,\), got \(2,\)"):
        finish_rewards(total, wp.zeros(2, dtype=float, device=device), termination_penalty=-1.0)
    with pytest.raises(ValueError, match="^termination_penalty: must be finite"):
        finish_rewards(total, total, termination_penalty=float("nan"))
    with pytest.raises(ValueError, match="^terminated: expected dtype"):
        finish_rewards(total, wp.zeros(3, dtype=wp.int32, device=device), termination_penalty=-1.0)
    with pytest.raises(ValueError, match=r"^unsound: expected shape \(3,\), got \(2,\)"):
        finish_rewards(total, total, termination_penalty=-1.0, unsound=wp.zeros(2, dtype=wp.int32, device=device))
    with pytest.raises(ValueError, match="^unsound: expected dtype int32"):
        finish_rewards(total, total, termination_penalty=-1.0, unsound=total)
