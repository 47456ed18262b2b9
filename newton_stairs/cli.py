"""The ``newton-stairs`` command line (tyro).

    newton-stairs demo                         # build the scene, short CPU rollout, print what happened
    newton-stairs train --task wheeled-stairs --algo teacher --preset cpu-smoke
    newton-stairs export runs/wheeled-stairs-teacher/teacher/seed0
    newton-stairs eval --checkpoint runs/wheeled-stairs/ppo/seed0/model_1499.pt --checkpoint runs/.../model_1499.pt
    newton-stairs reproduce contact-guided --iterations 1500 --seeds 0 1 2   # resumable: re-run to continue
    newton-stairs sweep perception --px 0 0.25 0.5 0.75 1.0 1.25          # max single step vs P_x
    newton-stairs assets check FILE...         # every problem of each USD file at once (exit 2) or a summary
    newton-stairs assets author all            # re-author every committed USD file under usd_assets/
    newton-stairs assets author wheeled-biped --out my.usda --robot.thigh-length 0.25
    newton-stairs assets author stairs --out s.usda --riser-height 0.18 --descent

Bad values give a one-line ``error: --flag ...`` on stderr and exit code 2.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path
from typing import Annotated, Literal

import tyro
from tyro.extras import SubcommandApp

from newton_stairs.authoring.robots import ROBOT_PRESETS, BipedParams, WheeledBipedParams
from newton_stairs.authoring.stairs import STAIRS_PRESETS, StairsParams
from newton_stairs.config import (
    REPO_ROOT,
    RISER_HEIGHT_RANGE,
    USD_ASSETS,
    AlgoCfg,
    AlgoName,
    ConfigError,
    TaskName,
    check,
    check_length,
)
from newton_stairs.demo import DEFAULT_POLICY
from newton_stairs.evaluation import EvalCfg

app = SubcommandApp()
assets_app = SubcommandApp()
author_app = SubcommandApp()
app.command(assets_app, name="assets", help="Check and author USD robots and stairs.")
assets_app.command(author_app, name="author", help="Author USD robots and stairs from parameters.")


@app.command(name="demo")
def demo(
    policy: str = DEFAULT_POLICY,
    riser_heights: tuple[float, ...] | None = None,
    episodes: int = 8,
    episode_length_s: float = 20.0,
    out: Path = REPO_ROOT / "runs" / "demo",
    usd: bool = True,
    device: str = "cpu",
    scripted: bool = False,
    num_worlds: int = 4,
    seconds: float = 4.0,
    speed: float = 0.6,
) -> int:
    """Evaluates a shipped policy on CPU at a few riser heights (table, eval.json/md/png) and writes a USD
    animation of one episode; --scripted runs the policy-free balance-controller rollout instead.

    Args:
        policy: A shipped policy under policies/ (see policies/README.md) or a path to a policy.pt that has
            its run's config.json beside it.
        riser_heights: Riser heights [m]; default: the policy's task (5/10/15 cm wheeled, 10/16/20 cm biped).
        episodes: Episodes per height.
        episode_length_s: Episode length [s] (the tasks' 20 s: the shipped policies take ~15 s to climb).
        out: Folder of eval.json, eval.md, eval.png, episode.usda and (wheeled biped) gates.json / gates.png.
        usd: Write the USD animation (episode.usda, Newton's USD viewer).
        device: Warp / torch device ("cpu", "cuda:0").
        scripted: The scripted wheel-balance rollout (no policy; the legs never lift).
        num_worlds: --scripted: parallel worlds; riser heights are assigned round-robin.
        seconds: --scripted: simulated time [s].
        speed: --scripted: commanded forward speed of the balance controller [m/s].
    """
    if scripted:
        from newton_stairs.demo import format_results, run_rollout

        heights = riser_heights if riser_heights is not None else (0.05, 0.10, 0.15, 0.20)
        results, timing = run_rollout(num_worlds, seconds, speed, heights, device=device)
        print(format_results(results, timing, speed))
        return 0
    from newton_stairs.demo import run_policy_demo

    check(episodes > 0, "episodes", f"must be > 0, got {episodes}")
    check(episode_length_s > 0, "episode_length_s", f"must be > 0, got {episode_length_s}")
    files = run_policy_demo(policy, riser_heights, episodes, episode_length_s, out, usd, device=device)
    print(files[1].read_text())  # eval.md
    print("wrote " + ", ".join(str(f) for f in files))
    return 0


DEFAULT_ALGO = AlgoCfg()
BIPED_ALGO = AlgoCfg(symmetry=True)
"""The biped pipelines' PPO: with the prior-knowledge seed's mirror loss (eq. 9)."""

_ARGV: list[str] = []
"""This invocation's arguments (``train --distributed`` relaunches them under torchrun)."""

PRESETS = {
    "gpu": {"num_envs": 4096, "max_iterations": 1500},
    "cpu-smoke": {"num_envs": 8, "max_iterations": 2},
}
"""Training presets: a full GPU run, and a CPU smoke run of a couple of iterations."""


@app.command(name="train")
def train_cmd(
    task: TaskName = "wheeled-stairs",
    algo: AlgoName = "ppo",
    preset: Literal["gpu", "cpu-smoke"] = "gpu",
    num_envs: int | None = None,
    max_iterations: int | None = None,
    seed: int = 0,
    device: str = "auto",
    teacher_checkpoint: Path | None = None,
    run_dir: Path | None = None,
    save_interval: int = 100,
    algo_cfg: AlgoCfg = DEFAULT_ALGO,
    distributed: bool = False,
    nproc_per_node: int | None = None,
    command_frame: Literal["base", "world"] | None = None,
    heading_stiffness: float | None = None,
    lane_lookahead: float | None = None,
    train_num_steps: tuple[int, ...] | None = None,
    train_num_steps_per_world: bool = False,
    train_riser_range: tuple[float, float] | None = None,
    gate_tau_up: tuple[float, float] | None = None,
    gate_tau_down: tuple[float, float] | None = None,
) -> int:
    """Trains a policy with rsl-rl (PPO, the wheels-held teacher, uniform or contact-gated PPO-BC).

    Multi-GPU: --distributed relaunches this command under torchrun with one process per GPU (or run it
    under ``torchrun --nproc-per-node N -m newton_stairs train ...`` yourself): each process simulates
    --num-envs worlds on cuda:<LOCAL_RANK> with its own seed, gradients are all-reduced (NCCL; gloo on
    CPU), and only rank 0 logs and saves.

    Args:
        task: Task to train (the teacher algo trains wheeled-stairs-teacher).
        algo: ppo | teacher | ppo-bc | gated-ppo-bc.
        preset: Sizes for a full GPU run or a CPU smoke run; --num-envs / --max-iterations override them.
        num_envs: Parallel worlds.
        max_iterations: Total PPO iterations of the run (a resumed run continues up to this count).
        seed: Seed of the env and torch.
        device: "auto" (cuda:0 if present, else cpu), "cpu" or "cuda:N".
        teacher_checkpoint: Frozen teacher checkpoint (model_<it>.pt of a teacher run) for ppo-bc / gated-ppo-bc.
        run_dir: Run folder; default runs/<task>/<algo>/seed<seed>. A folder with checkpoints is resumed.
        save_interval: Iterations between checkpoints.
        distributed: Relaunch under torchrun (one process per GPU, or --nproc-per-node).
        nproc_per_node: Processes of --distributed; default: the visible GPUs.
        command_frame: Frame of the velocity command: world (the stairs' +x) or base; default the task's
            (world). base continues a run trained before the world frame existed in its frame.
        heading_stiffness: Heading hold [1/s]: each control step the yaw-rate command becomes clip(k * heading
            error to the stairs' +x, +-1 rad/s) (legged_gym uses 0.5); default the task's (0: off).
        lane_lookahead: Lane keeping [m]: the heading hold steers toward the stairs' centreline this far ahead,
            as eval --lane-lookahead does; needs --heading-stiffness > 0; default the task's (0: off).
        train_num_steps: Risers of the training staircase; default the task's 5. 1 trains on single steps;
            several counts (1 2 5) are drawn anew at each world's reset.
        train_num_steps_per_world: With several --train-num-steps: each world keeps one count for the whole run
            (world index mod the number of counts), so the terrain curriculum moves each count's worlds on
            their own.
        train_riser_range: Lowest and highest riser of the training terrain's curriculum, LOW HIGH [m]; default
            the task's (wheeled 0.05 0.20, biped 0.05 0.30). A low first rung (0.02) starts the curriculum under
            a blind robot's foot clearance. Evaluations keep their own heights.
        gate_tau_up: Ramp of gate_up (eq. 4) on a wheel's horizontal contact force, LOW HIGH in robot weights
            m g per wheel; default the task's (0.3 1.0). The gates weight gated-ppo-bc's BC loss (eq. 6).
        gate_tau_down: Ramp of gate_down (eq. 5) on a wheel's vertical contact force, LOW HIGH [m g per wheel];
            default the task's (0.6 1.5: a wheel rolling on the flat carries about 0.5, so there w = 1).
    """
    from newton_stairs.experiments import (
        check_gates,
        check_training_variant,
        with_commands,
        with_gates,
        with_training_stairs,
    )
    from newton_stairs.runner import TrainCfg, distributed_context, env_cfg_for, train

    if distributed and distributed_context() is None:
        return _torchrun(nproc_per_node)

    sizes = PRESETS[preset] | {
        k: v for k, v in {"num_envs": num_envs, "max_iterations": max_iterations}.items() if v is not None
    }
    cfg = TrainCfg(
        task=task,
        algo=algo,
        seed=seed,
        device=device,
        teacher_checkpoint=teacher_checkpoint,
        run_dir=run_dir,
        save_interval=save_interval,
        algo_cfg=algo_cfg,
        **sizes,
    )
    # the task's preset (what train() builds itself), changed only where a training-variant flag is given
    env_cfg = env_cfg_for(cfg)
    frame = env_cfg.commands.frame if command_frame is None else command_frame
    stiffness = env_cfg.commands.heading_stiffness if heading_stiffness is None else heading_stiffness
    lane = env_cfg.commands.lane_lookahead if lane_lookahead is None else lane_lookahead
    check_training_variant(frame, stiffness, train_num_steps, train_num_steps_per_world, train_riser_range, lane)
    check_gates(gate_tau_up, gate_tau_down)
    gated = "gate_tau_up" if gate_tau_up else "gate_tau_down" if gate_tau_down else None
    check(gated is None or task != "biped-stairs", str(gated), "needs a wheeled task")
    env_cfg = with_commands(env_cfg, frame, stiffness, lane)
    env_cfg = with_training_stairs(env_cfg, train_num_steps, train_num_steps_per_world, train_riser_range)
    run = train(cfg, env_cfg=with_gates(env_cfg, gate_tau_up, gate_tau_down))
    print(f"run folder: {run}")
    return 0


def _torchrun(nproc_per_node: int | None) -> int:
    """Re-runs this ``train`` command line (without --distributed) under torch.distributed.run on one node."""
    import os
    import subprocess

    import torch

    count = nproc_per_node if nproc_per_node is not None else torch.cuda.device_count()
    check(count >= 1, "nproc_per_node", "is needed: no GPU is visible (e.g. --nproc-per-node 2 --device cpu)")
    args = [a for a in _ARGV if a != "--distributed"]
    launch = [sys.executable, "-m", "torch.distributed.run", "--standalone", f"--nproc-per-node={count}"]
    env = {"NCCL_NVLS_ENABLE": "0"} | dict(os.environ)  # NVLink multicast off unless the user sets it
    return subprocess.run([*launch, "-m", "newton_stairs", *args], env=env).returncode


@app.command(name="export")
def export_cmd(run_dir: tyro.conf.Positional[Path], checkpoint: Path | None = None, out: Path | None = None) -> int:
    """Exports a run's actor to TorchScript (policy.pt) and ONNX (policy.onnx).

    Args:
        run_dir: A training run folder (holds config.json and model_<it>.pt).
        checkpoint: Checkpoint to export; default: the run's newest.
        out: Output folder; default: <run_dir>/exported.
    """
    from newton_stairs.runner import export_policy

    files = export_policy(run_dir, checkpoint, out)
    for path in files:
        print(f"wrote {path}")
    return 0


DEFAULT_EVAL = EvalCfg()


@app.command(name="play")
def play_cmd(
    checkpoint: Path,
    task: TaskName | None = None,
    riser_height: float = 0.10,
    seconds: float = 20.0,
    out: Path = REPO_ROOT / "runs" / "play" / "episode.usda",
    seed: int = 0,
    device: str = "cpu",
) -> int:
    """Records one episode of a policy on stairs as a USD animation (Newton's USD viewer).

    Args:
        checkpoint: A run's model_<it>.pt, an exported or shipped policy.pt (beside its config.json), or a
            TorchScript policy with --task.
        task: The task of a TorchScript policy outside a run folder.
        riser_height: Riser height of the staircase [m].
        seconds: Episode length [s] (the recording stops earlier if the robot falls).
        out: The USD file to write (.usda or .usd).
        seed: Env seed (spawn noise and command).
        device: Warp / torch device.
    """
    from newton_stairs.demo import record_usd
    from newton_stairs.evaluation import checkpoint_spec

    check_length(riser_height, RISER_HEIGHT_RANGE, "riser_height")
    check(seconds > 0, "seconds", f"must be > 0, got {seconds}")
    check(Path(out).suffix in (".usda", ".usd"), "out", f"must end in .usda or .usd, got {out}")
    episode = record_usd(checkpoint_spec(checkpoint, task=task), riser_height, out, seconds, seed, device)
    ending = "climbed" if episode["climbed"] else "fell" if episode["fell"] else "did not climb"
    print(f"wrote {episode['usd']}: {episode['frames']} frames at {episode['fps']} fps, {ending}")
    return 0


@app.command(name="eval")
def eval_cmd(
    checkpoint: Annotated[tuple[Path, ...], tyro.conf.UseAppendAction],
    policy_name: Annotated[tuple[str, ...], tyro.conf.UseAppendAction] = (),
    task: TaskName | None = None,
    riser_heights: tuple[float, ...] = DEFAULT_EVAL.riser_heights,
    episodes: int | None = None,
    device: str = "auto",
    out: Path = REPO_ROOT / "results" / "eval",
    seed: int = DEFAULT_EVAL.seed,
    tread_depth: float = DEFAULT_EVAL.tread_depth,
    num_steps: int | None = DEFAULT_EVAL.num_steps,
    lin_vel_x_range: tuple[float, float] | None = DEFAULT_EVAL.lin_vel_x_range,
    episode_length_s: float | None = DEFAULT_EVAL.episode_length_s,
    max_envs: int = DEFAULT_EVAL.max_envs,
    wall_height: float | None = DEFAULT_EVAL.wall_height,
    top_length: float | None = DEFAULT_EVAL.top_length,
    lane_lookahead: float | None = DEFAULT_EVAL.lane_lookahead,
    sample_actions: bool = DEFAULT_EVAL.sample_actions,
    gate_trace_height: float | None = None,
) -> int:
    """Evaluates policies at fixed riser heights: success rate with a Wilson 95 % interval, falls, time to climb.

    Writes eval.json, eval.md and eval.png into --out. Success: climbed onto the top landing (base past the
    last riser, every wheel or foot on the landing) and no fall until the episode's time-out (contact-guided
    seed). With --gate-trace-height also gates.json and gates.png.

    Args:
        checkpoint: Policy file, repeatable: rsl-rl model_<it>.pt of a run folder or exported TorchScript policy.pt.
        policy_name: Name per --checkpoint, repeatable; default: <algo>/<run folder>[/model_<it>].
        task: Task of a TorchScript policy outside a run folder; run checkpoints use their run's task.
        riser_heights: Riser heights [m].
        episodes: Episodes per height and policy; default 1000 on a GPU, 8 on the CPU.
        device: "auto" (cuda:0 if present, else cpu), "cpu" or "cuda:N".
        out: Output folder.
        seed: Env seed (spawn noise, commands); the same for every policy.
        tread_depth: Tread of every evaluated staircase [m].
        num_steps: Risers per staircase; default: the task's; 1 = single step.
        lin_vel_x_range: Forward speed commands [m/s]; default: the task's forward range.
        episode_length_s: Episode length [s]; default: the task's.
        max_envs: Parallel worlds at most.
        wall_height: Side walls above the landing [m]; default: the task's (0.5); 0 opens the sides.
        top_length: Top landing depth [m]; default: long enough to walk on at the fastest command until the
            episode ends; 2.0: the landing of evaluations before it, which ended in a drop.
        lane_lookahead: Lane keeping [m]: the heading hold steers back toward the stairs' centreline at this
            distance ahead, as an operator would; default: the task's (0, off); needs a task with a heading hold.
        sample_actions: Sample each action from the policy's Gaussian (its learned std, as in training) instead
            of acting with its mean; rsl-rl checkpoints only (a TorchScript export holds only the mean).
        gate_trace_height: Riser height [m] of one more episode per policy, recorded per control step: wheel
            contact forces, contact gates and BC weight w (gates.json, gates.png; the contact-guided seed's
            fig. 3). Wheeled-stairs policies only.
    """
    from newton_stairs.evaluation import (
        checkpoint_spec,
        evaluate_policies,
        format_markdown,
        is_torchscript,
        write_gate_trace,
        write_report,
    )
    from newton_stairs.runner import resolve_device

    check(len(checkpoint) > 0, "checkpoint", "is required (repeat it for several policies)")
    check(
        len(policy_name) in (0, len(checkpoint)),
        "policy_name",
        f"needs one name per --checkpoint ({len(checkpoint)}), got {len(policy_name)}",
    )
    cfg = EvalCfg(
        riser_heights=riser_heights,
        episodes=episodes if episodes is not None else DEFAULT_EVAL.episodes,
        seed=seed,
        tread_depth=tread_depth,
        num_steps=num_steps,
        lin_vel_x_range=lin_vel_x_range,
        episode_length_s=episode_length_s,
        max_envs=max_envs,
        wall_height=wall_height,
        top_length=top_length,
        lane_lookahead=lane_lookahead,
        sample_actions=sample_actions,
    )
    names = policy_name or (None,) * len(checkpoint)
    specs = [checkpoint_spec(path, name, task) for path, name in zip(checkpoint, names, strict=True)]
    unique = [s.name for s in specs]
    check(len(set(unique)) == len(unique), "policy_name", f"names must be unique, got {', '.join(unique)}")
    scripted = [s.name for s in specs if sample_actions and is_torchscript(s.checkpoint)]
    check(not scripted, "sample_actions", f"needs rsl-rl checkpoints (model_<it>.pt); a TorchScript export holds "
          f"only the policy's mean: {', '.join(scripted)}")  # fmt: skip
    if gate_trace_height is not None:
        check_length(gate_trace_height, RISER_HEIGHT_RANGE, "gate_trace_height")
        legged = [s.name for s in specs if s.task_cfg.robot.kind != "wheeled_biped"]
        check(not legged, "gate_trace_height", f"needs wheeled-stairs policies (no wheels: {', '.join(legged)})")
    device = resolve_device(device)  # after the checks: probing CUDA may print a warning
    if episodes is None and not device.startswith("cuda"):
        cfg = dataclasses.replace(cfg, episodes=8)
    results = evaluate_policies(specs, cfg, device, progress=print)
    print(format_markdown(results))
    files = write_report(results, out)
    if gate_trace_height is not None:
        files += write_gate_trace(specs, gate_trace_height, out, episode_length_s, seed, device)
    for path in files:
        print(f"wrote {path}")
    return 0


@assets_app.command(name="check")
def assets_check(
    files: tyro.conf.Positional[tuple[Path, ...]],
    kind: Literal["wheeled_biped", "biped", "stairs"] | None = None,
) -> int:
    """Checks USD files; prints every problem at once (exit 2) or a one-line summary per file (exit 0).

    Args:
        files: USD files to check.
        kind: What the files hold, when their default prim does not say (customData newton_stairs:kind).
    """
    from newton_stairs.assets import check_file

    failed = False
    for path in files:
        report = check_file(path, kind)
        if report.ok:
            print(f"ok {path}: {report.summary}")
        else:
            failed = True
            print(f"{path}: {len(report.problems)} problem(s)", file=sys.stderr)
            for problem in report.problems:
                print(f"  - {problem}", file=sys.stderr)
    return 2 if failed else 0


def _author_robot(params, out: Path) -> int:
    from newton_stairs.assets import check_file
    from newton_stairs.authoring.robots import author_robot

    author_robot(params, out)
    report = check_file(out)
    if not report.ok:
        print(f"wrote {out}, which has {len(report.problems)} problem(s):", file=sys.stderr)
        for problem in report.problems:
            print(f"  - {problem}", file=sys.stderr)
        return 2
    print(f"wrote {out}: {report.summary}")
    return 0


@author_app.command(name="wheeled-biped")
def author_wheeled_biped(
    robot: WheeledBipedParams, out: Path = USD_ASSETS / "wheeled_biped" / "wheeled_biped.usda"
) -> int:
    """Authors the 2-wheel-2-leg biped (8 DoF) from parameters, then checks the file."""
    return _author_robot(robot, out)


@author_app.command(name="biped")
def author_biped(robot: BipedParams, out: Path = USD_ASSETS / "biped" / "biped.usda") -> int:
    """Authors the legged biped (10 DoF) from parameters, then checks the file."""
    return _author_robot(robot, out)


@author_app.command(name="stairs")
def author_stairs_cmd(
    params: Annotated[StairsParams, tyro.conf.OmitArgPrefixes], out: Path = USD_ASSETS / "stairs" / "stairs.usda"
) -> int:
    """Authors a staircase (or a single step with --num-steps 1) from parameters."""
    from newton_stairs.authoring.stairs import author_stairs

    author_stairs(params, out)
    print(f"wrote {out}")
    return 0


@author_app.command(name="all")
def author_all(root: Path = USD_ASSETS) -> int:
    """Re-authors every committed robot and stairs file under ``root`` from its preset."""
    from newton_stairs.authoring.robots import author_robot
    from newton_stairs.authoring.stairs import author_stairs

    for rel, params in ROBOT_PRESETS.items():
        author_robot(params, root / rel)
        print(f"wrote {root / rel}")
    for rel, params in STAIRS_PRESETS.items():
        author_stairs(params, root / rel)
        print(f"wrote {root / rel}")
    return 0


reproduce_app = SubcommandApp()
sweep_app = SubcommandApp()
app.command(reproduce_app, name="reproduce", help="Resumable pipelines that reproduce a seed's experiment.")
app.command(sweep_app, name="sweep", help="Resumable parameter sweeps.")


def _sizes(iterations: int | None, num_envs: int | None, device: str) -> tuple[int, int]:
    """--iterations / --num-envs, defaulting to the gpu preset on a GPU and the cpu-smoke preset on the CPU."""
    from newton_stairs.runner import resolve_device

    preset = PRESETS["gpu" if resolve_device(device).startswith("cuda") else "cpu-smoke"]
    return (
        iterations if iterations is not None else preset["max_iterations"],
        num_envs if num_envs is not None else preset["num_envs"],
    )


@reproduce_app.command(name="contact-guided")
def reproduce_contact_guided_cmd(
    iterations: int | None = None,
    minutes: float | None = None,
    seeds: tuple[int, ...] = (0, 1, 2),
    num_envs: int | None = None,
    device: str = "auto",
    root: Path = REPO_ROOT / "runs" / "reproduce" / "contact-guided",
    episodes: int | None = None,
    riser_heights: tuple[float, ...] = DEFAULT_EVAL.riser_heights,
    episode_length_s: float | None = DEFAULT_EVAL.episode_length_s,
    max_envs: int = DEFAULT_EVAL.max_envs,
    teacher_seed: int = 0,
    teacher_iterations: int | None = None,
    save_interval: int = 100,
    jobs: int = 1,
    command_frame: Literal["base", "world"] = "world",
    heading_stiffness: float = 0.0,
    lane_lookahead: float = 0.0,
    train_num_steps: tuple[int, ...] | None = None,
    train_num_steps_per_world: bool = False,
    train_riser_range: tuple[float, float] | None = None,
    gate_tau_up: tuple[float, float] | None = None,
    gate_tau_down: tuple[float, float] | None = None,
    algo_cfg: AlgoCfg = DEFAULT_ALGO,
) -> int:
    """Teacher -> ppo, ppo-bc, gated-ppo-bc students per seed -> eval of the students into <root>/eval.

    Re-running skips finished stages and resumes an unfinished run; one status line per stage. Exit 3 when
    --minutes deferred stages (run again to continue).

    Args:
        iterations: Iterations of every training stage; default 1500 on a GPU, 2 on the CPU.
        minutes: Wall budget of this invocation; no stage starts once it is spent (a started one finishes).
        seeds: Student seeds.
        num_envs: Parallel worlds of training; default 4096 on a GPU, 8 on the CPU.
        device: "auto" (cuda:0 if present, else cpu), "cpu" or "cuda:N".
        root: Pipeline folder: teacher/, <algo>/seed<s>/, eval/.
        episodes: Evaluation episodes per height and policy; default 1000 on a GPU, 8 on the CPU.
        riser_heights: Evaluated riser heights [m].
        episode_length_s: Evaluation episode length [s]; default: the task's.
        max_envs: Parallel worlds of the evaluation at most.
        teacher_seed: Seed of the teacher run.
        teacher_iterations: Iterations of the teacher stage; default: --iterations.
        save_interval: Iterations between checkpoints.
        jobs: Training runs at once, each its own process on the device (output in <run>/stage.log): the PPO
            students beside the teacher, the BC students once it is final. 1: one after the other.
        command_frame: Frame of the velocity command every training run tracks: world (the stairs' +x) or base,
            to continue a run trained before the world frame existed (the 12-16b teacher) in its frame.
        heading_stiffness: Heading hold [1/s] of every training run: each control step the yaw-rate command
            becomes clip(k * heading error to the stairs' +x, +-1 rad/s) (legged_gym uses 0.5); 0: off.
        lane_lookahead: Lane keeping [m] of every training run: the heading hold steers toward the stairs'
            centreline this far ahead; needs --heading-stiffness > 0; 0: off. The evaluation keeps it (the
            runs' config.json); eval --lane-lookahead 0 measures without it.
        train_num_steps: Risers of every training staircase, teacher and students alike; default the preset's 5.
            Several counts (1 2 5) are drawn anew at each world's reset. The evaluation keeps five risers.
        train_num_steps_per_world: With several --train-num-steps: each world keeps one count for the whole run
            (world index mod the number of counts), so the terrain curriculum moves each count's worlds on
            their own.
        train_riser_range: Lowest and highest riser of every training run's curriculum, teacher and students
            alike, LOW HIGH [m]; default the preset's 0.05 0.20. The evaluation keeps its own heights.
        gate_tau_up: Ramp of gate_up (eq. 4) in the students' runs, LOW HIGH [m g per wheel]; default the
            preset's (0.3 1.0).
        gate_tau_down: Ramp of gate_down (eq. 5) in the students' runs, LOW HIGH [m g per wheel]; default the
            preset's (0.6 1.5). The teacher keeps the preset's ramps: it has no BC loss.
    """
    from newton_stairs.experiments import ReproduceCfg, reproduce_contact_guided

    iterations, num_envs = _sizes(iterations, num_envs, device)
    eval_cfg = _eval_cfg(device, episodes, episode_length_s, max_envs, riser_heights=riser_heights)
    cfg = ReproduceCfg(
        root=root,
        seeds=seeds,
        iterations=iterations,
        minutes=minutes,
        num_envs=num_envs,
        device=device,
        teacher_seed=teacher_seed,
        teacher_iterations=teacher_iterations,
        save_interval=save_interval,
        algo_cfg=algo_cfg,
        eval=eval_cfg,
        jobs=jobs,
        command_frame=command_frame,
        heading_stiffness=heading_stiffness,
        lane_lookahead=lane_lookahead,
        train_num_steps=train_num_steps,
        train_num_steps_per_world=train_num_steps_per_world,
        train_riser_range=train_riser_range,
        gate_tau_up=gate_tau_up,
        gate_tau_down=gate_tau_down,
    )
    return reproduce_contact_guided(cfg)


def _default_episodes(device: str) -> int:
    from newton_stairs.runner import resolve_device

    return DEFAULT_EVAL.episodes if resolve_device(device).startswith("cuda") else 8


def _eval_cfg(device: str, episodes: int | None, episode_length_s: float | None, max_envs: int, **fields) -> EvalCfg:
    """The pipelines' EvalCfg: ``episodes`` None takes the device's default."""
    episodes = episodes if episodes is not None else _default_episodes(device)
    return EvalCfg(episodes=episodes, episode_length_s=episode_length_s, max_envs=max_envs, **fields)


def _sweep(
    root: Path,
    px: tuple[float, ...],
    iterations: int | None,
    minutes: float | None,
    seed: int,
    episodes: int | None,
    num_envs: int | None,
    device: str,
    episode_length_s: float | None,
    max_envs: int,
    search: str,
    grid_step: float,
    tolerance: float,
    threshold: float,
    cot_heights: tuple[float, ...],
    trace_height: float,
    save_interval: int,
    jobs: int,
    command_frame: str,
    heading_stiffness: float,
    train_num_steps: tuple[int, ...] | None,
    train_num_steps_per_world: bool,
    train_riser_range: tuple[float, float] | None,
    algo_cfg: AlgoCfg,
) -> int:
    from newton_stairs.experiments import SweepCfg, sweep_perception

    iterations, num_envs = _sizes(iterations, num_envs, device)
    eval_cfg = _eval_cfg(device, episodes, episode_length_s, max_envs)
    cfg = SweepCfg(
        root=root,
        px=px,
        iterations=iterations,
        minutes=minutes,
        seed=seed,
        num_envs=num_envs,
        device=device,
        save_interval=save_interval,
        algo_cfg=algo_cfg,
        eval=eval_cfg,
        search=search,
        grid_step=grid_step,
        tolerance=tolerance,
        threshold=threshold,
        cot_heights=cot_heights,
        trace_height=trace_height,
        jobs=jobs,
        command_frame=command_frame,
        heading_stiffness=heading_stiffness,
        train_num_steps=train_num_steps,
        train_num_steps_per_world=train_num_steps_per_world,
        train_riser_range=train_riser_range,
    )
    return sweep_perception(cfg)


_SWEEP_ARGS = """
    Args:
        px: Height-scan lengths P_x [m], each in [0, 1.25].
        iterations: Training iterations per P_x; default 1500 on a GPU, 2 on the CPU.
        minutes: Wall budget of this invocation; no stage starts once it is spent (a started one finishes).
        seed: Training seed.
        episodes: Episodes per probed height; default 1000 on a GPU, 8 on the CPU.
        root: Sweep folder: px<P_x>/ run folders and report/.
        num_envs: Parallel worlds of training; default 4096 on a GPU, 8 on the CPU.
        device: "auto" (cuda:0 if present, else cpu), "cpu" or "cuda:N".
        episode_length_s: Probe episode length [s]; default: the task's.
        max_envs: Parallel worlds of a probe at most.
        search: grid (every grid-step height of 0.05-0.50 m in one pass) or bisect.
        grid_step: Height step of the grid search [m].
        tolerance: Bisection stops when [pass, fail] is at most this wide [m].
        threshold: Success rate a height must reach to count as climbed.
        cot_heights: Riser heights of the cost-of-transport measurement on stairs [m] (fig. 6).
        trace_height: Riser height of the joint trace through the walk-to-stairs transition [m] (fig. 4).
        save_interval: Iterations between checkpoints.
        jobs: Training runs at once, each its own process on the device (output in <run>/stage.log), all of
            them before the measurements. 1: one P_x after the other.
        command_frame: Frame of the velocity command the biped tracks, in training and in every probe: world
            (the stairs' +x) or base, to continue a run trained before the world frame existed in its frame.
        heading_stiffness: Heading hold [1/s], in training and in every probe: each control step the yaw-rate
            command becomes clip(k * heading error to the stairs' +x, +-1 rad/s) (legged_gym uses 0.5); 0: off.
        train_num_steps: Risers of each training staircase; default the preset's 5. 1 trains on single steps,
            the layout of the max-step measurement (the cost of transport and the trace keep 5 risers); several
            counts (1 2 5) are drawn anew at each world's reset.
        train_num_steps_per_world: With several --train-num-steps: each world keeps one count for the whole run
            (world index mod the number of counts), so the terrain curriculum moves each count's worlds on
            their own.
        train_riser_range: Lowest and highest riser of the training terrain's curriculum, LOW HIGH [m]; default
            the preset's 0.05 0.30. A low first rung (0.02) starts the curriculum under the blind biped's foot
            clearance. The probes keep their own heights.
        algo_cfg: PPO settings of the training runs; the seed's symmetry (mirror) loss is on
            (--algo-cfg.no-symmetry turns it off).
"""


@sweep_app.command(name="perception")
def sweep_perception_cmd(
    px: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25),
    iterations: int | None = None,
    minutes: float | None = None,
    seed: int = 0,
    episodes: int | None = None,
    root: Path = REPO_ROOT / "runs" / "sweep" / "perception",
    num_envs: int | None = None,
    device: str = "auto",
    episode_length_s: float | None = DEFAULT_EVAL.episode_length_s,
    max_envs: int = DEFAULT_EVAL.max_envs,
    search: Literal["grid", "bisect"] = "grid",
    grid_step: float = 0.05,
    tolerance: float = 0.01,
    threshold: float = 0.5,
    cot_heights: tuple[float, ...] = (0.10, 0.16, 0.20),
    trace_height: float = 0.10,
    save_interval: int = 100,
    jobs: int = 1,
    command_frame: Literal["base", "world"] = "world",
    heading_stiffness: float = 0.0,
    train_num_steps: tuple[int, ...] | None = None,
    train_num_steps_per_world: bool = False,
    train_riser_range: tuple[float, float] | None = None,
    algo_cfg: AlgoCfg = BIPED_ALGO,
) -> int:
    """Per height-scan length P_x: trains biped-stairs (PPO), then its max single step, cost of transport and
    a joint trace.

    Writes <root>/report/: px<P_x>.json, px<P_x>_cot.json, px<P_x>_trace.json, sweep.json, sweep.md,
    sweep.png (max step and COT vs P_x) and trace.png. Re-running skips finished stages; exit 3 when
    --minutes deferred stages.
    """
    return _sweep(**{k: v for k, v in locals().items()})


@reproduce_app.command(name="prior-knowledge")
def reproduce_prior_knowledge_cmd(
    px: tuple[float, ...] = (0.0, 0.75),
    iterations: int | None = None,
    minutes: float | None = None,
    seed: int = 0,
    episodes: int | None = None,
    root: Path = REPO_ROOT / "runs" / "reproduce" / "prior-knowledge",
    num_envs: int | None = None,
    device: str = "auto",
    episode_length_s: float | None = DEFAULT_EVAL.episode_length_s,
    max_envs: int = DEFAULT_EVAL.max_envs,
    search: Literal["grid", "bisect"] = "grid",
    grid_step: float = 0.05,
    tolerance: float = 0.01,
    threshold: float = 0.5,
    cot_heights: tuple[float, ...] = (0.10, 0.16, 0.20),
    trace_height: float = 0.10,
    save_interval: int = 100,
    jobs: int = 1,
    command_frame: Literal["base", "world"] = "world",
    heading_stiffness: float = 0.0,
    train_num_steps: tuple[int, ...] | None = None,
    train_num_steps_per_world: bool = False,
    train_riser_range: tuple[float, float] | None = None,
    algo_cfg: AlgoCfg = BIPED_ALGO,
) -> int:
    """The prior-knowledge seed's comparison: the biped without the height scan (P_x = 0) and with the
    seed's best scan (P_x = 0.75 m), each trained, then max single step, cost of transport, joint trace.

    The perception sweep restricted to its two headline P_x (``sweep perception`` runs all six); the same
    report files under <root>/report/. Re-running skips finished stages; exit 3 when --minutes deferred
    stages.
    """
    return _sweep(**{k: v for k, v in locals().items()})


sweep_perception_cmd.__doc__ += _SWEEP_ARGS
reproduce_prior_knowledge_cmd.__doc__ += _SWEEP_ARGS


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``newton-stairs`` console script; returns the exit code."""
    import warp as wp

    wp.config.log_level = wp.LOG_WARNING  # no banner or compile log on stdout: the output is the report
    _ARGV[:] = list(sys.argv[1:] if argv is None else argv)
    try:
        code = app.cli(prog="newton-stairs", args=argv)
    except ConfigError as err:
        print(f"error: --{err.field.replace('_', '-')} {err.message}", file=sys.stderr)
        return 2
    return int(code or 0)


if __name__ == "__main__":
    sys.exit(main())
