"""newton-stairs train / export on CPU: checkpoints, resume, export round trip, bad values."""

import json

import pytest
import torch

from newton_stairs.cli import main

pytestmark = pytest.mark.slow

SMALL = ["--preset", "cpu-smoke", "--num-envs", "4", "--device", "cpu", "--algo-cfg.num-steps-per-env", "8"]
SMALL += ["--algo-cfg.hidden-dims", "32", "32"]


@pytest.fixture(scope="module")
def teacher_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("runs") / "teacher"
    assert main(["train", "--algo", "teacher", "--run-dir", str(run), *SMALL]) == 0
    return run


def test_teacher_train_writes_checkpoints_and_config(teacher_run):
    assert {p.name for p in teacher_run.glob("model_*.pt")} == {"model_0.pt", "model_1.pt"}
    assert not list(teacher_run.glob("*.tmp"))  # atomic writes leave no temporary files
    config = json.loads((teacher_run / "config.json").read_text())
    assert config["train"]["algo"] == "teacher" and config["env"]["task"] == "wheeled-stairs-teacher"
    assert config["env"]["hold_wheels"] is True
    # no training-variant flag: the task's preset (world frame, no heading hold, five risers)
    commands, terrain = config["env"]["commands"], config["env"]["terrain"]
    assert (commands["frame"], commands["heading_stiffness"], terrain["num_steps"]) == ("world", 0.0, 5)
    saved = torch.load(teacher_run / "model_1.pt", weights_only=False)
    assert saved["iter"] == 1


def test_training_variant_flags_reach_the_run(tmp_path):
    """--command-frame base --heading-stiffness 0.5 --lane-lookahead 2 --train-num-steps 1 2
    --train-num-steps-per-world: the run trains in the base frame with the heading hold and lane keeping, on one
    or two risers kept per world, on a landing that lasts a 20 s episode at 1 m/s (20 m - 1.5 m to the riser +
    1 m); --train-num-steps 1 alone keeps the task's commands; --train-riser-range 0.02 0.2 the curriculum's
    risers."""
    run = tmp_path / "teacher"
    flags = ["--command-frame", "base", "--heading-stiffness", "0.5", "--lane-lookahead", "2"]
    flags += ["--train-num-steps", "1", "2", "--train-num-steps-per-world"]
    assert main(["train", "--algo", "teacher", "--run-dir", str(run), *SMALL, *flags]) == 0
    env = json.loads((run / "config.json").read_text())["env"]
    commands = env["commands"]
    assert (commands["frame"], commands["heading_stiffness"], commands["lane_lookahead"]) == ("base", 0.5, 2.0)
    terrain = env["terrain"]
    assert (terrain["num_steps_choices"], terrain["num_steps_per_world"], terrain["top_length"]) == ([1, 2], True, 19.5)
    single = tmp_path / "single"
    assert terrain["riser_range"] == [0.05, 0.2]  # the task's curriculum risers
    flags = ["--train-num-steps", "1", "--train-riser-range", "0.02", "0.2"]
    assert main(["train", "--algo", "teacher", "--run-dir", str(single), *SMALL, *flags]) == 0
    env = json.loads((single / "config.json").read_text())["env"]
    assert (env["commands"]["frame"], env["commands"]["heading_stiffness"]) == ("world", 0.0)
    assert env["commands"]["lane_lookahead"] == 0.0
    assert (env["terrain"]["num_steps"], env["terrain"]["num_steps_choices"]) == (1, [])
    assert env["terrain"]["riser_range"] == [0.02, 0.2]  # a first rung under the seeds' 5 cm


def test_resume_continues_the_iteration_count(tmp_path, teacher_run, capsys):
    run = tmp_path / "ppo"
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL]) == 0
    assert (
        main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, "--max-iterations", "4", "--save-interval", "1"])
        == 0
    )
    out = capsys.readouterr().out
    assert "continuing at iteration 2" in out
    # the checkpoint kept the env's curricula and the resume went on from them (the cpu-smoke terrain curriculum)
    assert "continuing its curricula: terrain level mean" in out
    names = {p.name for p in run.glob("model_*.pt")}
    assert {"model_1.pt", "model_2.pt", "model_3.pt"} <= names
    saved = torch.load(run / "model_3.pt", weights_only=False)
    assert saved["iter"] == 3
    curricula = saved["infos"]["curricula"]
    assert len(curricula["terrain_levels"]) == 4 and len(curricula["command_range"]) == 2
    assert curricula["random_draws"] > 0
    # max_iterations is the total: a run already past it trains nothing and says so
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, "--max-iterations", "3"]) == 0
    assert "nothing to train: the run is at iteration 4 and max_iterations is 3" in capsys.readouterr().out
    assert {p.name for p in run.glob("model_*.pt")} == names


def test_a_checkpoint_without_curricula_resumes_with_fresh_ones(tmp_path, teacher_run, capsys):
    import shutil

    run = tmp_path / "teacher"
    shutil.copytree(teacher_run, run)
    (run / "model_0.pt").unlink()
    saved = torch.load(run / "model_1.pt", weights_only=False)
    torch.save({**saved, "infos": None}, run / "model_1.pt")  # as every checkpoint saved before they were kept
    capsys.readouterr()
    assert main(["train", "--algo", "teacher", "--run-dir", str(run), *SMALL, "--max-iterations", "3"]) == 0
    out = capsys.readouterr().out
    assert "holds no curriculum state" in out and "continuing at iteration 2" in out
    assert "curricula" in torch.load(run / "model_2.pt", weights_only=False)["infos"]


def test_a_resume_keeps_the_height_scan_offset_its_checkpoint_read(tmp_path, teacher_run, capsys):
    """A fresh run reads its scans with the robot's standing base height subtracted and says so in every
    checkpoint and in config.json (resolved, so that its resumed continuation's config.json is the same); a
    checkpoint saved before the offset existed read 0, and resuming it keeps 0 (config.json too); a
    config.json without the field loads as 0."""
    import shutil

    from newton_stairs.runner import SCAN_OFFSET_KEY, load_run_config

    fresh = torch.load(teacher_run / "model_1.pt", weights_only=False)["infos"][SCAN_OFFSET_KEY]
    assert json.loads((teacher_run / "config.json").read_text())["env"]["obs"]["height_scan_offset"] == fresh
    assert 0.3 < fresh < 1.0  # the wheeled biped's standing base height [m]
    run = tmp_path / "teacher"
    shutil.copytree(teacher_run, run)
    (run / "model_0.pt").unlink()
    plain = tmp_path / "plain"  # an ordinary resume keeps the offset it saved and says nothing of it
    shutil.copytree(run, plain)
    capsys.readouterr()
    assert main(["train", "--algo", "teacher", "--run-dir", str(plain), *SMALL, "--max-iterations", "3"]) == 0
    assert "height scan" not in capsys.readouterr().out
    assert torch.load(plain / "model_2.pt", weights_only=False)["infos"][SCAN_OFFSET_KEY] == fresh
    resumed, first = (json.loads((r / "config.json").read_text())["env"] for r in (plain, teacher_run))
    assert resumed == first
    saved = torch.load(run / "model_1.pt", weights_only=False)
    del saved["infos"][SCAN_OFFSET_KEY]
    torch.save(saved, run / "model_1.pt")
    capsys.readouterr()
    assert main(["train", "--algo", "teacher", "--run-dir", str(run), *SMALL, "--max-iterations", "3"]) == 0
    out = capsys.readouterr().out
    assert "read its height scan with offset 0 m (saved before the offset existed): the resumed run keeps it" in out
    assert torch.load(run / "model_2.pt", weights_only=False)["infos"][SCAN_OFFSET_KEY] == 0.0
    config = json.loads((run / "config.json").read_text())
    assert config["env"]["obs"]["height_scan_offset"] == 0.0
    del config["env"]["obs"]["height_scan_offset"]
    (run / "config.json").write_text(json.dumps(config))
    assert load_run_config(run)[1].obs.height_scan_offset == 0.0


def test_slimmed_checkpoint_keeps_the_weights_and_resumes(tmp_path, teacher_run, capsys, run_tool):
    import shutil

    run = tmp_path / "teacher"
    shutil.copytree(teacher_run, run)
    (run / "model_0.pt").unlink()
    full = torch.load(run / "model_1.pt", weights_only=False)
    done = run_tool("slim_checkpoint", [str(run / "model_1.pt"), "--in-place"], tmp_path)
    assert done.returncode == 0, done.stderr
    slim = torch.load(run / "model_1.pt", weights_only=False)
    assert "optimizer_state_dict" in full and "optimizer_state_dict" not in slim
    assert slim["iter"] == full["iter"] == 1 and slim["infos"] == full["infos"]
    for key in ("actor_state_dict", "critic_state_dict"):
        assert slim[key].keys() == full[key].keys()
        assert all(torch.equal(slim[key][k], full[key][k]) for k in full[key])
    # a slimmed checkpoint exports (tools/ship_policy.py ships committed ones) to the same actor as the full one
    from newton_stairs.runner import export_policy

    torch.save(full, tmp_path / "full_1.pt")
    obs = torch.randn(3, full["actor_state_dict"]["obs_normalizer._mean"].shape[1])
    slim_actor, full_actor = (
        torch.jit.load(str(export_policy(run, path, out=tmp_path / path.stem)[0]))
        for path in (run / "model_1.pt", tmp_path / "full_1.pt")
    )
    assert torch.equal(slim_actor(obs), full_actor(obs))
    capsys.readouterr()
    assert main(["train", "--algo", "teacher", "--run-dir", str(run), *SMALL, "--max-iterations", "3"]) == 0
    out = capsys.readouterr().out
    assert "holds no optimizer state" in out and "continuing at iteration 2" in out
    assert torch.load(run / "model_2.pt", weights_only=False)["iter"] == 2
    copy = tmp_path / "results" / "new" / "model_2.pt"  # --out into a folder that does not exist yet
    done = run_tool("slim_checkpoint", [str(run / "model_2.pt"), "--out", str(copy)], tmp_path)
    assert done.returncode == 0 and torch.load(copy, weights_only=False)["iter"] == 2, done.stderr
    # bad input: one line naming the flag, exit 2
    bad = run_tool("slim_checkpoint", [str(run / "model_2.pt")], tmp_path)
    assert bad.returncode == 2 and bad.stderr.strip().startswith("error: --out:"), bad.stderr
    missing = run_tool("slim_checkpoint", [str(run / "nope.pt"), "--in-place"], tmp_path)
    assert missing.returncode == 2 and missing.stderr.startswith("error: --checkpoint:")


def test_export_loads_back_and_gives_the_same_actions(teacher_run, tmp_path):
    from newton_stairs.env import StairsEnv
    from newton_stairs.runner import env_cfg_for, latest_checkpoint, load_run_config, make_runner

    out = tmp_path / "exported"
    assert main(["export", str(teacher_run), "--out", str(out)]) == 0
    assert (out / "policy.pt").is_file() and (out / "policy.onnx").is_file()
    cfg, _ = load_run_config(teacher_run)
    env = StairsEnv(env_cfg_for(cfg), "cpu")
    runner = make_runner(cfg, env, None, "cpu")
    runner.load(str(latest_checkpoint(teacher_run)), map_location="cpu")
    policy = runner.get_inference_policy("cpu")
    obs = env.get_observations()
    jit = torch.jit.load(str(out / "policy.pt"))
    with torch.inference_mode():
        expected = policy(obs)
        got = jit(obs["policy"])
    torch.testing.assert_close(got, expected)
    assert expected.shape == (cfg.num_envs, 6)


def _std(checkpoint):
    return torch.load(checkpoint, weights_only=False)["actor_state_dict"]["distribution.std_param"]


def test_wheel_init_noise_std_is_set_once_per_run(teacher_run, tmp_path, capsys):
    """--algo-cfg.wheel-init-noise-std 0.2: a new run starts with its wheel actions' std there (the legs' at 1);
    a resume of it keeps what the run has learnt, while a resume of a run trained without it sets it once (a
    continuation); the teacher, without wheel actions, is unchanged."""
    flag = ["--algo-cfg.wheel-init-noise-std", "0.2"]
    run = tmp_path / "ppo"
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, *flag, "--max-iterations", "1"]) == 0
    std = _std(run / "model_0.pt")  # after one update: within its step of the start
    torch.testing.assert_close(std[6:], torch.full((2,), 0.2), atol=0.05, rtol=0)
    torch.testing.assert_close(std[:6], torch.ones(6), atol=0.05, rtol=0)
    saved = torch.load(run / "model_0.pt", weights_only=False)
    assert saved["infos"]["wheel_init_noise_std"] == 0.2
    assert "wheel actions' std set to 0.2" in capsys.readouterr().out
    saved["actor_state_dict"]["distribution.std_param"][6:] = 0.5  # as if the run had learnt 0.5
    torch.save(saved, run / "model_0.pt")
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, *flag, "--max-iterations", "2"]) == 0
    assert "std set" not in capsys.readouterr().out
    torch.testing.assert_close(_std(run / "model_1.pt")[6:], torch.full((2,), 0.5), atol=0.05, rtol=0)

    plain = tmp_path / "plain"
    assert main(["train", "--algo", "ppo", "--run-dir", str(plain), *SMALL, "--max-iterations", "1"]) == 0
    assert "wheel_init_noise_std" not in torch.load(plain / "model_0.pt", weights_only=False)["infos"]
    capsys.readouterr()
    assert main(["train", "--algo", "ppo", "--run-dir", str(plain), *SMALL, *flag, "--max-iterations", "2"]) == 0
    assert "wheel actions' std set to 0.2" in capsys.readouterr().out
    torch.testing.assert_close(_std(plain / "model_1.pt")[6:], torch.full((2,), 0.2), atol=0.05, rtol=0)

    teacher = tmp_path / "teacher"
    assert main(["train", "--algo", "teacher", "--run-dir", str(teacher), *SMALL, *flag, "--max-iterations", "1"]) == 0
    assert "std set" not in capsys.readouterr().out
    torch.testing.assert_close(_std(teacher / "model_0.pt"), torch.ones(6), atol=0.05, rtol=0)


@pytest.mark.parametrize("std_type", ["scalar", "log"])
def test_cap_action_std_bounds_only_the_chosen_actions(std_type):
    """cap_action_std: the chosen actions' std parameter is lowered to the cap at once (the legs' kept) and again
    after every optimiser step that raises it, a step that lowers it below the cap is kept, and the std the
    Gaussian acts with follows."""
    import math
    from types import SimpleNamespace

    from rsl_rl.modules.distribution import GaussianDistribution

    from newton_stairs.runner import cap_action_std

    dist = GaussianDistribution(8, init_std=1.0, std_type=std_type)
    param = dist.std_param if std_type == "scalar" else dist.log_std_param
    as_param = (lambda s: s) if std_type == "scalar" else math.log
    optimizer = torch.optim.SGD([param], lr=1.0)

    def acting_std():
        dist.update(torch.zeros(3, 8))
        return dist.std[0].detach()

    cap_action_std(SimpleNamespace(distribution=dist), slice(6, 8), 0.3, optimizer)
    torch.testing.assert_close(acting_std(), torch.tensor([1.0] * 6 + [0.3] * 2))
    # one SGD step: every parameter up by 0.5, but wheel 7 down by 0.2 (in the parameter's space)
    param.grad = torch.tensor([-0.5] * 7 + [0.2])
    optimizer.step()
    up = (lambda s: s + 0.5) if std_type == "scalar" else (lambda s: math.exp(math.log(s) + 0.5))
    down = 0.3 - 0.2 if std_type == "scalar" else math.exp(math.log(0.3) - 0.2)
    torch.testing.assert_close(acting_std(), torch.tensor([up(1.0)] * 6 + [0.3, down]))
    torch.testing.assert_close(param[6].detach(), torch.tensor(as_param(0.3)))


def test_wheel_max_noise_std_bounds_the_wheel_std_on_start_and_resume(tmp_path, capsys):
    """--algo-cfg.wheel-max-noise-std 0.3: a new run's wheel std starts at the bound (the legs' at 1), a resume of a
    checkpoint whose wheel std grew past it acts with the bound again, and the teacher (no wheels) is unchanged."""
    flag = ["--algo-cfg.wheel-max-noise-std", "0.3"]
    run = tmp_path / "ppo"
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, *flag, "--max-iterations", "1"]) == 0
    assert "wheel actions' std held at or below 0.3" in capsys.readouterr().out
    std = _std(run / "model_0.pt")
    assert (std[6:] <= 0.3).all() and (std[6:] > 0.25).all()  # after the updates of one iteration
    torch.testing.assert_close(std[:6], torch.ones(6), atol=0.05, rtol=0)
    saved = torch.load(run / "model_0.pt", weights_only=False)
    saved["actor_state_dict"]["distribution.std_param"][6:] = 0.8  # as if trained further without the bound
    torch.save(saved, run / "model_0.pt")
    assert main(["train", "--algo", "ppo", "--run-dir", str(run), *SMALL, *flag, "--max-iterations", "2"]) == 0
    assert "wheel actions' std held at or below 0.3" in capsys.readouterr().out
    assert (_std(run / "model_1.pt")[6:] <= 0.3).all()

    teacher = tmp_path / "teacher"
    assert main(["train", "--algo", "teacher", "--run-dir", str(teacher), *SMALL, *flag, "--max-iterations", "1"]) == 0
    assert "held at or below" not in capsys.readouterr().out
    torch.testing.assert_close(_std(teacher / "model_0.pt"), torch.ones(6), atol=0.05, rtol=0)


@pytest.mark.parametrize(
    "argv, message",
    [
        (["train", "--num-envs", "0"], "error: --num-envs must be > 0, got 0"),
        (["train", "--algo-cfg.wheel-max-noise-std", "0"], "error: --algo-cfg.wheel-max-noise-std must be > 0"),
        (["train", "--algo", "ppo-bc"], "error: --teacher-checkpoint is required by --algo ppo-bc"),
        (
            ["train", "--algo", "ppo-bc", "--teacher-checkpoint", "/nonexistent.pt"],
            "error: --teacher-checkpoint no such file",
        ),
        (["train", "--algo-cfg.lambda-bc", "-1"], "error: --algo-cfg.lambda-bc must be >= 0, got -1.0"),
        (["train", "--algo-cfg.wheel-init-noise-std", "0"], "error: --algo-cfg.wheel-init-noise-std must be > 0"),
        (["train", "--heading-stiffness", "-1"], "error: --heading-stiffness must be >= 0 (0: off), got -1.0"),
        (["train", "--lane-lookahead", "2"], "error: --lane-lookahead needs --heading-stiffness > 0"),
        (
            ["train", "--heading-stiffness", "0.5", "--lane-lookahead", "-1"],
            "error: --lane-lookahead must be >= 0 m (0: off), got -1.0",
        ),
        (["train", "--train-num-steps", "0"], "error: --train-num-steps must be riser counts >= 1"),
        (["train", "--train-num-steps-per-world"], "error: --train-num-steps-per-world needs two or more"),
        (
            ["train", "--train-riser-range", "0.01", "0.2"],
            "error: --train-riser-range must be LOW HIGH with 0.02 <= LOW <= HIGH <= 0.50 m",
        ),
        (["train", "--gate-tau-down", "0.4", "0.1"], "error: --gate-tau-down must be LOW HIGH with 0 <= LOW < HIGH"),
        (["train", "--task", "biped-stairs", "--gate-tau-up", "0.2", "0.5"], "error: --gate-tau-up needs a wheeled"),
    ],
)
def test_impossible_values_exit_2_naming_the_flag(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message), err


@pytest.mark.parametrize("algo", ["ppo-bc", "gated-ppo-bc"])
def test_students_train_with_the_frozen_teacher(algo, teacher_run, tmp_path):
    run = tmp_path / algo
    teacher = teacher_run / "model_1.pt"
    assert main(["train", "--algo", algo, "--teacher-checkpoint", str(teacher), "--run-dir", str(run), *SMALL]) == 0
    saved = torch.load(run / "model_1.pt", weights_only=False)
    assert saved["iter"] == 1 and saved["teacher_checkpoint"] == str(teacher.resolve())
    assert saved["actor_state_dict"]["mlp.4.weight"].shape[0] == 8  # the student drives all 8 DoF
    # the teacher's observation group reads the command in the teacher's frame, recorded in the run
    assert json.loads((run / "config.json").read_text())["env"]["teacher_command_frame"] == "world"


def test_gate_ramps_reach_the_students_run(teacher_run, tmp_path):
    """--gate-tau-down 0.1 0.4: the gated student's env gates with that ramp (config.json), gate_up keeps the
    task's; without the flags a run keeps the preset's ramps."""
    run = tmp_path / "gated"
    teacher = str(teacher_run / "model_1.pt")
    argv = ["train", "--algo", "gated-ppo-bc", "--teacher-checkpoint", teacher, "--run-dir", str(run), *SMALL]
    assert main([*argv, "--gate-tau-down", "0.1", "0.4"]) == 0
    gates = json.loads((run / "config.json").read_text())["env"]["gates"]
    assert gates == {"tau_up": [0.3, 1.0], "tau_down": [0.1, 0.4]}
    assert json.loads((teacher_run / "config.json").read_text())["env"]["gates"]["tau_down"] == [0.6, 1.5]


def test_a_student_feeds_its_teacher_the_command_frame_it_trained_with(teacher_run, tmp_path):
    """A teacher run saved before command frames (base frame): its student's teacher group gets "base";
    a frame the env config already sets is kept; a teacher file outside a run folder leaves it unset."""
    import dataclasses
    import shutil

    from newton_stairs.runner import TrainCfg, _with_teacher_command_frame, env_cfg_for

    old = tmp_path / "old_teacher"
    shutil.copytree(teacher_run, old)
    raw = json.loads((old / "config.json").read_text())
    del raw["env"]["commands"]["frame"]
    (old / "config.json").write_text(json.dumps(raw))
    cfg = TrainCfg(algo="ppo-bc", teacher_checkpoint=old / "model_1.pt")
    env_cfg = env_cfg_for(cfg)
    assert env_cfg.teacher_command_frame is None and env_cfg.commands.frame == "world"
    assert _with_teacher_command_frame(cfg, env_cfg).teacher_command_frame == "base"
    explicit = dataclasses.replace(env_cfg, teacher_command_frame="world")
    assert _with_teacher_command_frame(cfg, explicit) == explicit
    loose = tmp_path / "model_1.pt"
    shutil.copy(old / "model_1.pt", loose)
    assert _with_teacher_command_frame(dataclasses.replace(cfg, teacher_checkpoint=loose), env_cfg) == env_cfg
    assert _with_teacher_command_frame(TrainCfg(algo="ppo"), env_cfg) == env_cfg


@pytest.fixture(scope="module")
def biped_run(tmp_path_factory):
    """The biped (height scan P_x 0.75 m) with the symmetry loss, two iterations."""
    run = tmp_path_factory.mktemp("runs") / "biped"
    argv = ["train", "--task", "biped-stairs", "--algo", "ppo", "--run-dir", str(run), *SMALL]
    assert main([*argv, "--algo-cfg.symmetry"]) == 0
    return run


def test_biped_ppo_with_symmetry_trains(biped_run):
    assert (biped_run / "model_1.pt").is_file()
    assert json.loads((biped_run / "config.json").read_text())["env"]["obs"]["height_scan_px"] == 0.75


def _first_layer(state: dict, x: torch.Tensor) -> torch.Tensor:
    """The first layer's pre-activation of the normalised observation, float64 (any eps: both sides use it)."""
    mean, std = (state[f"obs_normalizer._{k}"].double() for k in ("mean", "std"))
    return ((x - mean) / (std + 1e-2)) @ state["mlp.0.weight"].double().T + state["mlp.0.bias"].double()


def test_rescanned_checkpoint_keeps_the_policy_and_resumes_with_its_scan(biped_run, tmp_path, capsys, run_tool):
    """P_x 0.75 m (16 x 11 rays after 42 proprioceptive inputs) -> 1.0 m adds 5 x 11 rays, -> 0.25 m drops 10 x 11,
    -> 0 drops all 176. The first layer's pre-activation is unchanged: whatever the added rays read, and where the
    dropped ones read their normaliser mean; the critic's inputs after the policy group are untouched; an added
    ray takes the normaliser statistics of the farthest old ray at its lateral offset. Training resumes from the
    rescanned checkpoint with the new P_x (the symmetry loss's mirror included)."""
    import dataclasses

    from newton_stairs.runner import load_run_config, rescan_checkpoint, train

    src = biped_run / "model_1.pt"
    old = torch.load(src, weights_only=False)
    proprio, rays, width = 42, 176, 218
    assert old["actor_state_dict"]["mlp.0.weight"].shape[1] == width
    gen = torch.Generator().manual_seed(0)
    x = torch.randn(6, width, generator=gen, dtype=torch.float64) * 3
    for px, kept, added in ((1.0, 176, 55), (0.25, 66, 0), (0.0, 0, 0)):
        dst = tmp_path / f"px{px:g}" / "model_1.pt"
        counts = rescan_checkpoint(src, dst, px)
        assert counts == {
            "kept": kept,
            "added": added,
            "dropped": rays - kept,
            "inputs": (width, proprio + kept + added),
        }
        new = torch.load(dst, weights_only=False)
        assert "optimizer_state_dict" not in new and new["iter"] == old["iter"] and new["infos"] == old["infos"]
        actor, critic = new["actor_state_dict"], new["critic_state_dict"]
        assert actor["mlp.0.weight"].shape[1] == proprio + kept + added
        # the old actor on the observation whose dropped rays read their mean; the new one on its own
        seen = x.clone()
        seen[:, proprio + kept :] = old["actor_state_dict"]["obs_normalizer._mean"][:, proprio + kept :].double()
        extra = torch.randn(6, added, generator=gen, dtype=torch.float64) * 3
        new_x = torch.cat([x[:, : proprio + kept], extra], dim=1)
        assert torch.allclose(_first_layer(old["actor_state_dict"], seen), _first_layer(actor, new_x), atol=1e-9)
        for k in range(added):  # ray 176 + k at lateral offset k % 11: stats of old ray 165 + k % 11
            for stat in ("mean", "var", "std"):
                key = f"obs_normalizer._{stat}"
                assert actor[key][0, width + k] == old["actor_state_dict"][key][0, proprio + 165 + k % 11]
        for key in ("mlp.0.weight", "obs_normalizer._mean"):  # the critic's own inputs after the policy group
            assert torch.equal(critic[key][..., proprio + kept + added :], old["critic_state_dict"][key][..., width:])
        assert all(
            torch.equal(actor[k], old["actor_state_dict"][k]) for k in actor if not k.startswith(("mlp.0.w", "obs"))
        )
    cfg, env_cfg = load_run_config(biped_run)
    for px in (1.0, 0.0):
        run = tmp_path / f"px{px:g}"
        env = dataclasses.replace(env_cfg, obs=dataclasses.replace(env_cfg.obs, height_scan_px=px))
        capsys.readouterr()
        train(dataclasses.replace(cfg, run_dir=run, max_iterations=3), env_cfg=env)
        assert "continuing at iteration 2" in capsys.readouterr().out
        assert torch.load(run / "model_2.pt", weights_only=False)["actor_state_dict"]["mlp.0.weight"].shape[1] == (
            proprio + (231 if px else 0)
        )
    # the tool, and bad input: one line naming the flag, exit 2
    done = run_tool(
        "rescan_checkpoint", [str(src), "--px", "0.5", "--out", str(tmp_path / "t" / "model_1.pt")], tmp_path
    )
    assert done.returncode == 0 and "actor inputs 218 -> 163 (rays kept 121, added 0, dropped 55)" in done.stdout
    for flags, field in (
        ([str(src), "--px", "0.33", "--out", str(tmp_path / "a.pt")], "--px"),
        ([str(src), "--px", "1.5", "--out", str(tmp_path / "a.pt")], "--px"),
        ([str(src), "--px", "0.5", "--out", str(src)], "--out"),
        ([str(tmp_path / "nope.pt"), "--px", "0.5", "--out", str(tmp_path / "a.pt")], "--checkpoint"),
    ):
        bad = run_tool("rescan_checkpoint", flags, tmp_path)
        assert bad.returncode == 2 and bad.stderr.strip().startswith(f"error: {field}:"), bad.stderr


def test_rescan_refuses_a_wheeled_run(teacher_run, tmp_path, run_tool):
    bad = run_tool(
        "rescan_checkpoint", [str(teacher_run / "model_1.pt"), "--px", "0.5", "--out", str(tmp_path / "a.pt")], tmp_path
    )
    assert bad.returncode == 2 and "wheeled-stairs-teacher run; only the biped's scan varies" in bad.stderr


def test_mismatched_teacher_checkpoint_is_a_one_line_error_before_training(tmp_path, capsys):
    student = tmp_path / "student"
    assert main(["train", "--algo", "ppo", "--run-dir", str(student), *SMALL]) == 0
    capsys.readouterr()
    wrong = student / "model_1.pt"  # an 8-action student is no 6-action teacher
    run = tmp_path / "bc"
    assert main(["train", "--algo", "ppo-bc", "--teacher-checkpoint", str(wrong), "--run-dir", str(run), *SMALL]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: --teacher-checkpoint teacher checkpoint {wrong}"), err
    assert not list(run.glob("model_*.pt"))


def test_run_config_rebuilds_the_env_config_it_was_trained_with(teacher_run):
    import dataclasses

    from newton_stairs.config import biped_stairs
    from newton_stairs.runner import SCAN_OFFSET_KEY, _jsonable, _rebuild, env_cfg_for, load_run_config

    cfg, env_cfg = load_run_config(teacher_run)
    preset = env_cfg_for(cfg)  # with the height-scan offset resolved, as the run read it
    offset = torch.load(teacher_run / "model_1.pt", weights_only=False)["infos"][SCAN_OFFSET_KEY]
    assert env_cfg == dataclasses.replace(preset, obs=dataclasses.replace(preset.obs, height_scan_offset=offset))
    custom = dataclasses.replace(biped_stairs(height_scan_px=0.25), num_envs=3)  # a P_x no preset has
    saved = json.loads(json.dumps(_jsonable(custom)))
    assert _rebuild(biped_stairs(), saved) == custom


def test_run_config_saved_before_command_frames_loads_as_base_frame(teacher_run, tmp_path):
    """A config.json without commands.frame (runs before it existed) tracked base-frame commands; a new
    run's records its frame (world by default) and loads it back."""
    import shutil

    from newton_stairs.runner import load_run_config

    _, env_cfg = load_run_config(teacher_run)
    assert env_cfg.commands.frame == "world"
    old = tmp_path / "old"
    shutil.copytree(teacher_run, old)
    raw = json.loads((old / "config.json").read_text())
    del raw["env"]["commands"]["frame"]
    (old / "config.json").write_text(json.dumps(raw))
    _, old_cfg = load_run_config(old)
    assert old_cfg.commands.frame == "base"
    assert old_cfg.commands.lin_vel_x_range == env_cfg.commands.lin_vel_x_range
