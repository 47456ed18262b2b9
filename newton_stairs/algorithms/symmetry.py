"""Left/right mirror functions for rsl-rl's symmetry extension (prior-knowledge seed, eq. 9).

rsl-rl's ``Symmetry`` calls ``data_augmentation_func(env=, obs=, actions=)`` and expects the batch with
its mirrored copy appended (2x the samples). Mirroring about the robot's sagittal (x-z) plane:

- base linear velocity, projected gravity: y flips; base angular velocity: x (roll) and z (yaw) flip;
  commands (vx, vy, yaw rate): vy and yaw rate flip;
- joint terms (positions, velocities, actions, in action order): each left joint swaps with its right
  twin; roll and yaw joints change sign (a left roll is a right roll mirrored), pitch, knee, ankle and
  wheel joints keep it (wheels spin about the lateral axis);
- height scan: point (x, y) swaps with (x, -y);
- contact features: the left and right force vectors swap with their y component negated;
- the contact gates (bc_weight) are symmetric (max over the wheels) and stay.

Every group of the observation TensorDict is mirrored by one gather and one sign multiply, from tables
built once per env from its observation layouts, so a new term size needs no hand-written index.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SIGN_FLIPPING_JOINTS = ("hip_roll", "hip_yaw")
"""Joint types whose angle changes sign under the left/right mirror."""

_VECTOR_SIGNS = {
    "base_lin_vel_b": (1.0, -1.0, 1.0),
    "base_ang_vel_b": (-1.0, 1.0, -1.0),
    "projected_gravity_b": (1.0, -1.0, 1.0),
    "commands": (1.0, -1.0, -1.0),
}


def joint_mirror(names: tuple[str, ...] | list[str]) -> tuple[np.ndarray, np.ndarray]:
    """(index, sign) such that mirrored[i] = sign[i] * value[index[i]] for joints listed by ``names``."""
    index = np.empty(len(names), dtype=np.int64)
    sign = np.ones(len(names), dtype=np.float32)
    for i, name in enumerate(names):
        side, _, joint = name.partition("_")
        twin = {"left": "right", "right": "left"}.get(side)
        if twin is None or f"{twin}_{joint}" not in names:
            raise ValueError(f"names: joint {name!r} has no left/right twin in {list(names)}")
        index[i] = list(names).index(f"{twin}_{joint}")
        sign[i] = -1.0 if joint in SIGN_FLIPPING_JOINTS else 1.0
    return index, sign


def scan_mirror(pattern: np.ndarray) -> np.ndarray:
    """Index of the point (x, -y) for each point (x, y) of a scan pattern (ray_count, 2)."""
    pattern = np.asarray(pattern, dtype=np.float64)
    index = np.empty(len(pattern), dtype=np.int64)
    for k, (x, y) in enumerate(pattern):
        matches = np.flatnonzero(np.all(np.abs(pattern - (x, -y)) < 1e-6, axis=1))
        if len(matches) != 1:
            raise ValueError(
                f"pattern: point ({x}, {y}) has no mirror image (x, {-y}); the scan must be symmetric in y"
            )
        index[k] = matches[0]
    return index


@dataclass
class MirrorTable:
    """mirrored[:, j] = sign[j] * value[:, index[j]] for one observation group (or the actions)."""

    index: np.ndarray
    sign: np.ndarray

    def check(self) -> None:
        """A mirror is an involution: applying it twice is the identity."""
        twice = self.index[self.index]
        if not (np.array_equal(twice, np.arange(len(self.index))) and np.all(self.sign * self.sign[self.index] == 1)):
            raise ValueError("mirror table is not an involution")


def layout_mirror(layout, joint_names: tuple[str, ...], pattern: np.ndarray | None) -> MirrorTable:
    """Mirror table of one ``ObsLayout`` whose joint terms list the first ``size`` of ``joint_names``."""
    index = np.arange(layout.obs_dim, dtype=np.int64)
    sign = np.ones(layout.obs_dim, dtype=np.float32)
    for term in layout.terms:
        start = layout.slice(term.name).start
        if term.name in _VECTOR_SIGNS:
            sign[start : start + 3] = _VECTOR_SIGNS[term.name][: term.size]
        elif term.name in ("joint_pos_rel", "joint_vel", "last_actions"):
            j_index, j_sign = joint_mirror(joint_names[: term.size])
            index[start : start + term.size] = start + j_index
            sign[start : start + term.size] = j_sign
        elif term.name == "height_scan":
            if pattern is None or len(pattern) != term.size:
                raise ValueError(
                    f"pattern: the height_scan term has {term.size} points, pattern has none or another size"
                )
            index[start : start + term.size] = start + scan_mirror(pattern)
    table = MirrorTable(index, sign)
    table.check()
    return table


def contact_mirror(bodies: int = 2) -> MirrorTable:
    """Contact features [f_left xyz, f_right xyz, friction]: swap the bodies, negate their y."""
    if bodies != 2:
        raise ValueError(f"bodies: the contact features mirror a left/right pair, got {bodies} bodies")
    index = np.array([3, 4, 5, 0, 1, 2, 6], dtype=np.int64)
    sign = np.array([1, -1, 1, 1, -1, 1, 1], dtype=np.float32)
    return MirrorTable(index, sign)


class ObservationMirror:
    """Mirror tables for every observation group and the actions of one env, applied on torch tensors."""

    def __init__(self, tables: dict[str, MirrorTable], actions: MirrorTable, device):
        import torch

        self.groups = {
            name: (torch.as_tensor(t.index, device=device), torch.as_tensor(t.sign, device=device))
            for name, t in tables.items()
        }
        self.actions = (torch.as_tensor(actions.index, device=device), torch.as_tensor(actions.sign, device=device))

    @staticmethod
    def _apply(value, table):
        index, sign = table
        return value[..., index] * sign

    def mirror_obs(self, obs):
        """A TensorDict with every group mirrored (groups without a table, e.g. bc_weight, are copied)."""
        out = obs.clone()
        for name in obs.keys():
            if name in self.groups:
                out[name] = self._apply(obs[name], self.groups[name])
        return out

    def mirror_actions(self, actions):
        return self._apply(actions, self.actions)


def env_mirror(env) -> ObservationMirror:
    """The env's ``ObservationMirror``, built on first use from its layouts, joint names and scan patterns."""
    mirror = getattr(env, "_observation_mirror", None)
    if mirror is None:
        joints = env.robot.action_joints
        patterns = {"critic": env.critic_pattern.numpy()}
        if env.policy_pattern.shape[0]:
            patterns["policy"] = patterns["teacher"] = env.policy_pattern.numpy()
        tables = {name: layout_mirror(layout, joints, patterns.get(name)) for name, layout in env.layouts.items()}
        tables["contact"] = contact_mirror()
        actions = MirrorTable(*joint_mirror(joints[: env.num_actions]))
        mirror = ObservationMirror(tables, actions, env.device)
        env._observation_mirror = mirror
    return mirror


def mirror_augmentation(env, obs=None, actions=None):
    """rsl-rl ``data_augmentation_func``: returns (obs and its mirror, actions and their mirror); None stays None."""
    import torch

    mirror = env_mirror(env)
    obs_aug = None if obs is None else torch.cat([obs, mirror.mirror_obs(obs)], dim=0)
    actions_aug = None if actions is None else torch.cat([actions, mirror.mirror_actions(actions)], dim=0)
    return obs_aug, actions_aug
