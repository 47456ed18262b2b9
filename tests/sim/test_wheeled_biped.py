"""The wheeled biped model in Newton: leg PD, balanceability, driving, riser contact forces.

Per-wheel contact forces are read as the design fixes them: Newton's ``SensorContact`` on the wheel
shapes, fed by SolverMuJoCo's CONTACT_F observable (``Scene.contact_forces``, world frame, N).
"""

import math

import numpy as np
import pytest

from newton_stairs.authoring.stairs import StairsParams
from newton_stairs.config import RobotCfg
from newton_stairs.scene import Scene
from newton_stairs.scripted import WheelBalanceController, base_pitch

pytestmark = pytest.mark.slow

STEPS = 150  # 3 s at 50 Hz
RISER_X = 1.0


@pytest.fixture(scope="module")
def rollout():
    """Three worlds driven by the scripted balance controller for 3 s.

    world 0: flat ground, v_cmd = 0 (balance); world 1: flat ground, v_cmd = 0.5 m/s (drive);
    world 2: a 10 cm riser 1 m ahead, v_cmd = 0.8 m/s (drives into the riser).
    """
    flat = StairsParams(riser_height=0.10, approach_length=30.0)
    riser = StairsParams(riser_height=0.10, approach_length=RISER_X)
    scene = Scene(RobotCfg("wheeled_biped"), [flat, flat, riser], 3, "cpu")
    ctrl = WheelBalanceController(scene, v_cmd=np.array([0.0, 0.5, 0.8]))
    n = scene.world_count
    coords = scene.model.joint_coord_count // n
    trace = {"q": [], "force": []}
    for _ in range(STEPS):
        ctrl.apply()
        scene.step()
        trace["q"].append(scene.state_0.joint_q.numpy().reshape(n, coords).copy())
        trace["force"].append(scene.contact_forces.numpy().copy())
    return scene, {k: np.stack(v) for k, v in trace.items()}


def test_fixed_base_leg_pd_holds_default_pose():
    scene = Scene(RobotCfg("wheeled_biped", fixed_base=True), None, 1, "cpu")
    info = scene.robot
    assert info.coord_offset == 0
    for _ in range(50):
        scene.step()
    q = scene.state_0.joint_q.numpy()
    legs = [info.action_to_dof[i] for i in range(6)]
    default = np.array(info.default_joint_pos[:6])
    error_deg = np.degrees(np.abs(q[legs] - default))
    assert np.all(np.isfinite(q))
    assert error_deg.max() < 3.0, error_deg


def test_balance_controller_keeps_it_upright_for_2s(rollout):
    scene, trace = rollout
    q = trace["q"][: int(2.0 / scene.sim.control_dt), 0]
    assert np.all(np.isfinite(trace["q"]))
    pitch = base_pitch(q[:, 3:7])
    assert np.abs(pitch).max() < 0.3
    # the base stays at standing height (no collapse): within 5 cm of the standing base height
    assert np.abs(q[:, 2] - scene.robot.standing_base_height).max() < 0.05


def test_commanded_wheel_velocity_moves_the_base_forward(rollout):
    scene, trace = rollout
    x_still, x_drive = trace["q"][-1, 0, 0], trace["q"][-1, 1, 0]
    assert abs(x_still) < 0.6
    assert x_drive > 0.5  # 0.5 m/s for 3 s, minus the start-up
    assert x_drive - x_still > 0.5


def test_driving_into_a_riser_gives_a_large_horizontal_wheel_force(rollout):
    scene, trace = rollout
    force = trace["force"][:, 2]  # (steps, wheel, xyz) of the riser world
    robot_weight = scene.robot.total_mass * 9.81
    on_flat = force[20:60]  # balanced, rolling on the approach
    assert np.abs(on_flat[..., 2]).mean() == pytest.approx(robot_weight / 2, rel=0.15)
    f_xy = np.linalg.norm(force[..., :2], axis=-1)
    hits = np.argwhere(f_xy > 0.5 * robot_weight)
    assert len(hits), f"no horizontal wheel force above half the weight; max {f_xy.max():.1f} N"
    step, wheel = hits[0]  # the first impact
    peak = force[step, wheel]
    assert peak[0] < 0  # the riser pushes the wheel back (-x)
    assert abs(peak[0]) > abs(peak[1])
    x_at_peak = trace["q"][step, 2, 0]
    wheel_radius = 0.09
    assert x_at_peak + wheel_radius == pytest.approx(RISER_X, abs=0.1)
    # no horizontal spike of that size on flat ground
    assert np.linalg.norm(on_flat[..., :2], axis=-1).max() < 0.2 * f_xy[step, wheel]


def test_no_world_is_lost_to_nan(rollout):
    _, trace = rollout
    assert np.isfinite(trace["force"]).all()
    assert not math.isnan(trace["q"].sum())
