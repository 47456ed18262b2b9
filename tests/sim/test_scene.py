"""Scene construction: world replication with per-world stairs, graph capture, configuration checks."""

import numpy as np
import pytest

from newton_stairs.authoring.stairs import StairsParams
from newton_stairs.config import RobotCfg, SimCfg
from newton_stairs.scene import Scene

pytestmark = pytest.mark.slow


def _rollout(scene, steps):
    rng = np.random.default_rng(0)
    dofs = scene.model.joint_dof_count
    out = []
    for _ in range(steps):
        scene.control.joint_target_qd.assign(rng.uniform(-5, 5, dofs).astype(np.float32))
        scene.step()
        out.append(scene.state_0.joint_q.numpy().copy())
    return np.stack(out)


@pytest.mark.parametrize("control_dt", [0.02, 0.015])  # 4 and 3 substeps (odd: the ping-pong fix-up)
def test_graph_replay_matches_eager_stepping(control_dt):
    sim = SimCfg(control_dt=control_dt)
    stairs = StairsParams(riser_height=0.1, approach_length=0.5)
    graph = Scene(RobotCfg("wheeled_biped"), stairs, 2, "cpu", sim)
    eager = Scene(RobotCfg("wheeled_biped"), stairs, 2, "cpu", SimCfg(control_dt=control_dt, use_graph=False))
    assert graph.graph is not None and eager.graph is None
    assert graph.sim.decimation == round(control_dt / 0.005)
    a, b = _rollout(graph, 10), _rollout(eager, 10)
    assert np.isfinite(a).all()
    np.testing.assert_array_equal(a, b)


def test_worlds_get_their_own_stairs_and_do_not_interact():
    low, high = StairsParams(riser_height=0.05), StairsParams(riser_height=0.25)
    scene = Scene(RobotCfg("wheeled_biped"), [low, low, high], 3, "cpu")
    assert scene.model.world_count == 3
    shape_world = scene.model.shape_world.numpy()
    scale = scene.model.shape_scale.numpy()
    labels = scene.model.shape_label
    tops = {}
    for i, label in enumerate(labels):
        if label.endswith("step_00"):
            tops[int(shape_world[i])] = 2 * scale[i][2]  # box half-extent z -> full riser height
    assert tops == pytest.approx({0: 0.05, 1: 0.05, 2: 0.25})
    # all robots spawn at the same place: worlds are separate, so none collides with another
    q = scene.state_0.joint_q.numpy().reshape(3, -1)
    np.testing.assert_allclose(q[0], q[2])
    for _ in range(5):
        scene.step()
    q = scene.state_0.joint_q.numpy().reshape(3, -1)
    np.testing.assert_allclose(q[0, :3], q[1, :3], atol=1e-6)


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="world_count"):
        Scene(RobotCfg(), None, 0, "cpu")
    with pytest.raises(ValueError, match="one StairsParams per world"):
        Scene(RobotCfg(), [StairsParams()] * 2, 3, "cpu")
