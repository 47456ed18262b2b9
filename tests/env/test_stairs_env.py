"""StairsEnv on CPU with a few worlds: the VecEnv contract, tasks, curricula, resets, NaN safety, gates."""

import dataclasses

import numpy as np
import pytest
import torch
import warp as wp

from newton_stairs.config import (
    CommandCfg,
    TerrainCfg,
    biped_stairs,
    wheeled_stairs,
    wheeled_stairs_teacher,
)
from newton_stairs.env import StairsEnv

pytestmark = pytest.mark.slow

TASKS = {
    "wheeled-stairs": wheeled_stairs,
    "wheeled-stairs-teacher": wheeled_stairs_teacher,
    "biped-stairs": biped_stairs,
}


def make(task="wheeled-stairs", **overrides):
    cfg = dataclasses.replace(TASKS[task](), num_envs=overrides.pop("num_envs", 3), **overrides)
    return StairsEnv(cfg, "cpu")


def world_view(env, array):
    return wp.to_torch(array).view(env.num_envs, -1)


@pytest.fixture(scope="module")
def envs():
    return {task: make(task) for task in TASKS}


@pytest.mark.parametrize("task", sorted(TASKS))
def test_reset_and_50_steps_are_finite(envs, task):
    env = envs[task]
    gen = torch.Generator().manual_seed(0)
    for _ in range(50):
        obs, rewards, dones, extras = env.step(torch.randn(env.num_envs, env.num_actions, generator=gen))
        for name, value in obs.items():
            assert torch.isfinite(value).all(), name
        assert torch.isfinite(rewards).all()
    assert rewards.shape == (env.num_envs,) and dones.shape == (env.num_envs,)
    assert extras["time_outs"].shape == (env.num_envs,)
    assert all(k.startswith("/") for k in extras["log"])
    assert all(torch.isfinite(torch.as_tensor(v)).all() for v in extras["log"].values())
    # no capacity overflow (contacts or constraint rows dropped) in 50 steps of random actions
    assert extras["log"]["/health/solver_overflows"] == 0 == env.scene.solver_overflows.numpy()[0]


def test_observation_and_action_sizes_follow_config(envs):
    student, teacher, biped = envs["wheeled-stairs"], envs["wheeled-stairs-teacher"], envs["biped-stairs"]
    assert (student.num_actions, teacher.num_actions, biped.num_actions) == (8, 6, 10)
    # student policy: lin 3 + ang 3 + gravity 3 + commands 3 + leg pos 6 + joint vel 8 + last actions 8
    assert student.obs["policy"].shape == (3, 34)
    # the student's teacher group is exactly the teacher task's policy group
    assert student.layouts["teacher"].slices == teacher.layouts["policy"].slices
    assert student.obs["teacher"].shape == teacher.obs["policy"].shape == (3, 30)
    assert student.obs["bc_weight"].shape == (3, 3) and "bc_weight" not in biped.obs.keys()
    # biped: P_x 0.75 m x P_y 0.5 m at 0.05 m -> 16 x 11 scan points after 3+3+3+3+10+10+10
    assert biped.layouts["policy"].size("height_scan") == 16 * 11
    assert biped.obs["policy"].shape == (3, 42 + 176)
    assert student.obs["critic"].shape[1] == 3 + 21 * 11
    assert student.get_observations() is student.obs
    assert student.max_episode_length == 1000


def test_the_teacher_group_reads_the_command_in_the_teachers_frame(envs):
    """World-frame student, base-frame teacher: the student's policy group has commands_b, its teacher group
    the base-frame commands term; by default the teacher group follows the student's frame."""
    student = envs["wheeled-stairs"]
    assert student.layouts["teacher"].size("commands_b") == 3 and student.layouts["teacher"].size("commands") == 0
    mixed = make(num_envs=1, teacher_command_frame="base")
    assert mixed.layouts["policy"].size("commands_b") == 3
    assert mixed.layouts["teacher"].size("commands") == 3 and mixed.layouts["teacher"].size("commands_b") == 0
    assert mixed.obs["teacher"].shape[1] == student.obs["teacher"].shape[1]  # same size, other frame


def test_teacher_task_wheels_do_not_rotate(envs):
    env = envs["wheeled-stairs-teacher"]
    wheels = [env.robot.coord_offset + env.robot.dof_joints.index(w) for w in ("left_wheel", "right_wheel")]
    q = world_view(env, env.scene.state_0.joint_q)
    start = q[:, wheels].clone()
    for _ in range(25):
        env.step(torch.zeros(env.num_envs, env.num_actions))
    still = env.episode_length_buf > 0
    assert (q[still][:, wheels] - start[still]).abs().max() < 0.1


def test_the_student_commands_wheel_speed(envs):
    env = envs["wheeled-stairs"]
    actions = torch.zeros(env.num_envs, env.num_actions)
    actions[:, 6:] = 0.5
    env.step(actions)
    qd_target = world_view(env, env.scene.control.joint_target_qd)
    wheel_dofs = [env.robot.dof_offset + env.robot.dof_joints.index(w) for w in ("left_wheel", "right_wheel")]
    assert torch.allclose(qd_target[:, wheel_dofs], torch.full((3, 2), 0.5 * env.cfg.wheel_action_scale))


def _teleport(env, world, x, z_over_terrain=None, vx=0.0):
    q = world_view(env, env.scene.state_0.joint_q)
    qd = world_view(env, env.scene.state_0.joint_qd)
    lane = int(env.lane.numpy()[world])  # the world's table row (its level, with one riser count)
    height = env.terrain.height_at(lane, x)
    q[world, 0] = x
    q[world, 2] = height + (z_over_terrain or env.robot.standing_base_height + 0.01)
    qd[world, :] = 0.0
    qd[world, 0] = vx


@pytest.mark.parametrize("offset", [None, 0.0])
def test_height_scan_sees_a_5cm_riser_ahead(offset):
    """The default offset (the standing base height): flat ground reads about 0 and a 5 cm riser 0.4 m ahead
    lowers the rays past it by 5 x 0.05; offset 0 (every run before the offset) reads the flat and that riser
    alike, at the clip (5.0): the biped's base stands 1.13 m over the ground, past the clip's 1 m."""
    obs = dataclasses.replace(biped_stairs().obs, height_scan_offset=offset)
    env = make("biped-stairs", num_envs=1, obs=obs)
    assert env.scan_offset == (env.robot.standing_base_height if offset is None else 0.0)
    assert env.robot.standing_base_height == pytest.approx(1.127, abs=0.001)
    env.reset(levels=[0])
    riser = float(env.terrain.levels[0].first_riser_x)
    assert env.terrain.levels[0].riser_height == pytest.approx(0.05)
    _teleport(env, 0, riser - 0.4)
    env.step(torch.zeros(1, env.num_actions))
    scan = env.obs["policy"][0, env.layouts["policy"].slice("height_scan")].numpy()
    ahead = env.policy_pattern.numpy()[:, 0]
    near, far = scan[ahead < 0.35], scan[ahead > 0.45]
    if offset is None:
        assert np.abs(near).max() < 0.3  # the base within 6 cm of its standing height
        assert far.mean() - near.mean() == pytest.approx(-5.0 * 0.05, abs=0.02)
    else:
        np.testing.assert_array_equal(scan, 5.0)


@pytest.mark.parametrize("frame", ["world", "base"])
def test_command_frame_reaches_the_reward_and_the_policy(frame, npref):
    """A robot yawed +90 deg and driving along world +y: with world-frame commands the policy sees the +x
    command rotated into its heading frame (to its right) and the tracking reward compares world velocity;
    with base-frame commands both are as given."""
    env = make(num_envs=2, commands=CommandCfg(frame=frame))
    q = world_view(env, env.scene.state_0.joint_q)
    qd = world_view(env, env.scene.state_0.joint_qd)
    q[:, 3:7] = torch.tensor([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    qd[:, :] = 0.0
    qd[:, 1] = 0.5
    env.step(torch.zeros(2, env.num_actions))
    pose, vel = env.base_pose.numpy(), env.base_vel.numpy()
    x, y, z, w = pose[:, 3:].T.astype(np.float64)
    heading = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    assert np.all(np.abs(heading - np.pi / 2) < 0.2)
    cmd = env.commands.numpy().astype(np.float64)
    name = "commands_b" if frame == "world" else "commands"
    seen = env.obs["policy"][:, env.layouts["policy"].slice(name)].numpy()
    c, s = np.cos(heading), np.sin(heading)
    want = (np.stack([cmd[:, 0] * c + cmd[:, 1] * s, cmd[:, 1] * c - cmd[:, 0] * s], 1) if frame == "world"
            else cmd[:, :2])  # fmt: skip
    np.testing.assert_allclose(seen[:, :2], want, atol=1e-5)
    lin = vel[:, :3].astype(np.float64)
    if frame == "base":  # R^T v with the base's full rotation
        lin = npref.rotate_inv(pose[:, 3:], lin)
    track = np.exp(-((cmd[:, :2] - lin[:, :2]) ** 2).sum(1) / env.cfg.rewards.sigma)
    column = env.reward_terms.index("track_lin_vel_xy_exp")
    np.testing.assert_allclose(env.reward_values.numpy()[:, column], track, rtol=1e-4, atol=1e-6)


def _heading(env) -> np.ndarray:
    x, y, z, w = env.base_pose.numpy()[:, 3:].T.astype(np.float64)
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


@pytest.mark.parametrize("frame", ["world", "base"])
def test_heading_hold_turns_the_yaw_rate_command_back_to_the_stairs(frame, npref):
    """commands.heading_stiffness 2 1/s, limit 0.5 rad/s: at reset the command comes from the spawn yaw
    (spawn_yaw_noise 0.3 rad); after a step with the bases yawed +0.1 and -0.6 rad it is -0.2 and +0.5
    (clipped), it is what the policy sees, and the yaw tracking reward of the next step compares it."""
    commands = CommandCfg(frame=frame, heading_stiffness=2.0, heading_max_yaw_rate=0.5)
    env = make(num_envs=2, commands=commands, spawn_yaw_noise=0.3)
    env.reset(seed=3)
    spawn = _heading(env)
    assert np.abs(spawn).max() > 0.05
    np.testing.assert_allclose(env.commands.numpy()[:, 2], np.clip(-2.0 * spawn, -0.5, 0.5), atol=1e-5)
    q = world_view(env, env.scene.state_0.joint_q)
    for world, yaw in enumerate((0.1, -0.6)):
        q[world, 3:7] = torch.tensor([0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)])
    env.step(torch.zeros(2, env.num_actions))
    heading = _heading(env)
    np.testing.assert_allclose(heading, [0.1, -0.6], atol=0.05)  # one 20 ms step barely turns them
    want = np.clip(-2.0 * heading, -0.5, 0.5)
    np.testing.assert_allclose(env.commands.numpy()[:, 2], want, atol=1e-5)
    np.testing.assert_allclose(env.commands.numpy()[:, 2], [-0.2, 0.5], atol=0.1)
    name = "commands_b" if frame == "world" else "commands"  # the yaw rate reads the same in either
    seen = env.obs["policy"][:, env.layouts["policy"].slice(name)].numpy()
    scale = next(term.scale for term in env.layouts["policy"].terms if term.name == name)
    np.testing.assert_allclose(seen[:, 2], want * scale, atol=1e-5)
    env.step(torch.zeros(2, env.num_actions))
    yaw_rate = npref.rotate_inv(env.base_pose.numpy()[:, 3:], env.base_vel.numpy()[:, 3:])[:, 2]
    column = env.reward_terms.index("track_ang_vel_z_exp")
    track = np.exp(-((want - yaw_rate) ** 2) / env.cfg.rewards.sigma)
    np.testing.assert_allclose(env.reward_values.numpy()[:, column], track, rtol=1e-3, atol=1e-5)


def test_lane_keeping_steers_a_base_that_drifted_sideways_back_to_the_centreline():
    """commands.lane_lookahead 2 m with the heading hold k = 1 1/s: bases moved 0.5 m left and right of the
    stairs' centreline (y = 0 of each world's frame), facing +x, are told to turn back toward it, -+atan(0.25)
    rad/s; the env's lane is the world frame's y, not a global one."""
    commands = CommandCfg(frame="base", heading_stiffness=1.0, lane_lookahead=2.0)
    env = make(num_envs=2, commands=commands, spawn_yaw_noise=0.0, spawn_xy_noise=0.0)
    env.reset(seed=3)
    np.testing.assert_allclose(env.commands.numpy()[:, 2], 0.0, atol=1e-4)  # on the centreline, facing +x
    q = world_view(env, env.scene.state_0.joint_q)
    q[0, 1], q[1, 1] = 0.5, -0.5
    env.step(torch.zeros(2, env.num_actions))
    y, heading = env.base_pose.numpy()[:, 1], _heading(env)
    np.testing.assert_allclose(y, [0.5, -0.5], atol=0.02)
    np.testing.assert_allclose(env.commands.numpy()[:, 2], -np.arctan2(y, 2.0) - heading, atol=1e-5)
    np.testing.assert_allclose(env.commands.numpy()[:, 2], [-0.245, 0.245], atol=0.03)


def test_terrain_curriculum_moves_levels_up_and_down():
    env = make(num_envs=2, terrain=TerrainCfg(init_level_max=3), episode_length_s=0.2)
    env.reset(levels=[3, 3])
    assert env.level.numpy().tolist() == [3, 3] and env.episode_length_buf.tolist() == [0, 0]
    # world 0 stands on the top landing (past the last riser); world 1 stays at the start
    landing_x = float(env.last_riser_x.numpy()[0]) + 0.6
    _teleport(env, 0, landing_x)
    for _ in range(env.max_episode_length):
        env.step(torch.zeros(2, env.num_actions))
    levels = env.level.numpy()
    assert levels[0] == 4, "climbed -> one level up"
    assert levels[1] == 2, "covered less than half the commanded distance -> one level down"
    assert float(env.last_riser_x.numpy()[0]) < landing_x - 0.6  # level 4's treads are shorter


def test_mixed_riser_counts_give_each_world_its_own_staircase():
    """num_steps_choices (1, 3): each world's boxes, last riser and landing follow the count its reset drew.
    Placed on the middle of the second tread of a three-riser layout, a one-riser world stands on its landing
    (h below, climbed) and a three-riser world on its second step (2 h below, not climbed); a new reset draws
    the counts again."""
    terrain = TerrainCfg(riser_heights=(0.05, 0.10), num_steps_choices=(1, 3), init_level_max=1, curriculum=False)
    env = make(num_envs=24, terrain=terrain)
    env.reset()
    t, lane, level = env.terrain, env.lane.numpy().copy(), env.level.numpy().copy()  # (CPU numpy() is a view)
    np.testing.assert_array_equal(lane % 2, level)
    counts = t.lane_num_steps[lane]
    assert set(counts) == {1, 3}  # 24 draws: both counts (a miss has probability 2^-23)
    transform, scale = env.scene.model.shape_transform.numpy(), env.scene.model.shape_scale.numpy()
    box_shape = env.box_shape.numpy()
    for w in range(env.num_envs):
        boxes = t.lane_boxes(int(lane[w]))
        np.testing.assert_allclose(transform[box_shape[w], :3], [c for c, _ in boxes], atol=1e-6)
        np.testing.assert_allclose(scale[box_shape[w]], [h for _, h in boxes], atol=1e-6)
    layouts = [t.levels[i] for i in lane]
    np.testing.assert_allclose(env.last_riser_x.numpy(), [p.last_riser_x for p in layouts], atol=1e-6)
    for w, p in enumerate(layouts):
        _teleport(env, w, p.first_riser_x + 1.5 * p.tread_depth)
    for _ in range(10):
        env.step(torch.zeros(env.num_envs, env.num_actions))
    rise = env.base_pose.numpy()[:, 2] - env.robot.standing_base_height
    top = np.array([min(p.num_steps, 2) * p.riser_height for p in layouts])
    np.testing.assert_allclose(rise, top, atol=0.03)  # the parked steps of a one-riser world hold nothing up
    np.testing.assert_array_equal(env.climbed.numpy(), counts == 1)
    env.reset(seed=env.cfg.seed + 100)
    assert (env.lane.numpy() != lane).any() and (env.lane.numpy() % 2 == level).all()


def test_riser_counts_per_world_stay_with_their_worlds():
    """num_steps_per_world: world w keeps count (1, 3)[w mod 2] at every reset, its boxes that count's layout;
    the level still picks the height."""
    terrain = TerrainCfg(
        riser_heights=(0.05, 0.10), num_steps_choices=(1, 3), num_steps_per_world=True, init_level_max=1,
        curriculum=False,
    )  # fmt: skip
    env = make(num_envs=6, terrain=terrain)
    t = env.terrain
    for seed in (env.cfg.seed, env.cfg.seed + 100):
        env.reset(seed=seed)
        lane, level = env.lane.numpy().copy(), env.level.numpy().copy()
        np.testing.assert_array_equal(lane % 2, level)
        np.testing.assert_array_equal(t.lane_num_steps[lane], np.where(np.arange(6) % 2 == 0, 1, 3))
        transform, box_shape = env.scene.model.shape_transform.numpy(), env.box_shape.numpy()
        for w in range(env.num_envs):
            np.testing.assert_allclose(
                transform[box_shape[w], :3], [c for c, _ in t.lane_boxes(int(lane[w]))], atol=1e-6
            )


@pytest.mark.parametrize("wall_height", [0.0, 0.5])
def test_side_walls_stop_a_robot_leaving_the_stairs_lane(wall_height):
    # a robot shoved sideways towards the stairs' side: with walls it stays in the lane, without it leaves
    env = make(num_envs=1, terrain=TerrainCfg(riser_heights=(0.10,), wall_height=wall_height, curriculum=False))
    env.reset()
    half_width = env.cfg.terrain.width / 2
    q, qd = world_view(env, env.scene.state_0.joint_q), world_view(env, env.scene.state_0.joint_qd)
    q[0, 0], q[0, 1] = 0.5, half_width - 0.35
    qd[0, :] = 0.0
    qd[0, 1] = 3.0  # m/s towards +y
    y = []
    for _ in range(round(0.5 / env.dt)):
        env.step(torch.zeros(1, env.num_actions))
        if env.episode_length_buf[0] == 0:
            break  # terminated (fell over): the last pose is the one before the reset
        y.append(float(q[0, 1]))
    if wall_height:
        assert max(y) < half_width, "the wall holds the base inside the lane"
    else:
        assert max(y) > half_width + env.cfg.terrain.width / 4, "open sides: the shove carries it off the stairs' side"


def test_command_range_widens_when_tracking_is_good():
    commands = CommandCfg(lin_vel_x_range=(0.0, 0.0), curriculum=True, lin_vel_x_limit=(-1.0, 1.0))
    env = make(num_envs=2, commands=commands, episode_length_s=0.2)
    # standing still with a zero command tracks perfectly; one full episode (time-out) later the range widens
    for _ in range(env.max_episode_length):
        env.step(torch.zeros(2, env.num_actions))
    np.testing.assert_allclose(env.command_range.numpy(), [-0.5, 0.5])


def test_a_resumed_env_goes_on_with_the_saved_curricula():
    commands = CommandCfg(lin_vel_x_range=(-0.5, 0.5), curriculum=True, lin_vel_x_limit=(-1.0, 1.5))
    both_on = {"commands": commands, "terrain": TerrainCfg(init_level_max=0)}
    saved = make(num_envs=4, **both_on)
    saved.reset(levels=[1, 2, 3, 4])
    saved.command_range.assign(np.array([-1.0, 1.5], dtype=np.float32))
    for _ in range(3):
        saved.step(torch.zeros(4, saved.num_actions))
    state = saved.curriculum_state()
    assert state["terrain_levels"] == [1, 2, 3, 4] and state["command_range"] == [-1.0, 1.5]
    assert state["random_draws"] == int(saved.seed.numpy()[0]) - saved.cfg.seed > 0

    fresh = make(num_envs=4, **both_on)
    assert fresh.level.numpy().tolist() == [0, 0, 0, 0]
    note = fresh.restore_curricula(state)
    assert fresh.level.numpy().tolist() == [1, 2, 3, 4]
    np.testing.assert_array_equal(fresh.last_riser_x.numpy(), saved.last_riser_x.numpy())  # their stairs, rebuilt
    np.testing.assert_allclose(fresh.command_range.numpy(), [-1.0, 1.5])
    # the restoring reset drew with the saved stream's next seed, and advanced it as the saved env's next would
    assert int(fresh.seed.numpy()[0]) == int(saved.seed.numpy()[0]) + 1
    assert fresh.episode_length_buf.tolist() == [0, 0, 0, 0]
    assert note.startswith("terrain level mean 2.50 (top 9), command range [-1.00, 1.50] m/s, random stream")

    top = fresh.num_levels - 1
    fresh.restore_curricula({**state, "terrain_levels": [99, 99, 0, 0], "command_range": [-3.0, 3.0]})
    assert fresh.level.numpy().tolist() == [top, top, 0, 0], "past this terrain's top: clamped to it"
    np.testing.assert_allclose(fresh.command_range.numpy(), [-1.0, 1.5])  # inside the curriculum's limit
    fresh.restore_curricula({**state, "command_range": [-0.2, 0.2]})
    np.testing.assert_allclose(fresh.command_range.numpy(), [-0.5, 0.5])  # never narrower than the initial range

    fewer = make(num_envs=2, **both_on)
    note = fewer.restore_curricula(state)
    assert set(fewer.level.numpy().tolist()) <= {1, 2, 3, 4} and "drawn from the saved run's 4 worlds" in note
    # riser counts kept per world (1, 3: even worlds one riser, odd three): each world draws from the saved levels
    # of its own count (saved even worlds 1, 2; odd 4, 5)
    per_world = TerrainCfg(init_level_max=0, num_steps_choices=(1, 3), num_steps_per_world=True)
    more = make(num_envs=6, commands=commands, terrain=per_world)
    note = more.restore_curricula({**state, "terrain_levels": [1, 4, 2, 5]})
    level = more.level.numpy()
    assert set(level[0::2].tolist()) <= {1, 2} and set(level[1::2].tolist()) <= {4, 5}, level
    assert "drawn from the saved run's 4 worlds per riser count" in note

    off = make(num_envs=4, terrain=TerrainCfg(init_level_max=0, curriculum=False))
    note = off.restore_curricula(state)
    assert off.level.numpy().tolist() == [0, 0, 0, 0], "a curriculum this config turns off is not restored"
    np.testing.assert_allclose(off.command_range.numpy(), off.cfg.commands.lin_vel_x_range)
    assert note.startswith("random stream")


def test_time_outs_are_flagged_apart_from_terminations():
    env = make(num_envs=2, episode_length_s=0.1)
    for step in range(env.max_episode_length):
        obs, rewards, dones, extras = env.step(torch.zeros(2, env.num_actions))
        if step < env.max_episode_length - 1:
            assert not dones.any()
    assert dones.tolist() == [1, 1]
    assert extras["time_outs"].tolist() == [1.0, 1.0]
    assert env.terminated.numpy().tolist() == [0.0, 0.0]
    assert env.episode_length_buf.tolist() == [0, 0]  # reset on the spot


def test_nan_world_is_reset_and_counted(envs):
    env = envs["wheeled-stairs"]
    before = int(env.nan_resets.numpy()[0])
    qd = world_view(env, env.scene.state_0.joint_qd)
    qd[1, 3] = float("nan")
    obs, rewards, dones, extras = env.step(torch.zeros(env.num_envs, env.num_actions))
    assert int(env.nan_resets.numpy()[0]) == before + 1
    assert extras["log"]["/health/nan_resets"] == before + 1
    assert dones[1] == 1 and extras["time_outs"][1] == 0
    assert torch.isfinite(rewards).all()
    for value in obs.values():
        assert torch.isfinite(value).all()
    assert torch.isfinite(world_view(env, env.scene.state_0.joint_qd)).all()
    # the NaN world's solver warm start is cleared with its state, so it cannot poison the next step
    warm = env.scene.solver.mjw_data.qacc_warmstart.numpy()
    assert not warm[1].any() and np.isfinite(warm).all() and warm[[0, 2]].any()


def test_a_reset_leaves_nothing_of_the_episode_before(envs):
    """After env.reset(seed) an obs-dependent deterministic policy replays the same observations bit for bit,
    whatever ran before: the observed last action starts at 0 (not the ended episode's last action) and the
    solver's warm start is cleared. Before, evaluating one policy after another gave the second one other
    episodes than evaluating it alone."""
    env = envs["wheeled-stairs"]
    weights = torch.randn(env.layouts["policy"].obs_dim, env.num_actions, generator=torch.Generator().manual_seed(0))

    def replay():
        obs, seen = env.reset(seed=5), []
        assert not obs["policy"][:, env.layouts["policy"].slice("last_actions")].any()
        for _ in range(40):
            seen.append(obs["policy"].clone())
            obs, *_ = env.step(torch.tanh(obs["policy"] @ weights))
        return torch.stack(seen)

    first = replay()
    gen = torch.Generator().manual_seed(1)
    for _ in range(25):  # another "policy" in between
        env.step(2.0 * torch.randn(env.num_envs, env.num_actions, generator=gen))
    assert env.scene.solver.mjw_data.qacc_warmstart.numpy().any()
    assert torch.equal(replay(), first)
    env.reset()
    assert not env.scene.solver.mjw_data.qacc_warmstart.numpy().any()


def test_diverged_world_is_reset_counted_and_earns_nothing(envs):
    """A finite blow-up: world 0's joint at 1e5 rad/s (past terminations.max_joint_speed, 500) is reset like a
    NaN world, counted apart, and its step's reward is the termination penalty alone (its joint-acceleration
    term, (1e5 rad/s / 0.02 s)^2 x the weight, would dwarf any other); the episode logged for it keeps the
    reward-term sums of its sound steps only."""
    env = envs["wheeled-stairs"]
    nan_before, before = int(env.nan_resets.numpy()[0]), int(env.diverged_resets.numpy()[0])
    sums_before = env.episode_sums.numpy()[0].copy()
    qd = world_view(env, env.scene.state_0.joint_qd)
    qd[0, 2] = 1e5
    obs, rewards, dones, extras = env.step(torch.zeros(env.num_envs, env.num_actions))
    assert int(env.diverged_resets.numpy()[0]) == before + 1 and int(env.nan_resets.numpy()[0]) == nan_before
    assert extras["log"]["/health/diverged_resets"] == before + 1
    assert dones[0] == 1 and extras["time_outs"][0] == 0
    assert rewards[0] == pytest.approx(env.cfg.rewards.termination_penalty)
    np.testing.assert_array_equal(env.last_sums.numpy()[0], sums_before)  # the diverged step left out
    assert env.completed.numpy()[0] == 1
    assert world_view(env, env.scene.state_0.joint_qd)[0].abs().max() < 1.0  # reset: at rest again


def test_riser_impact_raises_gate_up_and_bc_weight():
    env = make(num_envs=2, terrain=TerrainCfg(riser_heights=(0.15,)))
    wheel_radius = 0.09
    riser_x = env.cfg.terrain.approach_length
    _teleport(env, 0, riser_x - wheel_radius - 0.08, vx=0.8)
    actions = torch.zeros(2, env.num_actions)
    actions[:, 6:] = 0.8 / wheel_radius / env.cfg.wheel_action_scale
    gate_up, weight = [], []
    for _ in range(15):
        obs, *_ = env.step(actions)
        weight.append(obs["bc_weight"][:, 0].clone())
        gate_up.append(obs["bc_weight"][:, 1].clone())
    gate_up, weight = torch.stack(gate_up), torch.stack(weight)
    assert gate_up[:, 0].max() > 0.0, "riser impact: horizontal wheel force above tau_low_up"
    assert weight[:, 0].max() > 1.0
    assert gate_up[:5, 1].max() == 0.0  # world 1 is still on the flat approach


def test_standing_on_the_flat_gate_down_follows_its_ramp():
    """A robot standing still on the flat carries about 0.5 m g on each wheel: under the preset's gate_down ramp
    (0.6 -> 1.5 m g) that is below the ramp, so gate_down = 0 and w = 1; under a ramp of 0.1 -> 0.4 m g it is above,
    so gate_down = 1 and w takes eq. 6's floor of 0.2 (the contact-guided seed's lower BC weight off the stairs)."""
    from newton_stairs.config import GateCfg

    weights = {}
    for name, tau_down in (("preset", GateCfg().tau_down), ("low", (0.1, 0.4))):
        env = make(num_envs=2, gates=GateCfg(tau_down=tau_down))
        obs = None
        for _ in range(25):  # 0.5 s: the drop from the spawn height has settled
            obs, *_ = env.step(torch.zeros(2, env.num_actions))
        weights[name] = obs["bc_weight"].clone()
        assert env.cfg.gates.tau_up == GateCfg().tau_up
    preset, low = weights["preset"], weights["low"]
    torch.testing.assert_close(preset[:, 2], torch.zeros(2))  # gate_down
    torch.testing.assert_close(preset[:, 0], torch.ones(2))  # w
    torch.testing.assert_close(low[:, 2], torch.ones(2))
    torch.testing.assert_close(low[:, 0], torch.full((2,), 0.2))


def test_rsl_rl_runner_trains_2_iterations_of_stock_ppo(tmp_path):
    from rsl_rl.runners import OnPolicyRunner

    env = make(num_envs=4)
    train_cfg = {
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 1, "num_mini_batches": 2},
        "actor": {
            "class_name": "MLPModel",
            "hidden_dims": [32, 32],
            "activation": "elu",
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 1.0},
        },
        "critic": {"class_name": "MLPModel", "hidden_dims": [32, 32], "activation": "elu"},
        "obs_groups": {"actor": ["policy"], "critic": ["policy", "critic", "contact"]},
        "num_steps_per_env": 8,
        "save_interval": 1,
        "logger": "tensorboard",
    }
    runner = OnPolicyRunner(env, train_cfg, log_dir=str(tmp_path), device="cpu")
    runner.learn(num_learning_iterations=2)
    assert runner.current_learning_iteration == 1
    assert any(tmp_path.glob("model_*.pt"))


def test_observations_acted_on_survive_the_next_step(envs):
    """rsl-rl stores the observations it acted on only after the next env.step, so that step must not
    overwrite them (the env alternates two buffer sets)."""
    env = envs["wheeled-stairs"]
    obs_t = env.get_observations()
    snapshot = obs_t.clone()
    obs_next, *_ = env.step(torch.randn(env.num_envs, env.num_actions))
    assert obs_next is not obs_t
    for name in snapshot.keys():
        assert torch.equal(obs_t[name], snapshot[name]), name
    assert not torch.equal(obs_next["policy"], snapshot["policy"])
    assert env.get_observations() is obs_next


def test_unknown_reward_term_is_a_config_error_before_the_scene_is_built():
    from newton_stairs.config import ConfigError, RewardCfg

    cfg = dataclasses.replace(wheeled_stairs(), rewards=RewardCfg(weights=(("feet_air_time", -1.0),)))
    with pytest.raises(ConfigError, match="unknown term"):
        StairsEnv(cfg, "cpu")


def test_domain_randomization_draws_per_world_values_and_pushes():
    from newton_stairs.config import DomainRandCfg

    dr = DomainRandCfg(
        friction_range=(0.4, 1.2),
        added_base_mass=(1.0, 2.0),
        motor_gain_scale=(0.8, 1.2),
        push_interval_s=0.04,
        push_velocity=0.5,
    )
    env = make(num_envs=4, domain_rand=dr)
    base = make(num_envs=4)
    model, ref = env.scene.model, base.scene.model
    friction = env.friction.numpy()
    assert np.all((friction >= 0.4) & (friction <= 1.2)) and np.unique(friction).size == 4
    mu, world = model.shape_material_mu.numpy(), model.shape_world.numpy()
    np.testing.assert_allclose(mu, friction[world], rtol=1e-6)  # every shape of a world gets its friction
    bodies = model.body_count // 4
    added = model.body_mass.numpy()[::bodies] - ref.body_mass.numpy()[::bodies]
    assert np.all((added >= 1.0) & (added <= 2.0))
    scale = model.joint_target_ke.numpy().reshape(4, -1)[:, 6] / ref.joint_target_ke.numpy().reshape(4, -1)[:, 6]
    assert np.all((scale >= 0.8) & (scale <= 1.2)) and np.unique(scale.round(6)).size == 4
    # pushes every 2 control steps: the base's lateral velocity departs from the unpushed env's
    vy, vy_ref = [], []
    for _ in range(4):
        env.step(torch.zeros(4, env.num_actions))
        base.step(torch.zeros(4, base.num_actions))
        vy.append(world_view(env, env.scene.state_0.joint_qd)[:, 1].clone())
        vy_ref.append(world_view(base, base.scene.state_0.joint_qd)[:, 1].clone())
    assert (torch.stack(vy) - torch.stack(vy_ref)).abs().max() > 0.05
