"""Evaluation: Wilson intervals, the success rule (scripted and on the env's latched flags), the step-height
bisection, and one small end-to-end ``newton-stairs eval`` on CPU."""

import dataclasses
import json
import math

import numpy as np
import pytest
import torch

from newton_stairs.cli import main
from newton_stairs.config import REPO_ROOT, ConfigError, TerrainCfg, wheeled_stairs
from newton_stairs.evaluation import (
    EpisodeRecorder,
    EvalCfg,
    EvalResult,
    HeightResult,
    classify_episode,
    format_markdown,
    max_step_height,
    reset_all_worlds,
    wilson_interval,
    world_quotas,
)

# --------------------------------------------------------------------------------------------------
# Wilson interval
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "successes, trials, expected",
    [
        (8, 10, (0.4902, 0.9433)),
        (0, 10, (0.0, 0.2775)),
        (10, 10, (0.7225, 1.0)),
        (50, 100, (0.4038, 0.5962)),
        (1, 1, (0.2065, 1.0)),
    ],
)
def test_wilson_interval_matches_hand_values(successes, trials, expected):
    """z = 1.959964 (95 %), z^2 = 3.841459; bounds = (p + z^2/2n -+ z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).

    8/10: centre (0.8 + 0.192073) / 1.384146 = 0.716740, half 1.416009 * sqrt(0.016 + 0.009604) = 0.226577
    -> (0.4902, 0.9433). 0/10: upper z^2 / (n + z^2) = 3.841459 / 13.841459 = 0.2775. 10/10: lower
    n / (n + z^2) = 0.7225. 50/100: half 1.887456 * sqrt(0.0025 + 0.000096) = 0.096169 -> (0.4038, 0.5962).
    1/1: lower 1 / 4.841459 = 0.2065.
    """
    low, high = wilson_interval(successes, trials)
    assert low == pytest.approx(expected[0], abs=5e-5) and high == pytest.approx(expected[1], abs=5e-5)


@pytest.mark.parametrize(
    "df, expected",
    [(1, 12.7062), (2, 4.3027), (3, 3.1824), (4, 2.7764), (5, 2.5706), (10, 2.2281), (30, 2.0423), (10**6, 1.9600)],
)
def test_student_t_quantile_matches_the_table(df, expected):
    """Two-sided 95 % critical values t_{0.975, df} of any statistics table (df = 10^6: the normal's 1.95996)."""
    from newton_stairs.evaluation import student_t_quantile

    assert student_t_quantile(0.975, df) == pytest.approx(expected, abs=5e-5)
    assert student_t_quantile(0.025, df) == pytest.approx(-expected, abs=5e-5)


def test_student_t_cdf_closed_forms_and_bad_input():
    from newton_stairs.evaluation import student_t_cdf, student_t_quantile

    # df = 1 is the Cauchy distribution: 1/2 + atan(t) / pi; df = 2: 1/2 + t / (2 sqrt(2 + t^2))
    for t in (-3.0, -0.5, 0.0, 0.7, 4.0):
        assert student_t_cdf(t, 1) == pytest.approx(0.5 + math.atan(t) / math.pi, abs=1e-12)
        assert student_t_cdf(t, 2) == pytest.approx(0.5 + t / (2 * math.sqrt(2 + t * t)), abs=1e-12)
    assert student_t_quantile(0.5, 7) == pytest.approx(0.0, abs=1e-9)
    for p, df in ((0.0, 3), (1.0, 3), (0.9, 0), (0.9, 2.5)):
        with pytest.raises(ValueError):
            student_t_quantile(p, df)


def test_seed_interval():
    from newton_stairs.evaluation import seed_interval

    # rates 0.2, 0.4, 0.6: mean 0.4, s = 0.2, t_{0.975, 2} = 4.3027 -> half 4.3027 * 0.2 / sqrt(3) = 0.4968
    low, high = seed_interval([0.2, 0.4, 0.6])
    assert low == 0.0 and high == pytest.approx(0.4 + 0.4968, abs=1e-4)  # clipped at 0
    low, high = seed_interval([0.90, 0.92])  # mean 0.91, s = 0.014142, t_{0.975, 1} = 12.7062 -> half 0.127062
    assert low == pytest.approx(0.782938, abs=1e-5) and high == 1.0
    assert seed_interval([0.5, 0.5, 0.5]) == (0.5, 0.5) and seed_interval([0.3]) is None


def test_wilson_interval_edges_and_bad_input():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    assert wilson_interval(0, 7)[0] == 0.0 and wilson_interval(7, 7)[1] == 1.0
    narrow, wide = wilson_interval(50, 100, 0.90), wilson_interval(50, 100, 0.99)
    assert wide[0] < narrow[0] < 0.5 < narrow[1] < wide[1]
    for args, match in [
        ((11, 10), "successes <= trials"),
        ((-1, 10), "successes <= trials"),
        ((0, -1), "successes <= trials"),
        ((2.5, 10), "successes must be an integer"),
        ((True, 10), "successes must be an integer"),
        ((1, 10, 1.0), "confidence"),
    ]:
        with pytest.raises(ValueError, match=match):
            wilson_interval(*args)


# --------------------------------------------------------------------------------------------------
# which policies are seeds of one method
# --------------------------------------------------------------------------------------------------


def _spec(name, iteration=100, **train):
    from newton_stairs.config import AlgoCfg
    from newton_stairs.evaluation import PolicySpec
    from newton_stairs.runner import TrainCfg

    algo = {k: train.pop(k) for k in list(train) if k in {f.name for f in dataclasses.fields(AlgoCfg)}}
    cfg = TrainCfg(device="cpu", algo_cfg=AlgoCfg(**algo), **train)
    return PolicySpec(name, wheeled_stairs(), method=cfg.algo, train_cfg=cfg, iteration=iteration)


def test_method_labels_group_only_runs_that_differ_in_their_seed():
    from newton_stairs.evaluation import PolicySpec, method_labels

    seeds = [_spec(f"ppo/seed{k}", seed=k, run_dir=f"runs/ppo/seed{k}", save_interval=25 * (k + 1)) for k in range(3)]
    seeds.append(_spec("ppo/exported", iteration=None))  # an export's iteration is unknown: no difference
    seeds.append(_spec("ppo/fast", matmul_precision="high", max_iterations=3000))  # speed and budget
    assert method_labels(seeds) == ["ppo"] * 5
    # a training setting, the checkpoint's iteration, the env: each its own method, the differing keys named
    runs = [_spec("a"), _spec("b", seed=1), _spec("c", entropy_coef=0.001), _spec("d", iteration=600)]
    assert method_labels(runs) == [
        "ppo (iteration=100, algo_cfg.entropy_coef=0.005)",
        "ppo (iteration=100, algo_cfg.entropy_coef=0.005)",
        "ppo (iteration=100, algo_cfg.entropy_coef=0.001)",
        "ppo (iteration=600, algo_cfg.entropy_coef=0.005)",
    ]
    task = wheeled_stairs()
    walls = dataclasses.replace(task, terrain=dataclasses.replace(task.terrain, wall_height=0.0))
    env = [_spec("a"), dataclasses.replace(_spec("b"), task_cfg=walls)]
    assert method_labels(env) == ["ppo (env.terrain.wall_height=0.5)", "ppo (env.terrain.wall_height=0.0)"]
    # more settings than shown: "+N more", and labels that would coincide get "#k"
    three = [_spec("a"), _spec("b", entropy_coef=0.001, gamma=0.98, lam=0.9), _spec("c", entropy_coef=0.001, lam=0.9)]
    assert method_labels(three, shown=1) == [
        "ppo (algo_cfg.entropy_coef=0.005, +2 more)",
        "ppo (algo_cfg.entropy_coef=0.001, +2 more)",
        "ppo (algo_cfg.entropy_coef=0.001, +2 more) #2",
    ]
    # other methods and policies without a run keep their labels
    bc = dataclasses.replace(_spec("t", entropy_coef=0.001), method="teacher")
    plain = PolicySpec("zero.pt", wheeled_stairs())
    assert method_labels([_spec("a"), bc, plain]) == ["ppo", "teacher", "zero.pt"]


# --------------------------------------------------------------------------------------------------
# the success rule on scripted trajectories
# --------------------------------------------------------------------------------------------------

RISER_X = 3.5  # last riser [m]
STEPS = 50


def ramp(x0, x1, steps=STEPS):
    return np.linspace(x0, x1, steps)


def test_climbs_and_stays_up_is_a_success():
    x = ramp(0.0, RISER_X + 1.0)
    outcome = classify_episode(x, np.ones(STEPS, bool), RISER_X)
    first = int(np.argmax(x >= RISER_X))
    assert outcome.success and outcome.climbed and not outcome.fell
    assert outcome.climb_step == first + 1 and outcome.length == STEPS


def test_climbs_then_falls_is_a_failure():
    x = ramp(0.0, RISER_X + 1.0)
    upright = np.ones(STEPS, bool)
    upright[45:] = False  # tips over on the landing
    outcome = classify_episode(x, upright, RISER_X)
    assert outcome.climbed and outcome.fell and not outcome.success
    assert outcome.length == 46  # the fall ends the episode
    # a base/thigh contact after climbing (pose still upright) is a fall too
    contact = classify_episode(x, np.ones(STEPS, bool), RISER_X, terminated_at=48)
    assert contact.climbed and contact.fell and not contact.success


def test_never_reaching_the_top_is_a_failure():
    outcome = classify_episode(ramp(0.0, RISER_X - 0.01), np.ones(STEPS, bool), RISER_X)
    assert not (outcome.success or outcome.climbed or outcome.fell) and outcome.climb_step is None
    # falling before the top: failure; past the riser while fallen never counts as climbed
    upright = np.ones(STEPS, bool)
    upright[10:] = False
    fallen = classify_episode(ramp(0.0, RISER_X + 1.0), upright, RISER_X)
    assert fallen.fell and not fallen.climbed and not fallen.success
    # a NaN position never counts as past the riser; the margin moves the line
    assert not classify_episode([np.nan] * 3, [True] * 3, RISER_X).climbed
    assert not classify_episode([RISER_X + 0.05] * 3, [True] * 3, RISER_X, climb_margin=0.1).climbed


def test_base_past_the_riser_without_the_feet_on_the_landing_is_not_a_climb():
    # walking around the side of the stairs, or leaning the base over the top riser with the feet below it:
    # the base x passes the riser, but no wheel or foot is over the landing
    x = ramp(0.0, RISER_X + 1.0)
    beside = classify_episode(x, np.ones(STEPS, bool), RISER_X, on_landing_trace=np.zeros(STEPS, bool))
    assert not (beside.climbed or beside.success or beside.fell) and beside.climb_step is None
    # the feet reach the landing some steps after the base passed the riser: the climb latches then
    landing = np.zeros(STEPS, bool)
    landing[30:] = True
    late = classify_episode(x, np.ones(STEPS, bool), RISER_X, on_landing_trace=landing)
    assert late.success and late.climb_step == max(31, int(np.argmax(x >= RISER_X)) + 1)
    with pytest.raises(ValueError, match="equal-length"):
        classify_episode(x, np.ones(STEPS, bool), RISER_X, on_landing_trace=[True])


# --------------------------------------------------------------------------------------------------
# configuration and episode accounting
# --------------------------------------------------------------------------------------------------


def test_world_quotas_split_each_heights_episodes_evenly():
    levels, quotas = world_quotas(num_envs=7, heights=3, episodes=10)
    assert levels.tolist() == [0, 1, 2, 0, 1, 2, 0]
    for h in range(3):
        q = quotas[levels == h]
        assert q.sum() == 10 and q.max() - q.min() <= 1
    cfg = EvalCfg(riser_heights=(0.05, 0.10), episodes=1000, max_envs=4096)
    assert cfg.num_envs == 2000  # one episode per world
    levels, quotas = world_quotas(cfg.num_envs, 2, 1000)
    assert (quotas == 1).all()


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"riser_heights": (0.01,)}, "riser_heights"),
        ({"riser_heights": ()}, "riser_heights"),
        ({"riser_heights": (0.1, 0.1)}, "riser_heights"),
        ({"episodes": 0}, "episodes"),
        ({"tread_depth": 0.6}, "tread_depth"),
        ({"lin_vel_x_range": (0.0, 1.0)}, "lin_vel_x_range"),
        ({"max_envs": 2}, "max_envs"),
        ({"wall_height": -0.1}, "wall_height"),
        ({"lane_lookahead": -1.0}, "lane_lookahead"),
    ],
)
def test_bad_eval_settings_name_their_flag(kwargs, field):
    with pytest.raises(ConfigError) as err:
        EvalCfg(**kwargs)
    assert err.value.field == field


# --------------------------------------------------------------------------------------------------
# bisection for the maximum single-step height
# --------------------------------------------------------------------------------------------------


def test_sampling_an_in_memory_policy_is_refused_before_any_env_is_built():
    from newton_stairs.evaluation import PolicySpec, evaluate_policies

    spec = PolicySpec("zero", wheeled_stairs(), policy=lambda obs: None)
    with pytest.raises(ConfigError, match="sample_actions needs checkpoint files; in-memory policies: zero"):
        evaluate_policies([spec], EvalCfg(riser_heights=(0.05,), episodes=1, sample_actions=True))


def test_eval_terrain_keeps_the_tasks_walls_unless_told():
    from newton_stairs.config import wheeled_stairs
    from newton_stairs.evaluation import eval_env_cfg
    from newton_stairs.terrain import StairTerrain

    task = wheeled_stairs()
    kept = eval_env_cfg(task, EvalCfg(riser_heights=(0.05,)))
    assert kept.terrain.wall_height == task.terrain.wall_height > 0
    opened = eval_env_cfg(task, EvalCfg(riser_heights=(0.05,), wall_height=0.0))
    assert "wall_0" in StairTerrain(kept.terrain).box_names
    assert "wall_0" not in StairTerrain(opened.terrain).box_names


def test_eval_lane_keeping_steers_the_tasks_heading_hold():
    """--lane-lookahead sets the heading hold's lane keeping of the evaluated env (the task's otherwise, off);
    a task without a heading hold is refused, naming the flag."""
    from newton_stairs.config import wheeled_stairs
    from newton_stairs.evaluation import eval_env_cfg

    task = wheeled_stairs()
    held = dataclasses.replace(task, commands=dataclasses.replace(task.commands, heading_stiffness=0.5))
    assert eval_env_cfg(held, EvalCfg(riser_heights=(0.05,))).commands.lane_lookahead == 0.0
    steered = eval_env_cfg(held, EvalCfg(riser_heights=(0.05,), lane_lookahead=2.0)).commands
    assert (steered.heading_stiffness, steered.lane_lookahead) == (0.5, 2.0)
    assert task.commands.heading_stiffness == 0.0
    with pytest.raises(ConfigError) as err:
        eval_env_cfg(task, EvalCfg(riser_heights=(0.05,), lane_lookahead=2.0))
    assert err.value.field == "lane_lookahead" and "needs a task with a heading hold" in err.value.message


@pytest.mark.parametrize("per_world", [False, True])
def test_eval_of_a_run_trained_on_mixed_riser_counts_uses_one_fixed_staircase(per_world):
    """A run trained on riser counts (1, 2, 5), drawn at each reset or kept per world, is evaluated on the
    preset's five risers (or --num-steps) at every height, in every world."""
    from newton_stairs.config import biped_stairs
    from newton_stairs.evaluation import eval_env_cfg
    from newton_stairs.terrain import StairTerrain

    task = biped_stairs()
    mixed = dataclasses.replace(
        task, terrain=dataclasses.replace(task.terrain, num_steps_choices=(1, 2, 5), num_steps_per_world=per_world)
    )
    for num_steps, risers in ((None, task.terrain.num_steps), (1, 1)):
        terrain = eval_env_cfg(mixed, EvalCfg(riser_heights=(0.05, 0.15), num_steps=num_steps)).terrain
        assert terrain.step_counts == (risers,) and not terrain.num_steps_per_world
        assert {p.num_steps for p in StairTerrain(terrain).levels} == {risers}


@pytest.mark.parametrize("num_steps", [None, 1])
def test_eval_landing_lasts_the_episode_at_the_fastest_command(num_steps):
    """Default: where a robot that walks at the fastest command from the spawn is when the episode ends (1 m/s
    x 20 s = 20 m for the wheeled task, 0.5 m/s x 20 s = 10 m for the biped) is still on the top landing, also
    for a run trained on a 2 m landing; --top-length 2 gives the old landing, where that point is past its end,
    on the ground 0.25 m / 0.05 m (one riser: 0.05 m) below the landing."""
    from newton_stairs.config import biped_stairs
    from newton_stairs.evaluation import eval_env_cfg
    from newton_stairs.terrain import StairTerrain

    for task in (wheeled_stairs(), biped_stairs()):
        short = dataclasses.replace(task, terrain=dataclasses.replace(task.terrain, top_length=2.0))
        heights = EvalCfg(riser_heights=(0.05, 0.15), num_steps=num_steps)
        for trained in (task, short):
            cfg = eval_env_cfg(trained, heights)
            terrain = StairTerrain(cfg.terrain)
            end = cfg.commands.lin_vel_x_range[1] * cfg.episode_length_s
            for level, params in enumerate(terrain.levels):
                assert terrain.height_at(level, end) == pytest.approx(params.top_height)
                assert terrain.height_at(level, end + 0.9) == pytest.approx(params.top_height)  # the 1 m margin
        old = StairTerrain(eval_env_cfg(task, dataclasses.replace(heights, top_length=2.0)).terrain)
        assert old.levels[0].top_height > 0 and old.height_at(0, end) == 0.0
    with pytest.raises(ConfigError, match="top_length must be > 0 m, got 0.0"):
        EvalCfg(top_length=0.0)


def test_bisection_finds_a_sharp_threshold_within_tolerance():
    search = max_step_height(lambda h: 1.0 if h < 0.23 else 0.0, tolerance=0.01)
    assert 0.23 - 0.01 <= search.height < 0.23
    assert search.probes[:2] == ((0.05, 1.0), (0.50, 0.0))
    assert len(search.probes) == 2 + math.ceil(math.log2(0.45 / 0.01))


def test_bisection_on_a_noisy_monotone_curve():
    """Logistic success around 0.30 m (slope 12.5 /m at the middle), each probe a binomial estimate of 1000
    episodes (std 0.016 at p = 0.5, i.e. about 1.3 mm of height): within tolerance + 1 cm of 0.30 m."""
    rng = np.random.default_rng(0)

    def success_at(h):
        return rng.binomial(1000, 1.0 / (1.0 + math.exp((h - 0.30) / 0.02))) / 1000

    search = max_step_height(success_at, tolerance=0.01)
    assert abs(search.height - 0.30) <= 0.02
    assert max_step_height(lambda h: 0.0).height is None  # even the lowest step fails
    assert max_step_height(lambda h: 1.0).height == 0.50  # the search range is the limit
    with pytest.raises(ValueError, match="low < high"):
        max_step_height(lambda h: 1.0, low=0.3, high=0.2)


# --------------------------------------------------------------------------------------------------
# the env's latched flags (CPU env, teleported bases)
# --------------------------------------------------------------------------------------------------


def _teleport(env, world, x, tilt=0.0, y=0.0):
    import warp as wp

    q = wp.to_torch(env.scene.state_0.joint_q).view(env.num_envs, -1)
    qd = wp.to_torch(env.scene.state_0.joint_qd).view(env.num_envs, -1)
    height = env.terrain.height_at(int(env.level.numpy()[world]), x, y)
    q[world, 0] = x
    q[world, 1] = y
    q[world, 2] = height + env.robot.standing_base_height + 0.01 + (0.3 if tilt else 0.0)
    q[world, 3:7] = torch.tensor([math.sin(tilt / 2), 0.0, 0.0, math.cos(tilt / 2)])  # roll, xyzw
    qd[world, :] = 0.0


@pytest.mark.slow
def test_env_latched_flags_classify_the_scenarios():
    from newton_stairs.env import StairsEnv

    cfg = dataclasses.replace(
        wheeled_stairs(),
        num_envs=5,
        episode_length_s=0.5,
        terrain=TerrainCfg(riser_heights=(0.10,), curriculum=False),
    )
    env = StairsEnv(cfg, "cpu")
    reset_all_worlds(env, np.zeros(5), seed=0)
    landing = float(env.last_riser_x.numpy()[0]) + 0.6
    _teleport(env, 0, landing)  # climbs (on the landing) and stays up: success
    _teleport(env, 1, landing)  # climbs, then tips over: failure
    _teleport(env, 3, 0.0, tilt=1.5)  # falls before the stairs: failure; world 2 never reaches them: failure
    _teleport(env, 4, landing, y=1.2)  # past the riser beside the stairs (walked around them): failure
    recorder = EpisodeRecorder(env, np.ones(5, dtype=np.int64))
    for step in range(env.max_episode_length):
        if step == 10:
            _teleport(env, 1, landing, tilt=1.5)
        _, _, dones, _ = env.step(torch.zeros(5, env.num_actions))
        recorder.record(dones)
    assert recorder.finished
    t = recorder.table()
    order = np.argsort(t["world"])
    table = {k: v[order] for k, v in t.items()}
    assert table["success"].tolist() == [True, False, False, False, False]
    assert table["climbed"].tolist() == [True, True, False, False, False]
    assert table["fell"].tolist() == [False, True, False, True, False]
    assert table["time_to_climb"][0] == pytest.approx(env.dt) and np.isnan(table["time_to_climb"][2:]).all()
    assert table["length"][[0, 2, 4]] == pytest.approx([cfg.episode_length_s] * 3)
    assert table["length"][1] == pytest.approx(11 * env.dt) and table["length"][3] == pytest.approx(env.dt)
    # cost of transport up to the climb: only the climbing episodes have one; positive work is >= 0 and
    # at least the signed work
    assert np.isfinite(table["cot"][:2]).all() and np.isnan(table["cot"][2:]).all()
    assert (table["cot_positive"][:2] >= 0).all() and (table["cot_positive"][:2] >= table["cot"][:2] - 1e-6).all()
    result = HeightResult.from_episodes(0.10, table)
    assert result.cost_of_transport == pytest.approx(float(np.median(table["cot"][:2])))


# --------------------------------------------------------------------------------------------------
# newton-stairs eval, end to end on CPU
# --------------------------------------------------------------------------------------------------


class ZeroPolicy(torch.nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.zeros(x.shape[0], 8)


@pytest.mark.slow
def test_eval_cli_writes_the_report_for_run_checkpoints_and_torchscript(tmp_path, capsys):
    from newton_stairs.config import AlgoCfg
    from newton_stairs.runner import TrainCfg, export_policy, train

    run = tmp_path / "run"
    algo = AlgoCfg(hidden_dims=(16,), num_steps_per_env=4, num_mini_batches=1, num_learning_epochs=1)
    train(TrainCfg(num_envs=2, max_iterations=1, device="cpu", run_dir=run, algo_cfg=algo), progress=lambda _: None)
    exported, _ = export_policy(run)
    zero = tmp_path / "zero.pt"
    torch.jit.script(ZeroPolicy()).save(str(zero))
    out = tmp_path / "eval"
    argv = ["eval", "--checkpoint", str(run / "model_0.pt"), "--checkpoint", str(exported), "--checkpoint", str(zero)]
    argv += ["--task", "wheeled-stairs", "--riser-heights", "0.05", "0.10", "--episodes", "3", "--max-envs", "2"]
    argv += ["--episode-length-s", "0.3", "--device", "cpu", "--out", str(out)]
    assert main(argv) == 0
    assert "| policy | 5 cm | 10 cm |" in capsys.readouterr().out

    report = json.loads((out / "eval.json").read_text())
    names = [r["name"] for r in report["results"]]
    assert names == ["ppo/run/model_0", "ppo/run", f"{tmp_path.name}/zero"]
    for result in report["results"]:
        assert result["task"] == "wheeled-stairs" and result["settings"]["num_envs"] == 2
        assert result["solver_overflows"] == 0
        assert [h["riser_height"] for h in result["heights"]] == [0.05, 0.10]
        for h in result["heights"]:
            assert h["trials"] == 3  # one world per height, three episodes each
            assert 0 <= h["successes"] <= h["trials"] and h["falls"] <= h["trials"]
            assert h["interval"] == list(wilson_interval(h["successes"], h["trials"]))
    # the checkpoint and its TorchScript export act alike, and every policy met the same seeded resets
    assert report["results"][0]["heights"] == report["results"][1]["heights"]
    assert report["methods"]["ppo"][0]["policies"] == 2

    markdown = (out / "eval.md").read_text()
    assert "| policy | 5 cm | 10 cm |" in markdown and markdown.count("| ppo/run/model_0 |") == 3
    assert "A solver buffer overflowed" not in markdown
    assert (out / "eval.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_sampled_actions_follow_the_policy_std_and_repeat_with_the_seed(tmp_path, capsys):
    import dataclasses

    from newton_stairs.config import AlgoCfg, wheeled_stairs
    from newton_stairs.env import StairsEnv
    from newton_stairs.evaluation import load_policy
    from newton_stairs.runner import TrainCfg, export_policy, train

    run = tmp_path / "run"
    algo = AlgoCfg(hidden_dims=(16,), num_steps_per_env=4, num_mini_batches=1, num_learning_epochs=1)
    train(TrainCfg(num_envs=2, max_iterations=1, device="cpu", run_dir=run, algo_cfg=algo), progress=lambda _: None)
    env = StairsEnv(dataclasses.replace(wheeled_stairs(), num_envs=2), "cpu")
    obs = env.get_observations()
    mean, sampled = load_policy(run / "model_0.pt", env), load_policy(run / "model_0.pt", env, sample=True)
    std = torch.load(run / "model_0.pt", weights_only=False)["actor_state_dict"]["distribution.std_param"]
    with torch.inference_mode():
        torch.manual_seed(3)
        draws = torch.stack([sampled(obs) - mean(obs) for _ in range(400)])
        torch.manual_seed(3)
        again = sampled(obs) - mean(obs)
    assert torch.equal(again, draws[0])  # the same seed, the same noise
    torch.testing.assert_close(draws.std(dim=0), std.expand(2, -1), rtol=0.15, atol=0.0)  # the learned std
    assert draws.mean(dim=0).abs().max() < 0.25  # centred on the mean action

    out = tmp_path / "eval"
    argv = ["eval", "--checkpoint", str(run / "model_0.pt"), "--sample-actions", "--riser-heights", "0.05"]
    argv += ["--episodes", "2", "--max-envs", "2", "--episode-length-s", "0.2", "--device", "cpu", "--out", str(out)]
    assert main(argv) == 0
    assert json.loads((out / "eval.json").read_text())["results"][0]["settings"]["actions"] == "sampled"
    markdown = (out / "eval.md").read_text()
    assert "actions: sampled from each policy's Gaussian" in markdown and "side walls 0.5 m above" in markdown
    settings = json.loads((out / "eval.json").read_text())["results"][0]["settings"]
    assert (settings["command_frame"], settings["heading_stiffness"]) == ("world", 0.0)  # the run's: defaults
    # a TorchScript export holds only the mean: refused before any env is built
    exported, _ = export_policy(run)
    capsys.readouterr()
    assert main(["eval", "--checkpoint", str(exported), "--sample-actions"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --sample-actions needs rsl-rl checkpoints") and len(err.splitlines()) == 1


def test_solver_overflows_reach_the_report_and_survive_its_json():
    """A policy whose evaluation dropped contacts or rows is named in eval.md with its count; eval.json keeps the
    count, and a row written before it was counted reads back as None and is not named."""
    flags = {k: np.zeros(2, bool) for k in ("success", "climbed", "fell", "nonfinite")}
    height = HeightResult.from_episodes(0.05, flags | {"time_to_climb": np.zeros(2)})
    results = [
        EvalResult("a", "ppo", "biped-stairs", (height,), solver_overflows=244),
        EvalResult("b", "ppo", "biped-stairs", (height,), solver_overflows=0),
        EvalResult("c", "ppo", "biped-stairs", (height,)),
    ]
    markdown = format_markdown(results)
    assert markdown.rstrip().endswith(
        "A solver buffer overflowed (contacts or constraint rows dropped) in these policies' world-substeps: a (244)."
    )
    rows = [EvalResult.from_json(json.loads(json.dumps(r.to_json()))) for r in results]
    assert [r.solver_overflows for r in rows] == [244, 0, None]
    old = results[0].to_json()
    del old["solver_overflows"]
    assert EvalResult.from_json(old).solver_overflows is None


def test_report_says_the_command_frame_and_heading_hold_it_evaluated_with():
    """eval.md names the command frame and the heading hold of the policies' task (a student trained with the
    hold is evaluated with it); a report written before the settings existed says neither."""
    flags = {k: np.zeros(2, bool) for k in ("success", "climbed", "fell", "nonfinite")}
    height = HeightResult.from_episodes(0.05, flags | {"time_to_climb": np.zeros(2)})
    held = {"lin_vel_x_range": [0.3, 1.0], "command_frame": "base", "heading_stiffness": 0.5}
    markdown = format_markdown([EvalResult("a", "ppo", "wheeled-stairs", (height,), settings=held)])
    assert "forward command [0.3, 1.0] m/s (base frame), heading hold k = 0.5 1/s (0: off)," in markdown
    steered = format_markdown(
        [EvalResult("a", "ppo", "wheeled-stairs", (height,), settings=held | {"lane_lookahead": 2.0})]
    )
    assert "heading hold k = 0.5 1/s (0: off), lane keeping 2.0 m ahead (0: off)," in steered
    assert "lane keeping" not in markdown  # a report written before the setting existed
    old = format_markdown(
        [EvalResult("a", "ppo", "wheeled-stairs", (height,), settings={"lin_vel_x_range": [0.3, 1.0]})]
    )
    assert "forward command [0.3, 1.0] m/s, " in old and "frame" not in old and "heading hold" not in old


def test_gate_summary_counts():
    from newton_stairs.evaluation import gate_summary

    f_z = [np.array([0.0, 0.0]), np.array([80.0, 0.0]), np.array([0.0, 300.0])]
    bc = np.array([[1.0, 0.0, 0.0], [0.5, 0.25, 0.6], [0.4, 1.0, 1.0]])
    assert gate_summary(f_z, bc) == {
        "steps": 3,
        "steps_no_wheel_contact": 1,
        "steps_gate_up_active": 2,
        "steps_gate_down_full": 1,
        "mean_w": pytest.approx(19 / 30),
    }
    assert gate_summary([], np.zeros((0, 3)))["mean_w"] is None


def test_moving_mean_of_the_gate_plot():
    from newton_stairs.evaluation import _moving_mean

    assert _moving_mean(np.arange(6.0), 3) == pytest.approx([0.5, 1, 2, 3, 4, 4.5])  # fewer samples at the ends
    assert _moving_mean(np.arange(5.0), 10) == pytest.approx([1, 1.5, 2, 2.5, 3])  # longer than the series
    assert _moving_mean(np.array([7.0]), 1) == pytest.approx([7.0]) and _moving_mean(np.array([]), 3).size == 0


@pytest.mark.slow
def test_gate_trace_holds_the_env_gates_to_the_recorded_forces(tmp_path):
    """Per recorded step, gate_up / gate_down / w as the env's kernel computed them equal eqs. 4-6 in NumPy on
    the recorded wheel forces (max over the wheels) and the thresholds scaled by the robot's weight."""
    from newton_stairs.config import TASKS
    from newton_stairs.evaluation import PolicySpec, record_gate_trace, write_gate_trace

    task = TASKS["wheeled-stairs"]()
    spec = PolicySpec("zero", task, policy=lambda obs: torch.zeros(obs["policy"].shape[0], 8))
    t = record_gate_trace(spec, 0.10, seconds=0.6)
    steps = len(t["time"])
    assert 1 <= steps <= 29 and t["time"][0] == pytest.approx(0.02)  # 30 control steps, t = 0 not recorded
    assert np.diff(t["time"]) == pytest.approx([0.02] * (steps - 1))
    f_xy, f_z = np.asarray(t["f_xy"]).max(axis=1), np.asarray(t["f_z"]).max(axis=1)
    assert f_z.max() > 0  # the wheels stand on the ground
    weight = t["tau_up"][0] / task.gates.tau_up[0]
    assert t["tau_down"] == pytest.approx([v * weight for v in task.gates.tau_down])
    up = np.clip((f_xy - t["tau_up"][0]) / (t["tau_up"][1] - t["tau_up"][0]), 0, 1)
    down = np.clip((f_z - t["tau_down"][0]) / (t["tau_down"][1] - t["tau_down"][0]), 0, 1)
    assert t["gate_up"] == pytest.approx(up, abs=1e-5) and t["gate_down"] == pytest.approx(down, abs=1e-5)
    assert t["w"] == pytest.approx((1 + up) * np.clip(1 - down, 0.2, 1), abs=1e-5)
    # the eval staircase: 5 risers 0.5 m apart from the end of the approach
    assert np.diff(t["riser_x"]) == pytest.approx([0.5] * 4)
    summary = t["summary"]
    assert summary["steps"] == steps and summary["mean_w"] == pytest.approx(np.mean(t["w"]))
    assert summary["steps_no_wheel_contact"] == int((f_z <= 0).sum())
    assert summary["steps_gate_up_active"] == int((up > 1e-5).sum()) and summary["steps_gate_down_full"] == int(
        (down >= 1 - 1e-6).sum()
    )

    files = write_gate_trace([spec], 0.10, tmp_path, seconds=0.2)
    assert set(json.loads(files[0].read_text())) == {"zero"}
    assert files[1].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    biped = PolicySpec("legs", TASKS["biped-stairs"](), policy=lambda obs: obs)
    with pytest.raises(ConfigError, match="legs: contact gates exist for the wheeled biped only"):
        record_gate_trace(biped, 0.10)


@pytest.mark.slow
def test_eval_cli_gate_trace(tmp_path, capsys):
    zero = tmp_path / "zero.pt"
    torch.jit.script(ZeroPolicy()).save(str(zero))
    argv = ["eval", "--checkpoint", str(zero), "--task", "wheeled-stairs", "--riser-heights", "0.05", "--episodes"]
    argv += ["1", "--episode-length-s", "0.2", "--device", "cpu", "--out", str(tmp_path), "--gate-trace-height", "0.1"]
    assert main(argv) == 0
    assert f"wrote {tmp_path / 'gates.png'}" in capsys.readouterr().out
    traces = json.loads((tmp_path / "gates.json").read_text())
    assert list(traces) == [f"{tmp_path.name}/zero"] and traces[f"{tmp_path.name}/zero"]["riser_height"] == 0.1
    # a biped policy has no wheels: refused before any evaluation
    argv = ["eval", "--checkpoint", str(zero), "--task", "biped-stairs", "--gate-trace-height", "0.1"]
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == (
        f"error: --gate-trace-height needs wheeled-stairs policies (no wheels: {tmp_path.name}/zero)"
    )
    assert main(["eval", "--checkpoint", str(zero), "--task", "wheeled-stairs", "--gate-trace-height", "0.6"]) == 2
    assert "error: --gate-trace-height must be in [0.02, 0.50] m, got 0.6" in capsys.readouterr().err


README = str(REPO_ROOT / "README.md")  # a file that is no policy


@pytest.mark.parametrize(
    "argv, message",
    [
        (["eval"], "error: --checkpoint is required"),
        (["eval", "--checkpoint", "/nonexistent.pt"], "error: --checkpoint no such file"),
        (["eval", "--checkpoint", README, "--episodes", "0"], "error: --episodes must be > 0, got 0"),
        (["eval", "--checkpoint", README, "--riser-heights", "0.6"], "error: --riser-heights each must be in"),
        (["eval", "--checkpoint", README, "--policy-name", "a", "--policy-name", "b"], "error: --policy-name"),
        (["eval", "--checkpoint", README], f"error: --checkpoint {README} is not TorchScript"),
    ],
)
def test_eval_bad_input_exits_2_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message), err
