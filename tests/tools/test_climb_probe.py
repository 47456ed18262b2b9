"""tools/climb_probe.py: the base and feet of each world at the step its ``climbed`` flag latches."""

import dataclasses
import json
import math

import pytest

from newton_stairs.config import REPO_ROOT, ConfigError

SHIPPED = REPO_ROOT / "policies" / "wheeled-ppo" / "policy.pt"
BIPED = REPO_ROOT / "policies" / "biped-px0.75" / "policy.pt"


@pytest.mark.slow
def test_probe_runs_a_shipped_policy_and_writes_the_latches(load_tool, tmp_path, capsys):
    tool = load_tool("climb_probe")
    out = tmp_path / "probe.json"
    tool.main(tool.Args(checkpoint=SHIPPED, riser_height=0.05, worlds=2, max_steps=3, json=out))
    report = json.loads(out.read_text())
    assert report["worlds"] == 2 and report["control_steps"] == 3 and report["riser_height"] == 0.05
    assert report["top_height"] == pytest.approx(5 * 0.05) and report["stair_half_width"] == pytest.approx(0.75)
    assert report["wall_height"] == pytest.approx(0.5)  # the task's side walls
    assert report["heading_stiffness"] == 0.5  # the run's: trained with the heading hold k = 0.5
    # three steps from the spawn, 1.5 m before the first riser: nobody is on the landing yet
    assert report["latched"] == []
    # how far each base got in those three steps: near the spawn (x = 0), nobody ended early
    assert len(report["furthest_base_x"]) == 2 and all(abs(x) < 0.2 for x in report["furthest_base_x"])
    assert report["ended_early"] == [False, False] and report["first_riser_x"] == pytest.approx(1.5)
    # heading change summed over the two step-to-step differences: small, never negative
    assert len(report["heading_turned"]) == 2 and all(0 <= t < 0.3 for t in report["heading_turned"])
    # every (world, step) sample before the first riser, none at it; the wheeled env's gates, no teacher
    flat, riser = report["zones"]["flat"], report["zones"]["at_first_riser"]
    assert flat["samples"] == 2 * 3 and riser["samples"] == 0 and "actions_mean" not in riser
    assert len(flat["actions_mean"]) == 8 and len(flat["gates_mean"]) == 3 and "teacher_legs_mean" not in flat
    assert report["teacher"] is None
    printed = capsys.readouterr().out
    assert "climbed latched in 0 of 2 worlds" in printed and "0 of 2 episodes ended early" in printed
    assert "heading turned over the episode [rad]" in printed
    assert "flat (base x more than 0.8 m before the first riser): 6 samples; actions mean [" in printed
    assert "at_first_riser (base x -0.25 to +0.05 m from the first riser): 0 samples" in printed
    assert flat["base_x_from_first_riser"] == [None, -0.8]  # strict JSON: no -Infinity


def _constant_actor(checkpoint, bias):
    """Makes a run checkpoint's actor output ``bias`` for every observation (last layer's weights zero)."""
    import torch

    saved = torch.load(checkpoint, weights_only=False)
    actor = saved["actor_state_dict"]
    last = max(int(key.split(".")[1]) for key in actor if key.startswith("mlp.") and key.endswith(".weight"))
    actor[f"mlp.{last}.weight"].zero_()
    actor[f"mlp.{last}.bias"].copy_(torch.tensor(bias))
    torch.save(saved, checkpoint)


STUDENT = [0.1, -0.2, 0.3, 0.0, 0.05, -0.1, 0.4, 0.2]
TEACHER = [0.0, 0.1, 0.1, -0.1, 0.05, 0.2]


@pytest.fixture(scope="module")
def constant_runs(tmp_path_factory):
    """A one-iteration PPO student and teacher run whose actors output STUDENT and TEACHER for every obs."""
    from newton_stairs.config import AlgoCfg
    from newton_stairs.runner import TrainCfg, latest_checkpoint, train

    root = tmp_path_factory.mktemp("constant_runs")
    algo = AlgoCfg(hidden_dims=(16,), num_steps_per_env=4, num_mini_batches=1, num_learning_epochs=1)
    runs = {}
    for name, bias in (("ppo", STUDENT), ("teacher", TEACHER)):
        cfg = TrainCfg(algo=name, num_envs=2, max_iterations=1, device="cpu", run_dir=root / name, algo_cfg=algo)
        train(cfg, progress=lambda _: None)
        runs[name] = latest_checkpoint(root / name)
        _constant_actor(runs[name], bias)
    return runs


@pytest.mark.slow
def test_zones_report_the_teachers_leg_actions_and_bc_loss(constant_runs, load_tool, tmp_path, capsys):
    """A constant student and a constant teacher: the flat zone's action means are their outputs and L_bc the
    squared distance of the leg actions; in three steps from the spawn nobody is at the first riser."""
    import numpy as np

    runs, student, teacher = constant_runs, STUDENT, TEACHER
    tool = load_tool("climb_probe")
    out = tmp_path / "probe.json"
    tool.main(
        tool.Args(checkpoint=runs["ppo"], teacher=runs["teacher"], riser_height=0.05, worlds=2, max_steps=3, json=out)
    )
    report = json.loads(out.read_text())
    assert report["teacher"] == str(runs["teacher"]) and report["teacher_command_frame"] == "world"  # its run's
    flat, riser = report["zones"]["flat"], report["zones"]["at_first_riser"]
    assert flat["samples"] == 2 * 3 and riser["samples"] == 0
    np.testing.assert_allclose(flat["actions_mean"], student, atol=1e-6)
    np.testing.assert_allclose(flat["actions_std"], 0.0, atol=1e-3)
    np.testing.assert_allclose(flat["teacher_legs_mean"], teacher, atol=1e-6)
    expected = sum((s - t) ** 2 for s, t in zip(student[:6], teacher, strict=True))
    assert flat["l_bc_mean"] == pytest.approx(expected, rel=1e-5)
    w, up, down = flat["gates_mean"]
    assert 0 <= up <= 1 and 0 <= down <= 1 and 0.2 <= w <= 2
    assert f"L_bc {expected:.3f}" in capsys.readouterr().out


@pytest.mark.slow
def test_legs_from_the_teacher_and_a_constant_wheel_action_replace_the_students(constant_runs, load_tool, tmp_path):
    """--legs-from-teacher acts with the teacher's leg actions (L_bc 0) and --wheel-action sets both wheels', but
    with --wheel-action-within only near the riser (three steps from the spawn: nowhere)."""
    import numpy as np

    tool = load_tool("climb_probe")
    out = tmp_path / "probe.json"
    args = tool.Args(checkpoint=constant_runs["ppo"], teacher=constant_runs["teacher"], legs_from_teacher=True,
                     wheel_action=-0.3, riser_height=0.05, worlds=2, max_steps=3, json=out)  # fmt: skip
    tool.main(args)
    report = json.loads(out.read_text())
    flat = report["zones"]["flat"]
    np.testing.assert_allclose(flat["actions_mean"], TEACHER + [-0.3, -0.3], atol=1e-6)
    assert flat["l_bc_mean"] == pytest.approx(0.0, abs=1e-10)
    assert report["actions"] == "mean; legs: the teacher's mean; wheels: -0.3"
    tool.main(dataclasses.replace(args, wheel_action_within=0.25))
    report = json.loads(out.read_text())
    np.testing.assert_allclose(report["zones"]["flat"]["actions_mean"], TEACHER + STUDENT[6:], atol=1e-6)
    assert report["actions"].endswith("wheels: -0.3 from 0.25 m before the first riser")


@pytest.mark.slow
def test_falls_record_where_each_early_ended_episode_was(load_tool, tmp_path, capsys):
    """Leg targets at 1.5 rad (action 3.0 x scale 0.5) fold the wheeled robot's legs and tip it over: both
    episodes end in the first few steps, on the flat 3 m before the first riser that --approach-length puts
    there."""
    from newton_stairs.config import AlgoCfg
    from newton_stairs.runner import TrainCfg, latest_checkpoint, train

    algo = AlgoCfg(hidden_dims=(16,), num_steps_per_env=4, num_mini_batches=1, num_learning_epochs=1)
    cfg = TrainCfg(algo="ppo", num_envs=2, max_iterations=1, device="cpu", run_dir=tmp_path / "ppo", algo_cfg=algo)
    train(cfg, progress=lambda _: None)
    checkpoint = latest_checkpoint(tmp_path / "ppo")
    _constant_actor(checkpoint, [3.0] * 6 + [0.0, 0.0])

    tool = load_tool("climb_probe")
    out = tmp_path / "probe.json"
    args = tool.Args(checkpoint=checkpoint, riser_height=0.05, worlds=2, max_steps=50, approach_length=3.0, json=out)
    tool.main(dataclasses.replace(args, top_length=4.0, wall_height=0.0, heading_stiffness=0.5, lane_lookahead=2.0))
    report = json.loads(out.read_text())
    assert report["wall_height"] == 0.0  # the task's 0.5 m walls removed
    assert report["heading_stiffness"] == 0.5  # the run trained without the heading hold
    assert report["lane_lookahead"] == 2.0
    # largest |base y| from the centreline: the spawn is within 0.05 m of it, a tip-over moves it little
    assert len(report["lateral_max_abs"]) == 2 and all(0 <= y < 0.3 for y in report["lateral_max_abs"])
    # largest |heading| from +x per episode: the spawn faces +x, a tip-over turns it little
    assert len(report["heading_max_abs"]) == 2 and all(0 <= h <= math.pi for h in report["heading_max_abs"])
    # the stairs moved: first riser at 3 m, the last 4 treads of 0.5 m on, the 4 m landing after it
    assert report["first_riser_x"] == pytest.approx(3.0) and report["landing_end_x"] == pytest.approx(9.0)
    assert report["ended_early"] == [True, True] and [f["world"] for f in report["falls"]] == [0, 1]
    for fall in report["falls"]:
        assert 1 <= fall["step"] < 50
        assert -3.2 < fall["base_x_from_first_riser"] < -2.8 and abs(fall["base_y"]) < 0.2  # near the spawn
        # the pose of the step before the end, already tipping (the world's next spawn would be upright)
        assert fall["terrain_z_under_base"] == pytest.approx(0.0) and 0.3 < fall["tilt"] <= math.pi
        # a tip-over: base and thigh sensors (the env's forbidden contacts) below the fall rule's 1 N
        assert len(fall["forbidden_contact_force"]) == 3 and all(0 <= f <= 1 for f in fall["forbidden_contact_force"])
    printed = capsys.readouterr().out
    assert "falls: 2, base before the first riser 2, over the stairs and landing 0" in printed
    assert "largest |base y| from the centreline [m] (min, quartiles, max): " in printed
    assert "0 with a base or thigh contact (> 1 N in the ending step)" in printed


def test_fall_summary_counts_where_the_bases_were(load_tool):
    tool = load_tool("climb_probe")
    report = {"first_riser_x": 1.5, "landing_end_x": 5.5, "falls": []}
    assert tool.fall_summary(report) == "falls: none"
    # x from the first riser: before it, on the landing (ends 4.0 m on), exactly at and past its end
    # forces [N] of base, left and right thigh: one thigh on a wall, one brush below the threshold, no sensor
    forces = [[0.0, 95.6, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0], None]
    poses = [(-0.5, 0.4, 0.8), (2.0, -1.0, 1.6), (4.0, 0.6, 0.4), (4.5, 0.0, 1.2)]
    report["falls"] = [
        {"base_x_from_first_riser": x, "base_y": y, "tilt": t, "forbidden_contact_force": f}
        for (x, y, t), f in zip(poses, forces, strict=True)
    ]
    line = tool.fall_summary(report)
    assert line.startswith("falls: 4, base before the first riser 1, over the stairs and landing 1, past the landing's")
    assert "end 2; 1 with a base or thigh contact (> 1 N in the ending step);" in line
    assert "|y| [m] quartiles 0.30, 0.50, 0.70" in line and "tilt [rad] quartiles 0.70, 1.00, 1.30" in line


def test_partly_sampled_adds_noise_only_on_the_chosen_actions(load_tool, tmp_path):
    import torch

    tool = load_tool("climb_probe")
    checkpoint = tmp_path / "model_0.pt"
    torch.save({"actor_state_dict": {"distribution.std_param": torch.tensor([0.5, 2.0, 1.0])}}, checkpoint)
    act = tool._partly_sampled(lambda obs: torch.full((4000, 3), 0.25), checkpoint, (1,), 3)
    torch.manual_seed(0)
    actions = act(None)
    assert torch.equal(actions[:, [0, 2]], torch.full((4000, 2), 0.25))  # the mean, untouched
    assert abs(actions[:, 1].mean().item() - 0.25) < 0.1 and abs(actions[:, 1].std().item() - 2.0) < 0.1
    with pytest.raises(ConfigError, match="action indices must be < 3"):
        tool._partly_sampled(lambda obs: obs, checkpoint, (3,), 3)


def test_action_offset_adds_its_value_to_each_action(load_tool):
    import torch

    tool = load_tool("climb_probe")
    act = tool._offset(lambda obs: torch.full((5, 3), 0.25), (0.0, -1.0, 0.5), 3)
    assert torch.equal(act(None), torch.tensor([[0.25, -0.75, 0.75]]).expand(5, 3))
    with pytest.raises(ConfigError, match="needs 3 values"):
        tool._offset(lambda obs: obs, (0.5, 0.5), 3)


@pytest.mark.parametrize(
    ("flags", "field"),
    [
        (["--checkpoint", "missing.pt"], "--checkpoint"),
        (["--checkpoint", str(SHIPPED), "--riser-height", "0.6"], "--riser-height"),
        (["--checkpoint", str(SHIPPED), "--worlds", "0"], "--worlds"),
        (["--checkpoint", str(SHIPPED), "--approach-length", "0"], "--approach-length"),
        (["--checkpoint", str(SHIPPED), "--approach-length", "1.53"], "--approach-length"),
        (["--checkpoint", str(SHIPPED), "--wall-height", "-0.1"], "--wall-height"),
        (["--checkpoint", str(SHIPPED), "--top-length", "0"], "--top-length"),
        (["--checkpoint", str(SHIPPED), "--heading-stiffness", "-1"], "--heading-stiffness"),
        (["--checkpoint", str(SHIPPED), "--sample-actions"], "--sample-actions"),
        (["--checkpoint", str(SHIPPED), "--sample-only", "6"], "--sample-only"),
        (["--checkpoint", str(SHIPPED), "--action-offset", "0", "nan"], "--action-offset"),
        (["--checkpoint", str(SHIPPED), "--teacher", "missing.pt"], "--teacher"),
        (["--checkpoint", str(SHIPPED), "--teacher-command-frame", "base"], "--teacher-command-frame"),
        (["--checkpoint", str(SHIPPED), "--legs-from-teacher"], "--legs-from-teacher"),
        (["--checkpoint", str(SHIPPED), "--wheel-action", "nan"], "--wheel-action"),
        (["--checkpoint", str(BIPED), "--wheel-action", "0", "--max-steps", "1"], "--wheel-action"),
        (["--checkpoint", str(SHIPPED), "--wheel-action-within", "0.25"], "--wheel-action-within"),
        (["--checkpoint", str(SHIPPED), "--wheel-action", "0", "--wheel-action-within", "-1"], "--wheel-action-within"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(flags, field, tmp_path, run_tool):
    result = run_tool("climb_probe", flags, tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines()[-1].startswith(f"error: {field}:"), result.stderr
