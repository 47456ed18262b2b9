"""A scripted balance controller for the wheeled biped, for the demo and the model tests.

It proves the robot model is balanceable and drivable before any policy exists; trained policies
replace it. It reads the state on the host every control step (numpy), so it is not meant for the
training loop, which does no host synchronisation.

Control law (an inverted pendulum on wheels, legs held at their default pose by the leg PD drives):
the wheel velocity target is the current wheel speed plus

    k_pitch * pitch + k_pitch_rate * pitch_rate + k_vel * (v - v_cmd) + k_pos * (x - x_cmd(t)),

so the velocity drive (torque = kd * (target - speed)) applies a torque proportional to that sum. A
forward lean (pitch > 0, nose down) drives the wheels forward under the centre of mass; the velocity
and position terms are positive because the robot must first roll back to lean into a forward start
(non-minimum phase), as in any LQR of a wheeled inverted pendulum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BalanceGains:
    k_pitch: float = 60.0
    """[rad/s per rad] of wheel-speed increment."""
    k_pitch_rate: float = 10.0
    """[rad/s per rad/s]"""
    k_vel: float = 8.0
    """[rad/s per m/s]"""
    k_pos: float = 4.0
    """[rad/s per m]"""


def base_pitch(quat_xyzw: np.ndarray) -> np.ndarray:
    """Pitch about the world Y axis [rad] of (N, 4) quaternions; positive = nose down (leaning forward)."""
    x, y, z, w = quat_xyzw.T
    return np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))


class WheelBalanceController:
    """Balances every world of a wheeled-biped :class:`~newton_stairs.scene.Scene` at its own speed."""

    def __init__(self, scene, v_cmd: np.ndarray | float = 0.0, gains: BalanceGains | None = None):
        info = scene.robot
        if info.kind != "wheeled_biped":
            raise ValueError(f"WheelBalanceController needs the wheeled biped, got {info.kind}")
        if info.dof_offset != 6:
            raise ValueError("WheelBalanceController needs a floating base (RobotCfg.fixed_base=False)")
        self.scene = scene
        self.gains = gains or BalanceGains()
        self.v_cmd = np.broadcast_to(np.asarray(v_cmd, dtype=np.float64), (scene.world_count,)).copy()
        self.dofs_per_world = scene.model.joint_dof_count // scene.world_count
        self.coords_per_world = scene.model.joint_coord_count // scene.world_count
        self.bodies_per_world = scene.model.body_count // scene.world_count
        self.wheel_dofs = [info.dof_offset + info.dof_joints.index(n) for n in ("left_wheel", "right_wheel")]
        self.time = 0.0

    def apply(self) -> None:
        """Writes wheel velocity targets for the next control step from the current state."""
        s, n = self.scene, self.scene.world_count
        q = s.state_0.joint_q.numpy().reshape(n, self.coords_per_world)
        qd = s.state_0.joint_qd.numpy().reshape(n, self.dofs_per_world)
        base_qd = s.state_0.body_qd.numpy().reshape(n, self.bodies_per_world, 6)[:, 0]
        g = self.gains
        pitch = base_pitch(q[:, 3:7])
        x_cmd = self.v_cmd * self.time
        push = (
            g.k_pitch * pitch
            + g.k_pitch_rate * base_qd[:, 4]
            + g.k_vel * (base_qd[:, 0] - self.v_cmd)
            + g.k_pos * (q[:, 0] - x_cmd)
        )
        target = np.zeros((n, self.dofs_per_world), dtype=np.float32)
        wheel_speed = qd[:, self.wheel_dofs].mean(axis=1)
        target[:, self.wheel_dofs] = (wheel_speed + push)[:, None]
        s.control.joint_target_qd.assign(target.reshape(-1))
        self.time += s.sim.control_dt
