"""The legged biped model in Newton stands under PD with its feet on the ground."""

import numpy as np
import pytest

from newton_stairs.authoring.stairs import StairsParams
from newton_stairs.config import RobotCfg, SimCfg
from newton_stairs.scene import Scene

pytestmark = pytest.mark.slow


def test_biped_stands_for_1s_with_feet_on_the_ground():
    scene = Scene(RobotCfg("biped"), StairsParams(), 1, "cpu")
    heights = []
    for _ in range(50):
        scene.step()
        heights.append(scene.state_0.joint_q.numpy()[2])
    heights = np.array(heights)
    assert np.all(np.isfinite(heights))
    # standing: the base stays within 5 cm of its standing height the whole second
    assert np.abs(heights - scene.robot.standing_base_height).max() < 0.05
    body_q = scene.state_0.body_q.numpy()
    feet = [i for i, label in enumerate(scene.robot.body_labels) if "foot" in label]
    ankle_height = 0.08
    assert body_q[feet, 2] == pytest.approx(ankle_height, abs=0.01)  # soles on the ground, not in the air
    f_z = scene.contact_forces.numpy()[0, :, 2]
    weight = scene.robot.total_mass * 9.81
    assert np.all(f_z > 0.2 * weight)  # both feet carry load
    assert f_z.sum() == pytest.approx(weight, rel=0.1)
    # 128 constraint rows (scene.DEFAULT_NJMAX, not Newton's 64): standing uses 32, nothing overflowed
    assert scene.solver.mjw_data.njmax == 128
    assert scene.solver.mjw_data.nefc.numpy()[0] == 32
    assert scene.solver_overflows.numpy()[0] == 0


def test_dropped_constraint_rows_are_counted_per_substep():
    """With 8 rows (sim.njmax wins over the default) the landed feet's 32 rows overflow at every substep
    until the robot has sunk through the ground with them dropped; each overflowing substep counts once."""
    scene = Scene(RobotCfg("biped"), StairsParams(), 1, "cpu", sim=SimCfg(njmax=8))
    assert scene.solver.mjw_data.njmax == 8
    counts = []
    for _ in range(50):
        scene.step()
        counts.append(int(scene.solver_overflows.numpy()[0]))
    steps = np.diff([0, *counts])
    assert counts[-1] > 0
    assert steps.max() == scene.sim.decimation  # every substep of a step overflowed, counted once each
    assert np.all((steps >= 0) & (steps <= scene.sim.decimation))
    assert scene.state_0.joint_q.numpy()[2] < scene.robot.standing_base_height - 0.05  # sunk: contacts lost
