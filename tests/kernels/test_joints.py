"""joints: actions -> joint targets and action-ordered joint state, against NumPy references."""

import numpy as np
import pytest
import warp as wp

from newton_stairs.kernels.joints import apply_actions, gather_joint_state

pytestmark = pytest.mark.usefixtures("warp_mode")

WORLD_COUNTS = (1, 7, 1024)
ACTION_COUNT = 8  # 6 leg joints + 2 wheels, like the wheeled biped
COORDS = 7 + ACTION_COUNT
DOFS = 6 + ACTION_COUNT
CLIP = 1.0
FILL = -7.0


def random_layout(rng):
    """Action order is a permutation of DoF order (as depth-first DoFs vs the robot's action_joints)."""
    perm = rng.permutation(ACTION_COUNT).astype(np.int32)
    velocity_driven = np.zeros(ACTION_COUNT, np.int32)
    velocity_driven[-2:] = 1  # the last two actions are the wheels
    return {
        "action_coord": 7 + perm,
        "action_dof": 6 + perm,
        "default_pos": rng.uniform(-0.5, 0.5, ACTION_COUNT).astype(np.float32),
        "scale": (rng.uniform(0.1, 0.5, ACTION_COUNT) * np.where(velocity_driven, 40.0, 1.0)).astype(np.float32),
        "velocity_driven": velocity_driven,
    }


def reference_targets(actions, layout, target_q, target_qd):
    """Targets in float64: non-finite -> 0, clip, then position or velocity target; other entries kept."""
    a = np.where(np.isfinite(actions), actions, 0.0).astype(np.float64)
    a = np.clip(a, -CLIP, CLIP)
    target_q, target_qd = target_q.astype(np.float64), target_qd.astype(np.float64)
    for i in range(ACTION_COUNT):
        if layout["velocity_driven"][i]:
            target_qd[:, layout["action_dof"][i]] = layout["scale"][i] * a[:, i]
        else:
            target_q[:, layout["action_coord"][i]] = layout["default_pos"][i] + layout["scale"][i] * a[:, i]
    return target_q, target_qd, a


def run_apply(actions, layout, device, target_q=None, target_qd=None):
    world_count = actions.shape[0]
    if target_q is None:
        target_q = np.full((world_count, COORDS), FILL, np.float32)
    if target_qd is None:
        target_qd = np.full((world_count, DOFS), FILL, np.float32)
    wq = wp.array(target_q, dtype=float, device=device)
    wqd = wp.array(target_qd, dtype=float, device=device)
    applied = wp.full((world_count, ACTION_COUNT), FILL, dtype=float, device=device)
    apply_actions(
        wp.array(actions, dtype=float, device=device),
        *(wp.array(layout[k], device=device) for k in ("action_coord", "action_dof", "default_pos", "scale")),
        wp.array(layout["velocity_driven"], device=device),
        wq,
        wqd,
        applied,
        clip=CLIP,
    )
    return wq.numpy(), wqd.numpy(), applied.numpy()


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_apply_actions_matches_reference(device, world_count):
    rng = np.random.default_rng(world_count)
    layout = random_layout(rng)
    actions = rng.normal(0.0, 1.5, (world_count, ACTION_COUNT)).astype(np.float32)  # a third beyond the clip
    got = run_apply(actions, layout, device)
    want = reference_targets(actions, layout, np.full((world_count, COORDS), FILL), np.full((world_count, DOFS), FILL))
    for g, w in zip(got, want, strict=True):
        np.testing.assert_allclose(g, w, rtol=1e-6, atol=1e-6)


def test_only_the_driving_target_is_written(device):
    """Base coordinates/DoFs, a wheel's position target and a leg's velocity target keep their values."""
    layout = random_layout(np.random.default_rng(1))
    target_q, target_qd, _ = run_apply(np.full((3, ACTION_COUNT), 0.3, np.float32), layout, device)
    velocity = layout["velocity_driven"] != 0
    np.testing.assert_array_equal(target_q[:, :7], FILL)
    np.testing.assert_array_equal(target_qd[:, :6], FILL)
    np.testing.assert_array_equal(target_q[:, layout["action_coord"][velocity]], FILL)
    np.testing.assert_array_equal(target_qd[:, layout["action_dof"][~velocity]], FILL)
    assert not np.any(target_q[:, layout["action_coord"][~velocity]] == FILL)
    assert not np.any(target_qd[:, layout["action_dof"][velocity]] == FILL)


def test_clip_boundaries(device):
    """a = +-clip passes unchanged, beyond it is clipped to +-clip; default_pos 0 and scale 1 make the
    targets equal the clipped actions (float32-exact)."""
    layout = random_layout(np.random.default_rng(2))
    layout["default_pos"][:] = 0.0
    layout["scale"][:] = 1.0
    actions = np.array([[1.0, -1.0, 1.5, -1.5, 0.25, -0.25, 3.0, -1.0]], np.float32)
    want = np.clip(actions, -1.0, 1.0)
    target_q, target_qd, applied = run_apply(actions, layout, device)
    np.testing.assert_array_equal(applied, want)
    position = layout["velocity_driven"] == 0
    np.testing.assert_array_equal(target_q[0, layout["action_coord"][position]], want[0, position])
    np.testing.assert_array_equal(target_qd[0, layout["action_dof"][~position]], want[0, ~position])


def test_nonfinite_action_holds_default(device):
    """NaN and +-inf actions are applied as 0: position target = default_pos, velocity target = 0, and
    ``applied`` (the next step's last_actions) is 0, so nothing non-finite leaves the kernel."""
    layout = random_layout(np.random.default_rng(3))
    actions = np.array([[np.nan, np.inf, -np.inf, np.nan, 0.0, np.nan, np.nan, np.inf]], np.float32)
    target_q, target_qd, applied = run_apply(actions, layout, device)
    np.testing.assert_array_equal(applied, 0.0)
    position = layout["velocity_driven"] == 0
    np.testing.assert_array_equal(target_q[0, layout["action_coord"][position]], layout["default_pos"][position])
    np.testing.assert_array_equal(target_qd[0, layout["action_dof"][~position]], 0.0)


def test_apply_actions_through_views(device):
    """Strided actions (columns of a wider buffer) and a column view of the targets are honoured."""
    rng = np.random.default_rng(4)
    layout = random_layout(rng)
    wide_actions = rng.normal(0.0, 1.5, (9, ACTION_COUNT + 3)).astype(np.float32)
    target_q = wp.full((9, COORDS + 2), FILL, dtype=float, device=device)
    target_qd = wp.full((9, DOFS), FILL, dtype=float, device=device)
    applied = wp.zeros((9, ACTION_COUNT), dtype=float, device=device)
    apply_actions(
        wp.array(wide_actions, dtype=float, device=device)[:, 2 : 2 + ACTION_COUNT],
        *(wp.array(layout[k], device=device) for k in ("action_coord", "action_dof", "default_pos", "scale")),
        wp.array(layout["velocity_driven"], device=device),
        target_q[:, 2:],
        target_qd,
        applied,
        clip=CLIP,
    )
    want = reference_targets(
        wide_actions[:, 2 : 2 + ACTION_COUNT], layout, np.full((9, COORDS), FILL), np.full((9, DOFS), FILL)
    )
    np.testing.assert_array_equal(target_q.numpy()[:, :2], FILL)
    np.testing.assert_allclose(target_q.numpy()[:, 2:], want[0], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(target_qd.numpy(), want[1], rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(applied.numpy(), want[2], rtol=1e-6, atol=1e-6)


def run_gather(q, qd, f, layout, device):
    world_count = q.shape[0]
    outs = [wp.full((world_count, ACTION_COUNT), FILL, dtype=float, device=device) for _ in range(3)]
    gather_joint_state(
        q, qd, f, wp.array(layout["action_coord"], device=device), wp.array(layout["action_dof"], device=device), *outs
    )
    return [o.numpy() for o in outs]


@pytest.mark.parametrize("world_count", WORLD_COUNTS)
def test_gather_joint_state_matches_reference(device, world_count):
    """joint_pos[w, i] = q[w, action_coord[i]], joint_vel/torque from qd/f at action_dof[i]; the state
    arrays are row views of a flat per-model array, as ``model.joint_q.reshape`` gives, plus a NaN that
    must come through unchanged."""
    rng = np.random.default_rng(world_count + 10)
    layout = random_layout(rng)
    q = rng.normal(size=(world_count, COORDS)).astype(np.float32)
    qd = rng.normal(size=(world_count, DOFS)).astype(np.float32)
    f = rng.normal(size=(world_count, DOFS)).astype(np.float32) * 30.0
    q[0, layout["action_coord"][0]] = np.nan
    arrays = [wp.array(a.reshape(-1), dtype=float, device=device).reshape(a.shape) for a in (q, qd, f)]
    pos, vel, torque = run_gather(*arrays, layout, device)
    np.testing.assert_array_equal(pos, q[:, layout["action_coord"]])
    np.testing.assert_array_equal(vel, qd[:, layout["action_dof"]])
    np.testing.assert_array_equal(torque, f[:, layout["action_dof"]])
    assert np.isnan(pos[0, 0])


def test_gather_joint_state_strided_inputs(device):
    """Column views (e.g. the actuated part of a wider observable buffer) are read through their strides."""
    rng = np.random.default_rng(5)
    layout = random_layout(rng)
    q = rng.normal(size=(7, COORDS + 4)).astype(np.float32)
    qd = rng.normal(size=(7, DOFS + 3)).astype(np.float32)
    f = rng.normal(size=(7, 2 * DOFS)).astype(np.float32)
    views = [
        wp.array(q, device=device)[:, 4:],
        wp.array(qd, device=device)[:, 3:],
        wp.array(f, device=device)[:, DOFS:],
    ]
    pos, vel, torque = run_gather(*views, layout, device)
    np.testing.assert_array_equal(pos, q[:, 4:][:, layout["action_coord"]])
    np.testing.assert_array_equal(vel, qd[:, 3:][:, layout["action_dof"]])
    np.testing.assert_array_equal(torque, f[:, DOFS:][:, layout["action_dof"]])


def test_apply_actions_validation(device):
    layout = random_layout(np.random.default_rng(6))
    maps = [wp.array(layout[k], device=device) for k in ("action_coord", "action_dof", "default_pos", "scale")]
    vel = wp.array(layout["velocity_driven"], device=device)
    actions = wp.zeros((7, ACTION_COUNT), dtype=float, device=device)
    tq = wp.zeros((7, COORDS), dtype=float, device=device)
    tqd = wp.zeros((7, DOFS), dtype=float, device=device)
    applied = wp.zeros((7, ACTION_COUNT), dtype=float, device=device)

    def call(*args, clip=CLIP):
        apply_actions(*args, clip=clip)

    with pytest.raises(ValueError, match=r"^action_coord: expected shape \(8,\), got \(7,\)"):
        call(actions, maps[0][:7], *maps[1:], vel, tq, tqd, applied)
    with pytest.raises(ValueError, match="^action_dof: expected dtype int32, got float32"):
        call(actions, maps[0], maps[2], *maps[2:], vel, tq, tqd, applied)
    with pytest.raises(ValueError, match="^velocity_driven: expected dtype int32"):
        call(actions, *maps, maps[3], tq, tqd, applied)
    with pytest.raises(ValueError, match=r"^joint_target_q: expected shape \(7, \*\), got \(6, 15\)"):
        call(actions, *maps, vel, tq[:6], tqd, applied)
    with pytest.raises(ValueError, match=r"^applied: expected shape \(7, 8\)"):
        call(actions, *maps, vel, tq, tqd, applied[:, :7])
    with pytest.raises(ValueError, match="^actions: expected a wp.array"):
        call(np.zeros((7, ACTION_COUNT)), *maps, vel, tq, tqd, applied)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="^clip: must be"):
            call(actions, *maps, vel, tq, tqd, applied, clip=bad)


def test_gather_joint_state_validation(device):
    layout = random_layout(np.random.default_rng(7))
    coord = wp.array(layout["action_coord"], device=device)
    dof = wp.array(layout["action_dof"], device=device)
    q = wp.zeros((7, COORDS), dtype=float, device=device)
    qd = wp.zeros((7, DOFS), dtype=float, device=device)
    outs = [wp.zeros((7, ACTION_COUNT), dtype=float, device=device) for _ in range(3)]
    with pytest.raises(ValueError, match=r"^joint_f: expected shape \(7, 14\), got \(7, 13\)"):
        gather_joint_state(q, qd, qd[:, 1:], coord, dof, *outs)
    with pytest.raises(ValueError, match=r"^action_dof: expected shape \(8,\), got \(7,\)"):
        gather_joint_state(q, qd, qd, coord, dof[:7], *outs)
    with pytest.raises(ValueError, match=r"^joint_torque: expected shape \(7, 8\), got \(7, 7\)"):
        gather_joint_state(q, qd, qd, coord, dof, *outs[:2], outs[2][:, :7])
    with pytest.raises(ValueError, match="^joint_qd: expected dtype float32, got int32"):
        gather_joint_state(q, wp.zeros((7, DOFS), dtype=wp.int32, device=device), qd, coord, dof, *outs)
