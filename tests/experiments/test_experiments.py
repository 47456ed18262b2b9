"""newton-stairs reproduce / sweep on CPU: every stage runs once, a second invocation skips them all."""

import contextlib
import io
import json
import os
import shutil

import pytest
import torch

from newton_stairs.cli import main
from newton_stairs.experiments import process_threads

pytestmark = pytest.mark.slow

TINY = ["--num-envs", "2", "--device", "cpu", "--iterations", "1", "--episodes", "2", "--episode-length-s", "0.2"]
TINY += ["--algo-cfg.num-steps-per-env", "8", "--algo-cfg.hidden-dims", "32", "32"]
STAGES = ["teacher", "ppo/seed0", "ppo-bc/seed0", "gated-ppo-bc/seed0", "eval", "gates"]
UNTIL_EVAL = STAGES[:-1]
"""A pipeline whose budget is spent defers up to the eval and stops there."""


def _statuses(out: str) -> dict[str, str]:
    return {line.split()[1].rstrip(":"): line.split()[2] for line in out.splitlines() if line.startswith("stage ")}


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    root = tmp_path_factory.mktemp("reproduce")
    argv = ["reproduce", "contact-guided", "--root", str(root), "--seeds", "0", "--riser-heights", "0.05", "0.1"]
    outputs = []  # a module fixture cannot use capsys: stdout is captured by hand
    for _ in range(2):
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            code = main([*argv, *TINY])
        outputs.append((code, buffer.getvalue()))
        if len(outputs) == 1:
            mtimes = {p: p.stat().st_mtime_ns for p in root.rglob("model_*.pt")}
            eval_mtime = (root / "eval" / "eval.json").stat().st_mtime_ns
    return root, outputs, mtimes, eval_mtime


def test_reproduce_runs_every_stage_and_writes_the_report(reproduced):
    root, outputs, _, _ = reproduced
    code, out = outputs[0]
    assert code == 0
    assert _statuses(out) == dict.fromkeys(STAGES, "ran")
    assert {p.name for p in (root / "eval").iterdir()} >= {
        "eval.json",
        "eval.md",
        "eval.png",
        "gates.json",
        "gates.png",
    }
    results = json.loads((root / "eval" / "eval.json").read_text())["results"]
    assert [r["name"] for r in results] == STAGES[1:4]
    assert all(r["task"] == "wheeled-stairs" for r in results)
    # fig. 3: each student's gates through one episode at the middle evaluated height, from its checkpoint
    traces = json.loads((root / "eval" / "gates.json").read_text())
    assert {name: t["checkpoint"] for name, t in traces.items()} == {r["name"]: r["checkpoint"] for r in results}
    assert all(t["riser_height"] == 0.1 for t in traces.values())
    assert (root / "gated-ppo-bc" / "seed0" / "model_0.pt").is_file()
    # without the training-variant flags every run trains on its preset's env (world frame, five risers)
    teacher = json.loads((root / "teacher" / "config.json").read_text())["env"]
    assert (teacher["commands"]["frame"], teacher["commands"]["heading_stiffness"]) == ("world", 0.0)
    assert (teacher["terrain"]["num_steps"], teacher["terrain"]["num_steps_choices"]) == (5, [])


def test_reproduce_training_variant_reaches_every_run(tmp_path, capsys):
    """--command-frame base --heading-stiffness 0.5 --lane-lookahead 2 --train-num-steps 1 3
    --train-num-steps-per-world train the teacher and every student in the base frame with the heading hold and
    lane keeping, on one or three risers kept per world, the landing long enough for a 20 s episode at 1 m/s
    (20 m - 1.5 m to the riser + 1 m); the students' teacher reads its command in the base frame too; the
    evaluation keeps its five-riser staircase and its heights, and the runs' lane keeping.
    --gate-tau-down 0.1 0.4 reaches the students' runs; the teacher keeps the preset's ramp. --train-riser-range
    0.02 0.15 sets every run's curriculum risers."""
    argv = ["reproduce", "contact-guided", "--root", str(tmp_path), "--seeds", "0", "--riser-heights", "0.05"]
    flags = ["--command-frame", "base", "--heading-stiffness", "0.5", "--train-num-steps", "1", "3"]
    flags += ["--gate-tau-down", "0.1", "0.4", "--train-riser-range", "0.02", "0.15", "--lane-lookahead", "2"]
    assert main([*argv, *TINY, *flags, "--train-num-steps-per-world"]) == 0
    assert _statuses(capsys.readouterr().out) == dict.fromkeys(STAGES, "ran")
    for run in ("teacher", "ppo/seed0", "ppo-bc/seed0", "gated-ppo-bc/seed0"):
        env = json.loads((tmp_path / run / "config.json").read_text())["env"]
        commands = env["commands"]
        assert (commands["frame"], commands["heading_stiffness"], commands["lane_lookahead"]) == ("base", 0.5, 2.0)
        terrain = env["terrain"]
        assert (terrain["num_steps_choices"], terrain["num_steps_per_world"], terrain["top_length"]) == (
            [1, 3],
            True,
            19.5,
        ), run
        assert terrain["riser_range"] == [0.02, 0.15], run
        assert env["hold_wheels"] == (run == "teacher")
        assert env["teacher_command_frame"] == (None if run in ("teacher", "ppo/seed0") else "base"), run
        assert env["gates"] == {"tau_up": [0.3, 1.0], "tau_down": [0.6, 1.5] if run == "teacher" else [0.1, 0.4]}
    results = json.loads((tmp_path / "eval" / "eval.json").read_text())["results"]
    assert all(r["settings"]["num_steps"] == 5 and [h["riser_height"] for h in r["heights"]] == [0.05] for r in results)
    assert all(r["settings"]["lane_lookahead"] == 2.0 for r in results)


def test_second_invocation_skips_every_stage(reproduced):
    root, outputs, mtimes, eval_mtime = reproduced
    code, out = outputs[1]
    assert code == 0
    assert _statuses(out) == dict.fromkeys(STAGES, "skipped")
    assert {p: p.stat().st_mtime_ns for p in root.rglob("model_*.pt")} == mtimes
    assert (root / "eval" / "eval.json").stat().st_mtime_ns == eval_mtime


def test_an_evaluation_of_the_old_landing_is_not_finished(reproduced, tmp_path):
    """eval.json records the top landing it ran on; a report without it (before landing_for_episode, the 2 m
    landing that ended in a drop) or of another landing is measured again. (The 0.2 s episodes here need no
    more than the 2 m landing, so 5 m is the other one.)"""
    from newton_stairs.evaluation import EvalCfg
    from newton_stairs.experiments import _eval_finished

    root, *_ = reproduced
    report = json.loads((root / "eval" / "eval.json").read_text())
    checkpoints = [r["checkpoint"] for r in report["results"]]
    cfg = EvalCfg(riser_heights=(0.05, 0.1), episodes=2, episode_length_s=0.2)
    assert _eval_finished(root / "eval" / "eval.json", checkpoints, cfg)
    for top in (None, 5.0):
        for r in report["results"]:
            r["settings"].pop("top_length", None)
            if top is not None:
                r["settings"]["top_length"] = top
        stale = tmp_path / f"eval_{top}.json"
        stale.write_text(json.dumps(report))
        assert not _eval_finished(stale, checkpoints, cfg)


def test_more_iterations_resume_a_finished_run(reproduced, tmp_path):
    from newton_stairs.experiments import Budget, checkpoint_iteration, train_stage
    from newton_stairs.runner import TrainCfg, latest_checkpoint, load_run_config

    root, *_ = reproduced
    shutil.copytree(root / "teacher", tmp_path / "teacher")
    cfg, _ = load_run_config(tmp_path / "teacher")
    cfg = TrainCfg(**{**cfg.__dict__, "run_dir": tmp_path / "teacher", "max_iterations": 2})
    lines = []
    final = train_stage("teacher", cfg, Budget(None), lines.append)
    assert lines[-1].startswith("stage teacher: resumed")
    assert final == latest_checkpoint(tmp_path / "teacher") and checkpoint_iteration(final) == 1


def test_spent_budget_defers_every_stage(tmp_path, capsys):
    argv = ["reproduce", "contact-guided", "--root", str(tmp_path), "--seeds", "0", "--minutes", "1e-9", *TINY]
    assert main(argv) == 3
    assert _statuses(capsys.readouterr().out) == dict.fromkeys(UNTIL_EVAL, "deferred")
    assert not list(tmp_path.rglob("model_*.pt"))


def test_jobs_train_in_processes_then_skip(tmp_path, capsys):
    # --jobs 3: teacher and ppo student at once, the BC students once the teacher is final; the same report
    argv = ["reproduce", "contact-guided", "--root", str(tmp_path), "--seeds", "0", "--riser-heights", "0.05"]
    assert main([*argv, *TINY, "--jobs", "3"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if line.startswith("stage ")]
    started = [line.split()[1].rstrip(":") for line in lines if line.split()[2] == "started"]
    assert started[:2] == ["teacher", "ppo/seed0"] and sorted(started[2:]) == ["gated-ppo-bc/seed0", "ppo-bc/seed0"]
    # a BC student starts only after the teacher's stage is final
    teacher_done = next(k for k, line in enumerate(lines) if line.startswith("stage teacher: ran"))
    assert all(k > teacher_done for k, line in enumerate(lines) if "ppo-bc/seed0: started" in line)
    assert _statuses("\n".join(lines)) == dict.fromkeys(STAGES, "ran")
    results = json.loads((tmp_path / "eval" / "eval.json").read_text())["results"]
    assert [r["name"] for r in results] == STAGES[1:4]  # the pipeline's order, not the finishing order
    threads = process_threads("cpu", 3, os.cpu_count(), os.environ) or torch.get_num_threads()
    for run in ("teacher", "ppo/seed0", "ppo-bc/seed0", "gated-ppo-bc/seed0"):
        log = (tmp_path / run / "stage.log").read_text()
        assert "Learning iteration" in log  # rsl-rl's log went there
        assert f"torch CPU threads: {threads}\n" in log  # the cores shared out between the three processes
    assert main([*argv, *TINY, "--jobs", "3"]) == 0
    assert _statuses(capsys.readouterr().out) == dict.fromkeys(STAGES, "skipped")


@pytest.mark.parametrize(
    ("device", "jobs", "cores", "environ", "threads"),
    [
        ("cpu", 1, 2, {}, 2),
        ("cpu", 3, 2, {}, 1),  # more processes than cores: one thread each, never 0
        ("cpu", 2, 16, {}, 8),
        ("cpu", 4, None, {}, 1),  # os.cpu_count() unknown
        ("cpu", 2, 16, {"OMP_NUM_THREADS": "3"}, None),  # the user's setting wins
        ("cuda:0", 3, 16, {}, None),  # torch's default on a GPU
    ],
)
def test_process_threads_share_the_cores_on_cpu(device, jobs, cores, environ, threads):
    assert process_threads(device, jobs, cores, environ) == threads


def test_failed_training_process_raises_with_its_log(tmp_path):
    import dataclasses

    from newton_stairs.config import RobotCfg, wheeled_stairs
    from newton_stairs.experiments import Budget, TrainStage, run_train_stages
    from newton_stairs.runner import TrainCfg

    env_cfg = dataclasses.replace(wheeled_stairs(), num_envs=2, robot=RobotCfg(usd_path=tmp_path / "missing.usda"))
    cfg = TrainCfg(num_envs=2, max_iterations=1, device="cpu", run_dir=tmp_path / "run")
    with pytest.raises(RuntimeError, match=r"stage broken: training exited with code 1; see .*run/stage\.log"):
        run_train_stages([TrainStage("broken", cfg, env_cfg)], Budget(None), jobs=2)
    assert "missing.usda" in (tmp_path / "run" / "stage.log").read_text()


def test_stage_order_and_jobs_are_checked(tmp_path):
    from newton_stairs.config import ConfigError
    from newton_stairs.experiments import Budget, TrainStage, run_train_stages
    from newton_stairs.runner import TrainCfg

    cfg = TrainCfg(num_envs=2, max_iterations=1, device="cpu", run_dir=tmp_path / "run")
    with pytest.raises(ValueError, match="its teacher stage 'teacher' must come before it"):
        run_train_stages([TrainStage("student", lambda t: cfg, teacher_from="teacher")], Budget(None), jobs=2)
    with pytest.raises(ConfigError, match="must be >= 1, got 0"):
        run_train_stages([TrainStage("run", cfg)], Budget(None), jobs=0)


def test_spent_budget_with_jobs_starts_no_process(tmp_path, capsys):
    argv = ["reproduce", "contact-guided", "--root", str(tmp_path), "--seeds", "0", "--minutes", "1e-9", *TINY]
    assert main([*argv, "--jobs", "2"]) == 3
    assert _statuses(capsys.readouterr().out) == dict.fromkeys(UNTIL_EVAL, "deferred")
    assert not list(tmp_path.rglob("stage.log"))


SWEEP_FAST = ["--grid-step", "0.45", "--cot-heights", "0.1", "--trace-height", "0.1"]


def test_sweep_perception_writes_its_report(tmp_path, capsys):
    argv = ["sweep", "perception", "--root", str(tmp_path), "--px", "0", "0.25", *SWEEP_FAST]
    assert main([*argv, *TINY]) == 0
    report = tmp_path / "report"
    per_px = {f"px{p}{part}.json" for p in ("0", "0.25") for part in ("", "_cot", "_trace")}
    assert {p.name for p in report.iterdir()} == per_px | {"sweep.json", "sweep.md", "sweep.png", "trace.png"}
    rows = json.loads((report / "sweep.json").read_text())["results"]
    assert [r["px"] for r in rows] == [0.0, 0.25]
    for r in rows:
        # grid search: 0.05 and 0.50 m, each probed once, in one pass
        assert [p[0] for p in r["probes"]] == [0.05, 0.5]
        assert r["max_step_height"] is None or r["max_step_height"] in (0.05, 0.5)
        # each probe's whole evaluation: the same heights and rates, and its climbs and falls
        details = r["probe_results"]
        assert [[p["riser_height"], p["success_rate"]] for p in details] == r["probes"]
        for p in details:
            assert p["trials"] == 2 and 0 <= p["successes"] <= p["climbed"] <= 2 and 0 <= p["falls"] <= 2
        assert [c["riser_height"] for c in r["cot"]] == [0.1] and r["cot"][0]["trials"] == 2
    trace = json.loads((report / "px0_trace.json").read_text())
    assert trace["joints"] == [f"{side}_{j}" for side in ("left", "right") for j in ("hip_pitch", "knee", "ankle")]
    assert len(trace["time"]) == len(trace["angle"]) == len(trace["torque"]) >= 1
    md = (report / "sweep.md").read_text()
    assert "| 0 | " in md and "0.16" in md
    assert "| 0.25 | 0.050: " in md and "of 2 episodes" in md  # the probes' section
    capsys.readouterr()
    assert main([*argv, *TINY]) == 0
    statuses = _statuses(capsys.readouterr().out)
    assert set(statuses.values()) == {"skipped"} and len(statuses) == 8


def test_reproduce_prior_knowledge_defers_then_continues(tmp_path, capsys):
    argv = ["reproduce", "prior-knowledge", "--root", str(tmp_path), "--search", "bisect", "--tolerance", "0.3"]
    argv += ["--cot-heights", "0.1", "--trace-height", "0.1", *TINY]
    assert main([*argv, "--minutes", "1e-9"]) == 3  # budget spent before the first stage
    assert set(_statuses(capsys.readouterr().out).values()) == {"deferred"}
    assert main(argv) == 0
    statuses = _statuses(capsys.readouterr().out)
    assert list(statuses) == [f"{part}/px{p}" for p in ("0", "0.75") for part in ("train", "measure", "cot", "trace")]
    assert set(statuses.values()) == {"ran"}
    rows = json.loads((tmp_path / "report" / "sweep.json").read_text())["results"]
    assert [r["px"] for r in rows] == [0.0, 0.75] and all(r["search"] == "bisect" for r in rows)
    assert all(r["probes"][0][0] == 0.05 for r in rows)  # bisection probes low first
    for r in rows:  # every bisection probe's evaluation kept, in probing order
        assert [[p["riser_height"], p["success_rate"]] for p in r["probe_results"]] == r["probes"]


@pytest.mark.parametrize(
    ("counts", "num_steps", "choices", "key", "symmetry"),
    [
        (["1", "--train-riser-range", "0.02", "0.3"], 1, [], 1, []),
        (["1", "3"], 5, [1, 3], [1, 3], ["--algo-cfg.no-symmetry"]),
        (["1", "3", "--train-num-steps-per-world"], 5, [1, 3], [1, 3], []),
    ],
)
def test_sweep_command_frame_reaches_the_run_and_its_probes(tmp_path, capsys, counts, num_steps, choices, key,
                                                            symmetry):  # fmt: skip
    """--command-frame base --heading-stiffness 0.5 trains and probes in the base frame with the heading hold,
    --train-num-steps 1 trains on single steps (1 3: one or three risers, drawn at each reset, or kept per world
    with --train-num-steps-per-world), with the seed's
    symmetry loss unless --algo-cfg.no-symmetry; the other frame without them measures again (its probes
    observe the command differently), while the finished training stays; the results of a sweep without the
    heading hold or the training riser count carry no key of them."""
    argv = ["reproduce", "prior-knowledge", "--root", str(tmp_path), "--px", "0.75", *SWEEP_FAST, *TINY]
    flags = ["--command-frame", "base", "--heading-stiffness", "0.5", "--train-num-steps", *counts, *symmetry]
    assert main([*argv, *flags]) == 0
    run = json.loads((tmp_path / "px0.75" / "config.json").read_text())
    assert run["train"]["algo_cfg"]["symmetry"] == (not symmetry)  # on unless --algo-cfg.no-symmetry
    assert run["env"]["commands"]["frame"] == "base"
    assert run["env"]["commands"]["heading_stiffness"] == 0.5
    # one riser at the fewest, and a landing that still lasts a 20 s episode at 1.5 m/s: 30 m - 1.5 m to the
    # riser + 1 m
    terrain = run["env"]["terrain"]
    assert (terrain["num_steps"], terrain["num_steps_choices"], terrain["top_length"]) == (num_steps, choices, 29.5)
    per_world = "--train-num-steps-per-world" in counts
    assert terrain["num_steps_per_world"] == per_world
    low_rung = "--train-riser-range" in counts  # the curriculum from 2 cm, in the run and in its results' key
    assert terrain["riser_range"] == ([0.02, 0.3] if low_rung else [0.05, 0.3])
    measured = json.loads((tmp_path / "report" / "px0.75.json").read_text())
    assert measured.get("train_riser_range") == ([0.02, 0.3] if low_rung else None)
    assert (measured["command_frame"], measured["heading_stiffness"]) == ("base", 0.5)
    assert measured["train_num_steps"] == key
    assert measured.get("train_num_steps_per_world", False) == per_world  # keyed only when on
    # keyed by the top landing it ran on (0.2 s episodes: the 2 m minimum), so one of the old landing is stale
    cot = json.loads((tmp_path / "report" / "px0.75_cot.json").read_text())
    assert measured["top_length"] == cot["top_length"] == 2.0
    capsys.readouterr()
    assert main([*argv, "--command-frame", "world"]) == 0
    statuses = _statuses(capsys.readouterr().out)
    assert statuses == {"train/px0.75": "skipped", "measure/px0.75": "ran", "cot/px0.75": "ran", "trace/px0.75": "ran"}
    measured = json.loads((tmp_path / "report" / "px0.75.json").read_text())
    assert measured["command_frame"] == "world" and "heading_stiffness" not in measured
    assert "train_num_steps" not in measured and "train_riser_range" not in measured


def test_sweep_jobs_trains_every_px_before_measuring(tmp_path, capsys):
    argv = ["reproduce", "prior-knowledge", "--root", str(tmp_path), "--cot-heights", "0.1", "--trace-height", "0.1"]
    assert main([*argv, "--grid-step", "0.45", *TINY, "--jobs", "2"]) == 0
    lines = [line.split()[1:3] for line in capsys.readouterr().out.splitlines() if line.startswith("stage ")]
    assert lines[:2] == [["train/px0:", "started"], ["train/px0.75:", "started"]]
    assert sorted(lines[2:4]) == [["train/px0.75:", "ran"], ["train/px0:", "ran"]]
    assert [name for name, _ in lines[4:]] == [
        f"{part}/px{p}:" for p in ("0", "0.75") for part in ("measure", "cot", "trace")
    ]
    rows = json.loads((tmp_path / "report" / "sweep.json").read_text())["results"]
    assert [r["px"] for r in rows] == [0.0, 0.75]


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["reproduce", "contact-guided", "--seeds", "0", "0"], "--seeds"),
        (["reproduce", "contact-guided", "--iterations", "0"], "--iterations"),
        (["sweep", "perception", "--px", "2.0"], "--px"),
        (["sweep", "perception", "--cot-heights", "0.6"], "--cot-heights"),
        (["reproduce", "prior-knowledge", "--trace-height", "0.01"], "--trace-height"),
        (["reproduce", "contact-guided", "--teacher-iterations", "0"], "--teacher-iterations"),
        (["reproduce", "contact-guided", "--jobs", "0"], "--jobs"),
        (["sweep", "perception", "--jobs", "0"], "--jobs"),
        (["reproduce", "prior-knowledge", "--heading-stiffness", "-1"], "--heading-stiffness"),
        (["sweep", "perception", "--train-num-steps", "0"], "--train-num-steps"),
        (["sweep", "perception", "--train-num-steps", "2", "2"], "--train-num-steps"),
        (
            ["sweep", "perception", "--train-num-steps", "1", "--train-num-steps-per-world"],
            "--train-num-steps-per-world",
        ),
        (["reproduce", "contact-guided", "--heading-stiffness", "nan"], "--heading-stiffness"),
        (["reproduce", "contact-guided", "--lane-lookahead", "2"], "--lane-lookahead"),
        (["reproduce", "contact-guided", "--heading-stiffness", "0.5", "--lane-lookahead", "inf"], "--lane-lookahead"),
        (["reproduce", "contact-guided", "--train-num-steps", "1", "0"], "--train-num-steps"),
        (["reproduce", "contact-guided", "--train-num-steps-per-world"], "--train-num-steps-per-world"),
        (["reproduce", "contact-guided", "--gate-tau-up", "-0.1", "1"], "--gate-tau-up"),
        (["reproduce", "contact-guided", "--gate-tau-down", "0.5", "0.5"], "--gate-tau-down"),
        (["sweep", "perception", "--train-riser-range", "0.01", "0.3"], "--train-riser-range"),
        (["reproduce", "contact-guided", "--train-riser-range", "0.2", "0.1"], "--train-riser-range"),
    ],
)
def test_bad_flag_exits_2_with_one_line(argv, flag, tmp_path, capsys):
    assert main([*argv, "--root", str(tmp_path), "--device", "cpu"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith(f"error: {flag} ")
    assert not list(tmp_path.iterdir())


def test_sweep_markdown_lists_probes_where_kept():
    """The probe section shows climbs and falls per probe; results stored before probe_results existed render
    as before (no section)."""
    from newton_stairs.experiments import format_sweep_markdown

    row = {"px": 0.0, "max_step_height": None, "threshold": 0.5, "episodes": 100, "search": "bisect", "cot": []}
    assert "probes in probing order" not in format_sweep_markdown([row])
    probe = {"riser_height": 0.05, "trials": 100, "successes": 9, "success_rate": 0.09, "climbed": 97, "falls": 90}
    md = format_sweep_markdown([row | {"probe_results": [probe | {"nonfinite": 1}]}])
    assert "| 0 | 0.050: 9 % (97 / 90 / 1) |" in md and "of 100 episodes" in md
