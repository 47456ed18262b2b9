"""Mirror functions: involutions, left <-> right joints, scan flipped in y, zero loss for a symmetric policy."""

import types

import numpy as np
import pytest
import torch
from tensordict import TensorDict

from newton_stairs.algorithms.symmetry import (
    MirrorTable,
    ObservationMirror,
    contact_mirror,
    joint_mirror,
    layout_mirror,
    mirror_augmentation,
    scan_mirror,
)
from newton_stairs.authoring.robots import BipedParams, WheeledBipedParams
from newton_stairs.kernels.height_scan import make_scan_pattern
from newton_stairs.kernels.observations import ObsLayout, ObsTerm

WHEELED = WheeledBipedParams().action_joints
BIPED = BipedParams().action_joints


def policy_layout(joints, rays):
    legs = sum("wheel" not in j for j in joints)
    return ObsLayout(
        [
            ObsTerm("base_lin_vel_b", 3),
            ObsTerm("base_ang_vel_b", 3),
            ObsTerm("projected_gravity_b", 3),
            ObsTerm("commands", 3),
            ObsTerm("joint_pos_rel", legs),
            ObsTerm("joint_vel", len(joints)),
            ObsTerm("last_actions", len(joints)),
            *([ObsTerm("height_scan", rays)] if rays else []),
        ]
    )


def test_left_joint_maps_to_right_twin_with_roll_and_yaw_negated():
    index, sign = joint_mirror(BIPED)
    names = list(BIPED)
    assert names[index[names.index("left_knee")]] == "right_knee"
    assert names[index[names.index("right_hip_yaw")]] == "left_hip_yaw"
    assert sign[names.index("left_hip_roll")] == -1 and sign[names.index("left_hip_yaw")] == -1
    assert sign[names.index("left_hip_pitch")] == 1 and sign[names.index("left_ankle")] == 1
    index, sign = joint_mirror(WHEELED)
    assert WHEELED[index[WHEELED.index("left_wheel")]] == "right_wheel" and sign[WHEELED.index("left_wheel")] == 1


def test_joint_without_twin_is_rejected():
    with pytest.raises(ValueError, match="no left/right twin"):
        joint_mirror(("left_knee", "right_ankle"))


def test_scan_mirror_flips_y():
    pattern = make_scan_pattern(0.75, 0.5)
    index = scan_mirror(pattern)
    np.testing.assert_allclose(pattern[index], pattern * [1, -1], atol=1e-6)
    np.testing.assert_array_equal(index[index], np.arange(len(pattern)))


@pytest.mark.parametrize("joints, rays", [(WHEELED, 0), (BIPED, 16 * 11)])
def test_layout_mirror_is_an_involution(joints, rays):
    layout = policy_layout(joints, rays)
    pattern = make_scan_pattern(0.75, 0.5) if rays else None
    table = layout_mirror(layout, joints, pattern)
    table.check()
    x = torch.randn(5, layout.obs_dim)
    mirror = ObservationMirror({"policy": table}, MirrorTable(*joint_mirror(joints)), "cpu")
    obs = TensorDict({"policy": x}, batch_size=[5])
    twice = mirror.mirror_obs(mirror.mirror_obs(obs))
    assert torch.equal(twice["policy"], x)
    once = mirror.mirror_obs(obs)["policy"]
    vy = layout.slice("base_lin_vel_b").start + 1
    assert torch.equal(once[:, vy], -x[:, vy])
    yaw_cmd = layout.slice("commands").start + 2
    assert torch.equal(once[:, yaw_cmd], -x[:, yaw_cmd])


def test_contact_mirror_swaps_bodies_and_negates_y():
    m = ObservationMirror({"contact": contact_mirror()}, MirrorTable(np.arange(1), np.ones(1, np.float32)), "cpu")
    f = torch.tensor([[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 0.8]])
    out = m.mirror_obs(TensorDict({"contact": f}, batch_size=[1]))["contact"]
    assert torch.equal(out, torch.tensor([[4.0, -5.0, 6.0, 1.0, -2.0, 3.0, 0.8]]))


def test_symmetric_policy_has_zero_symmetry_loss():
    """f(o) = (h(o) + M_a h(M_o o)) / 2 is symmetric for any h (M_a, M_o involutions), so rsl-rl's mirror
    loss MSE(f(M_o o), M_a f(o)) is 0; a plain random linear h is not symmetric and gives a loss > 0."""
    from rsl_rl.extensions.symmetry import Symmetry

    joints = BIPED
    layout = policy_layout(joints, 16 * 11)
    table = layout_mirror(layout, joints, make_scan_pattern(0.75, 0.5))
    mirror = ObservationMirror({"policy": table}, MirrorTable(*joint_mirror(joints)), "cpu")
    env = types.SimpleNamespace(_observation_mirror=mirror)
    h = torch.nn.Linear(layout.obs_dim, len(joints))

    class Actor(torch.nn.Module):
        def __init__(self, symmetric):
            super().__init__()
            self.symmetric = symmetric

        def forward(self, obs):
            o = obs["policy"]
            if not self.symmetric:
                return h(o)
            mirrored = mirror.mirror_obs(TensorDict({"policy": o}, batch_size=[o.shape[0]]))["policy"]
            return 0.5 * (h(o) + mirror.mirror_actions(h(mirrored)))

    symmetry = Symmetry(env, mirror_augmentation, use_data_augmentation=False, use_mirror_loss=True)
    for symmetric, expect_zero in ((True, True), (False, False)):
        batch = types.SimpleNamespace(observations=TensorDict({"policy": torch.randn(8, layout.obs_dim)}, [8]))
        loss = symmetry.compute_loss(Actor(symmetric), batch, 8)
        assert (loss.item() < 1e-12) == expect_zero, loss.item()


def test_augmentation_doubles_the_batch_and_keeps_none():
    joints = WHEELED
    layout = policy_layout(joints, 0)
    mirror = ObservationMirror(
        {"policy": layout_mirror(layout, joints, None)}, MirrorTable(*joint_mirror(joints)), "cpu"
    )
    env = types.SimpleNamespace(_observation_mirror=mirror)
    obs = TensorDict({"policy": torch.randn(3, layout.obs_dim), "bc_weight": torch.rand(3, 3)}, [3])
    actions = torch.randn(3, 8)
    obs_aug, actions_aug = mirror_augmentation(env, obs=obs, actions=actions)
    assert obs_aug.batch_size[0] == 6 and actions_aug.shape == (6, 8)
    assert torch.equal(obs_aug["bc_weight"][3:], obs["bc_weight"])  # the gates are symmetric
    assert torch.equal(actions_aug[3:, WHEELED.index("right_knee")], actions[:, WHEELED.index("left_knee")])
    assert mirror_augmentation(env, obs=None, actions=actions)[0] is None
    assert mirror_augmentation(env, obs=obs, actions=None)[1] is None


@pytest.mark.slow
def test_env_mirror_of_a_real_biped_env_is_an_involution():
    import dataclasses

    from newton_stairs.algorithms.symmetry import env_mirror
    from newton_stairs.config import biped_stairs
    from newton_stairs.env import StairsEnv

    env = StairsEnv(dataclasses.replace(biped_stairs(), num_envs=2), "cpu")
    mirror = env_mirror(env)
    obs = env.get_observations().clone()
    twice = mirror.mirror_obs(mirror.mirror_obs(obs))
    for name in obs.keys():
        assert torch.equal(twice[name], obs[name]), name
    # standing still at the start: the spawn pose is symmetric up to the spawn noise, and the mirror is exact
    assert set(mirror.groups) == {"policy", "critic", "contact"}
