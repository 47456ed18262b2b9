"""Resumable experiment pipelines: one command per seed's experiment, re-run to continue.

``newton-stairs reproduce contact-guided`` trains the wheels-held teacher, then per seed the ppo, ppo-bc
and gated-ppo-bc students (with the teacher's final checkpoint), then evaluates the students at the
given riser heights into ``<root>/eval`` (eval.json, eval.md, eval.png).

``newton-stairs sweep perception`` (all six P_x) and ``reproduce prior-knowledge`` (P_x 0 and 0.75 m) train
one biped-stairs policy per height-scan length P_x, then measure into ``<root>/report`` its largest single
step (``px<P_x>.json``: a grid of single steps in one pass, or a bisection with
:func:`~newton_stairs.evaluation.max_step_height`), its cost of transport on stairs (``px<P_x>_cot.json``)
and a joint trace through the walk-to-stairs transition (``px<P_x>_trace.json``), and write
``sweep.json``, ``sweep.md``, ``sweep.png`` (figs. 3 and 6 of the prior-knowledge seed) and ``trace.png``
(fig. 4).

Skip / resume rules, per stage (each prints one status line with its wall time):

- a training stage is *finished* when its run folder's newest checkpoint stores ``iter >= iterations - 1``
  (``skipped``); a run folder with an older checkpoint is continued by the runner's resume (``resumed``);
  an empty one is trained from scratch (``ran``);
- the evaluation stage is finished when ``<root>/eval/eval.json`` lists exactly the checkpoints, heights
  and episodes it would evaluate; a P_x measurement (max step, COT, trace) is finished when its JSON names
  the same checkpoint and settings (:func:`cached_stage`). Retraining a run further therefore re-runs what
  depends on it.

``--minutes`` is a wall budget for the whole invocation: a stage that would start after the budget is
spent is not started (``deferred``), the command exits 3, and the next invocation continues from there. A
stage that has started is never cut short, so keep ``--iterations`` small enough for one stage to fit.

``--jobs N`` trains up to N runs at once, each in its own process on the same device (its console output
goes to ``<run>/stage.log``): the PPO students next to the teacher, then the BC students once the teacher
is final; every P_x run of a sweep before the measurements. One GPU at 4096 worlds is mostly idle while a
learner launches its small kernels (docs/performance.md), so a few runs at once share it well. On a CPU
device the processes share the cores out (:func:`process_threads`) instead of each taking all of them.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import signal
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from newton_stairs.config import (
    REPO_ROOT,
    RISER_HEIGHT_RANGE,
    STEP_SEARCH_RANGE,
    TASKS,
    AlgoCfg,
    EnvCfg,
    GateCfg,
    biped_stairs,
    check,
    check_length,
    with_long_landing,
)
from newton_stairs.evaluation import EvalCfg
from newton_stairs.runner import TrainCfg, latest_checkpoint

STUDENT_ALGOS = ("ppo", "ppo-bc", "gated-ppo-bc")
"""The contact-guided seed's compared methods (all on wheeled-stairs, 8 actions)."""

BUDGET_SPENT = 3
"""Exit code of a pipeline that deferred stages because its ``--minutes`` budget was spent."""


# =================================================================================================
# stages
# =================================================================================================


class Budget:
    """Wall-clock budget of one invocation; None: unlimited."""

    def __init__(self, minutes: float | None):
        self.seconds = None if minutes is None else 60.0 * minutes
        self.start = time.monotonic()
        self.deferred: list[str] = []

    def spent(self) -> bool:
        return self.seconds is not None and time.monotonic() - self.start >= self.seconds

    def defer(self, stage: str, progress: Callable[[str], None]) -> bool:
        """True (stage recorded as deferred, status printed) when the budget is spent: do not start it."""
        if not self.spent():
            return False
        self.deferred.append(stage)
        _status(progress, stage, "deferred", 0.0, "the --minutes budget is spent")
        return True


def _status(progress: Callable[[str], None], stage: str, status: str, seconds: float, detail: str) -> None:
    progress(f"stage {stage}: {status} ({seconds:.1f} s) {detail}")


def checkpoint_iteration(path: Path) -> int:
    """The iteration a checkpoint stores (``iter``, the index of its last finished iteration)."""
    import torch

    return int(torch.load(path, map_location="cpu", weights_only=False)["iter"])


def train_stage(
    stage: str,
    cfg: TrainCfg,
    budget: Budget,
    progress: Callable[[str], None] = print,
    env_cfg: EnvCfg | None = None,
) -> Path | None:
    """Runs one training stage unless finished; its final checkpoint, or None when deferred."""
    from newton_stairs import runner

    last, done = _progress_of(cfg)
    if done:
        _status(progress, stage, "skipped", 0.0, f"finished: {last}")
        return last
    if budget.defer(stage, progress):
        return None
    start = time.monotonic()
    runner.train(cfg, env_cfg=env_cfg)
    final = latest_checkpoint(cfg.resolved_run_dir)
    _status(progress, stage, "ran" if last is None else "resumed", time.monotonic() - start, f"-> {final}")
    return final


def _progress_of(cfg: TrainCfg) -> tuple[Path | None, bool]:
    """(newest checkpoint of the run folder or None, whether it is final: ``iter >= max_iterations - 1``)."""
    run_dir = cfg.resolved_run_dir
    last = latest_checkpoint(run_dir) if run_dir.is_dir() else None
    return last, last is not None and checkpoint_iteration(last) >= cfg.max_iterations - 1


@dataclass(frozen=True)
class TrainStage:
    """One training stage of a pipeline."""

    name: str
    cfg: TrainCfg | Callable[[Path], TrainCfg]
    """The run's settings; with ``teacher_from``, the function of the teacher's final checkpoint that makes
    them (a student's TrainCfg needs an existing teacher file)."""
    env_cfg: EnvCfg | None = None
    teacher_from: str | None = None
    """The stage whose final checkpoint this run learns from (it must come earlier)."""


def run_train_stages(
    stages: Sequence[TrainStage], budget: Budget, progress: Callable[[str], None] = print, jobs: int = 1
) -> dict[str, Path | None]:
    """Every stage's final checkpoint (None: deferred, by the budget or an unfinished teacher), in order.

    jobs 1 trains them one after the other in this process; jobs N > 1 keeps up to N training processes
    (spawned, one per stage, console output to ``<run>/stage.log``) busy, starting the stages in order as
    soon as their teacher is final. A failed process stops the others and raises; so does SIGTERM."""
    check(jobs >= 1, "jobs", f"must be >= 1, got {jobs}")
    names = [stage.name for stage in stages]
    for k, stage in enumerate(stages):
        if stage.teacher_from is not None and stage.teacher_from not in names[:k]:
            raise ValueError(f"stage {stage.name}: its teacher stage {stage.teacher_from!r} must come before it")
    results: dict[str, Path | None] = {}

    def resolve(stage: TrainStage) -> TrainCfg | None:
        if stage.teacher_from is None:
            return stage.cfg
        teacher = results[stage.teacher_from]
        if teacher is None:
            budget.deferred.append(stage.name)
            _status(progress, stage.name, "deferred", 0.0, "needs the teacher's final checkpoint")
            return None
        return stage.cfg(teacher)

    if jobs == 1:
        for stage in stages:
            cfg = resolve(stage)
            results[stage.name] = None if cfg is None else train_stage(stage.name, cfg, budget, progress, stage.env_cfg)
        return results
    _run_in_processes(list(stages), budget, progress, jobs, results, resolve)
    return {stage.name: results[stage.name] for stage in stages}


def _run_in_processes(stages, budget, progress, jobs, results, resolve) -> None:
    import multiprocessing
    from multiprocessing.connection import wait

    context = multiprocessing.get_context("spawn")  # CUDA and Warp do not survive a fork
    running: dict[int, tuple] = {}  # process sentinel -> (stage, process, cfg, start, had a checkpoint)

    def stop(signum, frame):
        raise SystemExit(128 + signum)

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        while stages or running:
            for stage in list(stages):
                if len(running) >= jobs:
                    break
                if stage.teacher_from is not None and stage.teacher_from not in results:
                    continue  # its teacher is still training
                stages.remove(stage)
                cfg = resolve(stage)
                if cfg is None:
                    results[stage.name] = None
                    continue
                last, done = _progress_of(cfg)
                if done:
                    _status(progress, stage.name, "skipped", 0.0, f"finished: {last}")
                    results[stage.name] = last
                    continue
                if budget.defer(stage.name, progress):
                    results[stage.name] = None
                    continue
                log = cfg.resolved_run_dir / "stage.log"
                log.parent.mkdir(parents=True, exist_ok=True)
                threads = process_threads(cfg.device, jobs, os.cpu_count(), os.environ)
                args = (cfg, stage.env_cfg, str(log), threads)
                process = context.Process(target=_train_process, args=args, daemon=True)
                process.start()
                running[process.sentinel] = (stage, process, cfg, time.monotonic(), last is not None)
                progress(f"stage {stage.name}: started (pid {process.pid}, log {log})")
            if not running:
                continue
            for sentinel in wait(list(running)):
                stage, process, cfg, start, resumed = running.pop(sentinel)
                process.join()
                if process.exitcode != 0:
                    log = cfg.resolved_run_dir / "stage.log"
                    raise RuntimeError(f"stage {stage.name}: training exited with code {process.exitcode}; see {log}")
                final = latest_checkpoint(cfg.resolved_run_dir)
                status = "resumed" if resumed else "ran"
                _status(progress, stage.name, status, time.monotonic() - start, f"-> {final}")
                results[stage.name] = final
    finally:
        signal.signal(signal.SIGTERM, previous)
        for _, process, *_ in running.values():
            process.terminate()
        for _, process, *_ in running.values():
            process.join()


def process_threads(device: str, jobs: int, cpu_count: int | None, environ: Mapping[str, str]) -> int | None:
    """torch's CPU threads for each of ``jobs`` training processes: on a CPU device the cores shared out
    (at least one each); None, torch's default, on a GPU or where ``OMP_NUM_THREADS`` is set.

    torch's default gives every process all the cores, so N CPU runs at once oversubscribe them and its
    OpenMP threads wait on each other (three 256-world runs on two cores: section 3 of
    results/cpu_pilot_2026-12-17f_teacher_legs/README.md)."""
    if not device.startswith("cpu") or "OMP_NUM_THREADS" in environ:
        return None
    return max(1, (cpu_count or 1) // jobs)


def _train_process(cfg: TrainCfg, env_cfg: EnvCfg | None, log: str, threads: int | None = None) -> None:
    """A spawned training process: stdout and stderr (Python's and the C libraries') append to ``log``;
    ``threads``: torch's CPU threads (None: its default)."""
    import torch

    from newton_stairs import runner

    with open(log, "a") as stream:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(stream.fileno(), 1)
        os.dup2(stream.fileno(), 2)
        if threads is not None:
            torch.set_num_threads(threads)
        print(f"torch CPU threads: {torch.get_num_threads()}", flush=True)
        runner.train(cfg, env_cfg=env_cfg)


# =================================================================================================
# the training variant: how a pipeline's runs differ from their task preset (both seeds' pipelines)
# =================================================================================================


def check_training_variant(
    command_frame: str,
    heading_stiffness: float,
    train_num_steps: tuple[int, ...] | None,
    per_world: bool,
    riser_range: tuple[float, float] | None = None,
    lane_lookahead: float = 0.0,
) -> None:
    """The pipelines' --command-frame, --heading-stiffness, --lane-lookahead, --train-num-steps,
    --train-num-steps-per-world and --train-riser-range; a ConfigError names the flag."""
    lo, hi = RISER_HEIGHT_RANGE
    check(
        riser_range is None
        or (
            len(riser_range) == 2
            and all(map(math.isfinite, riser_range))
            and lo <= riser_range[0] <= riser_range[1] <= hi
        ),
        "train_riser_range",
        f"must be LOW HIGH with {lo:.2f} <= LOW <= HIGH <= {hi:.2f} m (None: the preset's), got {riser_range}",
    )
    check(
        train_num_steps is None
        or (
            len(train_num_steps) > 0
            and all(c >= 1 for c in train_num_steps)
            and len(set(train_num_steps)) == len(train_num_steps)
        ),
        "train_num_steps",
        f"must be riser counts >= 1 without repeats (None: the preset's), got {train_num_steps}",
    )
    check(
        not per_world or (train_num_steps is not None and len(train_num_steps) > 1),
        "train_num_steps_per_world",
        f"needs two or more --train-num-steps, e.g. 1 2 5, got {train_num_steps}",
    )
    check(
        math.isfinite(heading_stiffness) and heading_stiffness >= 0,
        "heading_stiffness",
        f"must be >= 0 (0: off), got {heading_stiffness}",
    )
    check(
        math.isfinite(lane_lookahead) and lane_lookahead >= 0,
        "lane_lookahead",
        f"must be >= 0 m (0: off), got {lane_lookahead}",
    )
    check(
        lane_lookahead == 0 or heading_stiffness > 0,
        "lane_lookahead",
        f"needs --heading-stiffness > 0 (lane keeping steers the held heading), got {heading_stiffness}",
    )
    check(command_frame in ("base", "world"), "command_frame", f"must be 'base' or 'world', got {command_frame!r}")


def with_commands(
    env_cfg: EnvCfg, command_frame: str, heading_stiffness: float, lane_lookahead: float | None = None
) -> EnvCfg:
    """``env_cfg`` tracking its velocity command in ``command_frame``, with the heading hold (0: off) and lane
    keeping ``lane_lookahead`` m ahead (0: off; None: ``env_cfg``'s)."""
    lane = env_cfg.commands.lane_lookahead if lane_lookahead is None else lane_lookahead
    commands = dataclasses.replace(
        env_cfg.commands, frame=command_frame, heading_stiffness=heading_stiffness, lane_lookahead=lane
    )
    return dataclasses.replace(env_cfg, commands=commands)


def with_training_stairs(
    env_cfg: EnvCfg,
    train_num_steps: tuple[int, ...] | None,
    per_world: bool,
    riser_range: tuple[float, float] | None = None,
) -> EnvCfg:
    """``env_cfg`` on training staircases of ``train_num_steps`` risers (None: unchanged): one count, or several
    drawn at each reset (``TerrainCfg.num_steps_choices``) or kept per world (``per_world``); the top landing
    lengthened to last the episode. ``riser_range``: the curriculum's lowest and highest riser
    (``TerrainCfg.riser_range``; None: unchanged)."""
    if train_num_steps is None and riser_range is None:
        return env_cfg
    steps: dict = {} if riser_range is None else {"riser_range": tuple(riser_range)}
    if train_num_steps is not None:
        counts = tuple(train_num_steps)
        steps |= {"num_steps": counts[0]} if len(counts) == 1 else {"num_steps_choices": counts}
        if per_world:
            steps["num_steps_per_world"] = True
    terrain = dataclasses.replace(env_cfg.terrain, **steps)
    return with_long_landing(dataclasses.replace(env_cfg, terrain=terrain))


def check_gates(tau_up: tuple[float, float] | None, tau_down: tuple[float, float] | None) -> None:
    """--gate-tau-up / --gate-tau-down: a (low, high) ramp in robot weights m g per wheel, 0 <= low < high, or
    None (the preset's); a ConfigError names the flag."""
    for name, ramp in (("gate_tau_up", tau_up), ("gate_tau_down", tau_down)):
        check(
            ramp is None or (len(ramp) == 2 and all(map(math.isfinite, ramp)) and 0 <= ramp[0] < ramp[1]),
            name,
            f"must be LOW HIGH with 0 <= LOW < HIGH [m g per wheel], got {ramp}",
        )


def with_gates(env_cfg: EnvCfg, tau_up: tuple[float, float] | None, tau_down: tuple[float, float] | None) -> EnvCfg:
    """``env_cfg`` with the contact gates' ramps (eqs. 4, 5; ``GateCfg``) replaced where given (None: kept)."""
    ramps = {k: tuple(v) for k, v in (("tau_up", tau_up), ("tau_down", tau_down)) if v is not None}
    if not ramps:
        return env_cfg
    return dataclasses.replace(env_cfg, gates=GateCfg(**(dataclasses.asdict(env_cfg.gates) | ramps)))


# =================================================================================================
# contact-guided seed
# =================================================================================================


@dataclass(frozen=True)
class ReproduceCfg:
    """``newton-stairs reproduce contact-guided``."""

    root: Path = REPO_ROOT / "runs" / "reproduce" / "contact-guided"
    seeds: tuple[int, ...] = (0, 1, 2)
    iterations: int = 1500
    """Iterations of every training stage."""
    minutes: float | None = None
    num_envs: int = 4096
    device: str = "auto"
    teacher_seed: int = 0
    teacher_iterations: int | None = None
    """Iterations of the teacher stage; None: ``iterations``."""
    save_interval: int = 100
    algo_cfg: AlgoCfg = AlgoCfg()
    eval: EvalCfg = field(default_factory=EvalCfg)
    jobs: int = 1
    """Training runs at once, each in its own process (1: one after the other in this process)."""
    command_frame: Literal["base", "world"] = "world"
    """Frame of the velocity command every training run tracks (``CommandCfg.frame``): "world" (the preset's)
    or "base", to continue runs trained before the world frame existed (the 12-16b teacher) in their frame."""
    heading_stiffness: float = 0.0
    """[1/s] Heading hold of every training run's yaw-rate command (``CommandCfg.heading_stiffness``); 0: off
    (the preset's). A run's evaluation takes it, and the frame, from the run's config.json."""
    lane_lookahead: float = 0.0
    """[m] Lane keeping of every training run's heading hold (``CommandCfg.lane_lookahead``): the held heading
    points at the stairs' centreline this far ahead; 0: off (the preset's). Needs heading_stiffness > 0. A run's
    evaluation takes it from the run's config.json too (``eval --lane-lookahead 0`` measures without it)."""
    train_num_steps: tuple[int, ...] | None = None
    """Risers of every training run's staircase, teacher and students alike (``TerrainCfg.num_steps``), the
    landing lengthened to last the episode; None: the preset's five. Several counts, e.g. (1, 2, 5), are drawn
    at each reset (``TerrainCfg.num_steps_choices``). The evaluation keeps its own staircase."""
    train_num_steps_per_world: bool = False
    """With several train_num_steps: each world keeps one count for the run (``TerrainCfg.num_steps_per_world``)."""
    train_riser_range: tuple[float, float] | None = None
    """Lowest and highest riser of every training run's terrain curriculum [m] (``TerrainCfg.riser_range``), the
    landing lengthened to last the episode; None: the preset's."""
    gate_tau_up: tuple[float, float] | None = None
    """Ramp of gate_up (eq. 4) in the students' envs, (low, high) [m g per wheel]; None: the preset's (``GateCfg``).
    The teacher's run, which has no BC loss, keeps the preset's."""
    gate_tau_down: tuple[float, float] | None = None
    """Ramp of gate_down (eq. 5) in the students' envs [m g per wheel]; None: the preset's."""

    def __post_init__(self):
        check(self.jobs >= 1, "jobs", f"must be >= 1, got {self.jobs}")
        check_training_variant(
            self.command_frame,
            self.heading_stiffness,
            self.train_num_steps,
            self.train_num_steps_per_world,
            self.train_riser_range,
            self.lane_lookahead,
        )
        check_gates(self.gate_tau_up, self.gate_tau_down)
        check(
            self.teacher_iterations is None or self.teacher_iterations > 0,
            "teacher_iterations",
            f"must be > 0, got {self.teacher_iterations}",
        )
        check(len(self.seeds) > 0, "seeds", "needs at least one seed")
        check(len(set(self.seeds)) == len(self.seeds), "seeds", f"must not repeat a seed, got {self.seeds}")
        check(self.iterations > 0, "iterations", f"must be > 0, got {self.iterations}")
        check(self.minutes is None or self.minutes > 0, "minutes", f"must be > 0, got {self.minutes}")
        check(self.num_envs > 0, "num_envs", f"must be > 0, got {self.num_envs}")


def reproduce_contact_guided(cfg: ReproduceCfg, progress: Callable[[str], None] = print) -> int:
    """Teacher -> students per seed -> evaluation of the students -> the first seed's contact gates through one
    episode (eval/gates.json, gates.png); returns the exit code (0 or 3)."""
    from newton_stairs.evaluation import checkpoint_spec, evaluate_policies, write_gate_trace, write_report
    from newton_stairs.runner import resolve_device

    budget = Budget(cfg.minutes)
    root = Path(cfg.root)
    common = {
        "num_envs": cfg.num_envs,
        "max_iterations": cfg.iterations,
        "device": cfg.device,
        "save_interval": cfg.save_interval,
        "algo_cfg": cfg.algo_cfg,
    }
    teacher_iterations = cfg.iterations if cfg.teacher_iterations is None else cfg.teacher_iterations
    teacher_cfg = TrainCfg(
        task="wheeled-stairs",
        algo="teacher",
        seed=cfg.teacher_seed,
        run_dir=root / "teacher",
        **(common | {"max_iterations": teacher_iterations}),
    )
    stages = [TrainStage("teacher", teacher_cfg, _variant_env(cfg, teacher_cfg.env_task, cfg.teacher_seed))]
    for seed in cfg.seeds:
        for algo in STUDENT_ALGOS:
            fields = common | {
                "task": "wheeled-stairs",
                "algo": algo,
                "seed": seed,
                "run_dir": root / algo / f"seed{seed}",
            }
            env_cfg = _variant_env(cfg, "wheeled-stairs", seed)
            if algo == "ppo":
                stages.append(TrainStage(f"{algo}/seed{seed}", TrainCfg(**fields), env_cfg))
            else:
                student = functools.partial(_student_cfg, fields)
                stages.append(TrainStage(f"{algo}/seed{seed}", student, env_cfg, teacher_from="teacher"))
    finals = run_train_stages(stages, budget, progress, cfg.jobs)
    students = [(name, final) for name, final in finals.items() if name != "teacher" and final is not None]
    if budget.deferred:
        _status(progress, "eval", "deferred", 0.0, f"{len(budget.deferred)} stage(s) unfinished; run again")
        return BUDGET_SPENT
    out = root / "eval"
    if _eval_finished(out / "eval.json", [p for _, p in students], cfg.eval):
        _status(progress, "eval", "skipped", 0.0, f"finished: {out / 'eval.json'}")
    else:
        if budget.defer("eval", progress):
            return BUDGET_SPENT
        start = time.monotonic()
        specs = [checkpoint_spec(path, name) for name, path in students]
        results = evaluate_policies(specs, cfg.eval, resolve_device(cfg.device), progress=progress)
        write_report(results, out)
        _status(progress, "eval", "ran", time.monotonic() - start, f"-> {out}")
    # fig. 3: wheel contact and gates through one episode of the first seed's students at the middle height
    traced = [(name, path) for name, path in students if name.endswith(f"/seed{cfg.seeds[0]}")]
    height = cfg.eval.riser_heights[len(cfg.eval.riser_heights) // 2]
    if _gates_finished(out / "gates.json", traced, height):
        _status(progress, "gates", "skipped", 0.0, f"finished: {out / 'gates.json'}")
        return 0
    if budget.defer("gates", progress):
        return BUDGET_SPENT
    start = time.monotonic()
    specs = [checkpoint_spec(path, name) for name, path in traced]
    files = write_gate_trace(specs, height, out, cfg.eval.episode_length_s, cfg.eval.seed, resolve_device(cfg.device))
    _status(progress, "gates", "ran", time.monotonic() - start, f"-> {files[1]}")
    return 0


def _gates_finished(report: Path, traced: Sequence[tuple[str, Path]], height: float) -> bool:
    if not report.is_file():
        return False
    traces = json.loads(report.read_text())
    wanted = {name: str(path) for name, path in traced}
    got = {name: t.get("checkpoint") for name, t in traces.items()}
    return got == wanted and all(t["riser_height"] == height for t in traces.values())


def _variant_env(cfg: ReproduceCfg, task: str, seed: int) -> EnvCfg | None:
    """The env of a run of ``task`` under the pipeline's training variant (the gate ramps for the students'
    task only); None (the task preset's, as the runner builds it) when the variant is the default, so such runs
    stay as they were before it existed."""
    gates = (cfg.gate_tau_up, cfg.gate_tau_down) if task == "wheeled-stairs" else (None, None)
    commands = (cfg.command_frame, cfg.heading_stiffness, cfg.lane_lookahead)
    variant = (*commands, cfg.train_num_steps, cfg.train_riser_range, *gates)
    if variant == ("world", 0.0, 0.0, None, None, None, None):
        return None
    env_cfg = dataclasses.replace(TASKS[task](), num_envs=cfg.num_envs, seed=seed)
    env_cfg = with_commands(env_cfg, *commands)
    env_cfg = with_training_stairs(env_cfg, cfg.train_num_steps, cfg.train_num_steps_per_world, cfg.train_riser_range)
    return with_gates(env_cfg, *gates)


def _student_cfg(fields: dict, teacher: Path) -> TrainCfg:
    return TrainCfg(**fields, teacher_checkpoint=teacher)


def _eval_finished(report: Path, checkpoints: Sequence[Path], cfg: EvalCfg) -> bool:
    if not report.is_file():
        return False
    from newton_stairs.evaluation import eval_env_cfg

    results = json.loads(report.read_text())["results"]
    same_settings = all(
        [h["riser_height"] for h in r["heights"]] == list(cfg.riser_heights)
        and r["settings"].get("episodes_per_height") == cfg.episodes
        # the top landing the evaluation builds now (a report of the 2 m landing with its drop is stale)
        and r["settings"].get("top_length") == eval_env_cfg(TASKS[r["task"]](), cfg).terrain.top_length
        for r in results
    )
    return same_settings and [r["checkpoint"] for r in results] == [str(p) for p in checkpoints]


# =================================================================================================
# prior-knowledge seed: perception sweep
# =================================================================================================

PAPER_MAX_STEP = {0.0: 0.16, 0.75: 0.42}
"""Max single-step height [m] the prior-knowledge seed reports (Sec. III-B): 0.16 m without the scan,
0.42 m at P_x = 0.75 m (the other P_x only as "exceeds 0.3 m")."""

PROBE_FIELDS = ("riser_height", "trials", "successes", "success_rate", "climbed", "falls", "nonfinite")
"""What a max-step result keeps of each probe's evaluation (``probe_results``), so a policy that climbs and
then falls reads apart from one that never climbs."""


def probe_results(heights: Sequence) -> list[dict]:
    """The ``PROBE_FIELDS`` of each probe's ``HeightResult``, JSON-ready, in probing order."""
    return [{k: getattr(h, k) for k in PROBE_FIELDS} for h in heights]


@dataclass(frozen=True)
class SweepCfg:
    """``newton-stairs sweep perception`` / ``reproduce prior-knowledge``."""

    root: Path = REPO_ROOT / "runs" / "sweep" / "perception"
    px: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25)
    iterations: int = 1500
    seed: int = 0
    minutes: float | None = None
    num_envs: int = 4096
    device: str = "auto"
    save_interval: int = 100
    algo_cfg: AlgoCfg = AlgoCfg(symmetry=True)
    """PPO of the training runs, with the prior-knowledge seed's symmetry (mirror) loss, eq. 9."""
    eval: EvalCfg = field(default_factory=EvalCfg)
    """Episodes, seed, tread, speed and episode length of every probe."""
    search: Literal["grid", "bisect"] = "grid"
    """grid: every height low, low + grid_step, ... high in one pass (one env: cheap on a GPU); bisect: a
    bisection of [low, high] to ``tolerance`` (one env per probe)."""
    low: float = STEP_SEARCH_RANGE[0]
    high: float = STEP_SEARCH_RANGE[1]
    grid_step: float = 0.05
    tolerance: float = 0.01
    threshold: float = 0.5
    cot_heights: tuple[float, ...] = (0.10, 0.16, 0.20)
    """Riser heights of the cost-of-transport measurement on the task's staircase [m] (fig. 6)."""
    trace_height: float = 0.10
    """Riser height of the joint trace through the walk-to-stairs transition [m] (fig. 4)."""
    trace_seconds: float = 8.0
    jobs: int = 1
    """Training runs at once (each in its own process, all before the measurements); 1: one P_x after the
    other, each measured right after its training."""
    command_frame: Literal["base", "world"] = "world"
    """Frame of the velocity command the biped tracks, in training and in every probe (``CommandCfg.frame``):
    "world" (the preset's) or "base", to continue runs trained before the world frame existed in their frame."""
    heading_stiffness: float = 0.0
    """[1/s] Heading hold of the biped's yaw-rate command, in training and in every probe
    (``CommandCfg.heading_stiffness``); 0: off (the preset's)."""
    train_num_steps: tuple[int, ...] | None = None
    """Risers of each training staircase (``TerrainCfg.num_steps``), its landing lengthened to last the episode;
    None: the preset's five. (1,) trains on single steps, the layout the max-step measurement probes; several
    counts, e.g. (1, 2, 5), are drawn anew at each world's reset (``TerrainCfg.num_steps_choices``). The cost of
    transport and the trace keep the preset's staircase."""
    train_num_steps_per_world: bool = False
    """With several train_num_steps: each world keeps one count for the run (``TerrainCfg.num_steps_per_world``),
    so the terrain curriculum moves each count's worlds on their own."""
    train_riser_range: tuple[float, float] | None = None
    """Lowest and highest riser of the training terrain's curriculum [m] (``TerrainCfg.riser_range``), the landing
    lengthened to last the episode; None: the preset's (0.05, 0.30). A low first rung (0.02) starts the
    curriculum under the blind biped's foot clearance. The probes keep their own heights."""

    def __post_init__(self):
        check(self.jobs >= 1, "jobs", f"must be >= 1, got {self.jobs}")
        check_training_variant(
            self.command_frame,
            self.heading_stiffness,
            self.train_num_steps,
            self.train_num_steps_per_world,
            self.train_riser_range,
        )
        check(len(self.px) > 0, "px", "needs at least one P_x")
        check(len(set(self.px)) == len(self.px), "px", f"must not repeat a value, got {self.px}")
        for px in self.px:
            check(0 <= px <= 1.25, "px", f"each must be in [0, 1.25] m, got {px}")
        check(self.iterations > 0, "iterations", f"must be > 0, got {self.iterations}")
        check(self.minutes is None or self.minutes > 0, "minutes", f"must be > 0, got {self.minutes}")
        check(self.num_envs > 0, "num_envs", f"must be > 0, got {self.num_envs}")
        check(self.search in ("grid", "bisect"), "search", f"must be grid or bisect, got {self.search!r}")
        lo, hi = RISER_HEIGHT_RANGE
        check(lo <= self.low < self.high <= hi, "low", f"need {lo:.2f} <= low < high <= {hi:.2f} m, got {self.low}")
        check(self.grid_step > 0, "grid_step", f"must be > 0, got {self.grid_step}")
        check(self.tolerance > 0, "tolerance", f"must be > 0, got {self.tolerance}")
        check(0 < self.threshold <= 1, "threshold", f"must be in (0, 1], got {self.threshold}")
        check(len(self.cot_heights) > 0, "cot_heights", "needs at least one riser height")
        for h in self.cot_heights:
            check_length(h, RISER_HEIGHT_RANGE, "cot_heights", each=True)
        check_length(self.trace_height, RISER_HEIGHT_RANGE, "trace_height")
        check(self.trace_seconds > 0, "trace_seconds", f"must be > 0, got {self.trace_seconds}")

    @property
    def grid(self) -> tuple[float, ...]:
        count = int(math.floor((self.high - self.low) / self.grid_step + 1e-9)) + 1
        return tuple(round(self.low + k * self.grid_step, 6) for k in range(count))


def cached_stage(
    stage: str,
    path: Path,
    key: dict,
    compute: Callable[[], dict],
    budget: Budget,
    progress: Callable[[str], None] = print,
) -> dict | None:
    """A measurement stage whose result is ``path`` (JSON); finished when the file holds ``key``'s values.
    Returns the stored or computed dict, or None when deferred by the budget."""
    key = json.loads(json.dumps(key))  # tuples -> lists, as stored
    if path.is_file():
        stored = json.loads(path.read_text())
        if {k: stored.get(k) for k in key} == key:
            _status(progress, stage, "skipped", 0.0, f"finished: {path}")
            return stored
    if budget.defer(stage, progress):
        return None
    start = time.monotonic()
    row = key | compute()
    path.write_text(json.dumps(row, indent=2) + "\n")
    _status(progress, stage, "ran", time.monotonic() - start, f"-> {path}")
    return row


def grid_step_height(success: Sequence[tuple[float, float]], threshold: float) -> float | None:
    """Largest height whose success rate is >= threshold among (height, rate) pairs; None when none is."""
    passing = [h for h, rate in success if rate >= threshold]
    return max(passing) if passing else None


def sweep_perception(cfg: SweepCfg, progress: Callable[[str], None] = print) -> int:
    """Per P_x: train, measure the max single step, the cost of transport and a joint trace; then the report
    (sweep.json, sweep.png, trace.png). Returns the exit code (0, or 3 when the budget deferred stages)."""
    from newton_stairs.evaluation import (
        PolicySpec,
        eval_env_cfg,
        evaluate_policies,
        max_step_height,
        plot_trace,
        record_trace,
        single_step_success,
    )
    from newton_stairs.runner import resolve_device

    budget = Budget(cfg.minutes)
    root, report = Path(cfg.root), Path(cfg.root) / "report"
    report.mkdir(parents=True, exist_ok=True)
    device = resolve_device(cfg.device)
    e = cfg.eval
    if cfg.search == "grid":
        search = {"search": "grid", "heights": cfg.grid, "threshold": cfg.threshold}
    else:
        search = {"search": "bisect", "low": cfg.low, "high": cfg.high, "tolerance": cfg.tolerance}
        search["threshold"] = cfg.threshold

    one_step = dataclasses.replace(e, riser_heights=cfg.grid, num_steps=1)  # the grid search's probes
    stairs = dataclasses.replace(e, riser_heights=tuple(cfg.cot_heights))  # the cost of transport's

    def task(px: float) -> EnvCfg:  # the biped of one P_x, in training and in its probes
        return with_commands(biped_stairs(height_scan_px=px), cfg.command_frame, cfg.heading_stiffness)

    def train(px: float) -> TrainStage:
        env_cfg = dataclasses.replace(task(px), num_envs=cfg.num_envs, seed=cfg.seed)
        env_cfg = with_training_stairs(
            env_cfg, cfg.train_num_steps, cfg.train_num_steps_per_world, cfg.train_riser_range
        )
        train_cfg = TrainCfg(
            task="biped-stairs",
            algo="ppo",
            num_envs=cfg.num_envs,
            max_iterations=cfg.iterations,
            seed=cfg.seed,
            device=cfg.device,
            run_dir=root / f"px{px:g}",
            save_interval=cfg.save_interval,
            algo_cfg=cfg.algo_cfg,
        )
        return TrainStage(f"train/px{px:g}", train_cfg, env_cfg)

    trained = run_train_stages([train(px) for px in cfg.px], budget, progress, cfg.jobs) if cfg.jobs > 1 else {}
    rows, traces = [], {}
    for px in cfg.px:
        name = f"px{px:g}"
        task_cfg = task(px)
        if cfg.jobs > 1:
            checkpoint = trained[f"train/{name}"]
        else:
            checkpoint = run_train_stages([train(px)], budget, progress)[f"train/{name}"]
        if checkpoint is None:
            for part in ("measure", "cot", "trace"):
                budget.deferred.append(f"{part}/{name}")
            continue
        spec = PolicySpec(name, task_cfg, checkpoint=checkpoint, method="ppo")
        common = {"px": px, "checkpoint": str(checkpoint), "episodes": e.episodes, "eval_seed": e.seed}
        common["command_frame"] = cfg.command_frame  # the probes' observation: a result of the other frame is stale
        # the probes' yaw-rate command; keyed only when on, so results stored before it existed stay finished
        heading = {"heading_stiffness": cfg.heading_stiffness} if cfg.heading_stiffness else {}
        common |= heading
        # a record of the training terrain in each result, keyed only when set (as the heading hold)
        # (one count as a number, as before several could be given)
        counts = cfg.train_num_steps
        common |= {} if counts is None else {"train_num_steps": counts[0] if len(counts) == 1 else list(counts)}
        common |= {"train_num_steps_per_world": True} if cfg.train_num_steps_per_world else {}
        common |= {} if cfg.train_riser_range is None else {"train_riser_range": list(cfg.train_riser_range)}

        def measure(spec=spec):
            if cfg.search == "bisect":
                probed: list = []
                found = max_step_height(
                    single_step_success(spec, e, device, probed), cfg.low, cfg.high, cfg.tolerance, cfg.threshold
                )
                height, probes = found.height, found.probes
            else:
                probed = evaluate_policies([spec], one_step, device)[0].heights
                probes = [(h.riser_height, h.success_rate) for h in probed]
                height = grid_step_height(probes, cfg.threshold)
            details = probe_results(probed)  # climbs and falls per probe
            return {"max_step_height": height, "probes": [list(p) for p in probes], "probe_results": details}

        def cot(spec=spec):
            result = evaluate_policies([spec], stairs, device)[0]
            return {"cot": [dataclasses.asdict(h) | {"interval": list(h.interval)} for h in result.heights]}

        def trace(spec=spec):
            return record_trace(spec, cfg.trace_height, cfg.trace_seconds, e.seed, device)

        # the top landing each measurement builds (a bisection's single steps have the grid's): a result of the
        # 2 m landing, which ended in a drop, is stale
        single = {"top_length": eval_env_cfg(task_cfg, one_step).terrain.top_length}
        measured = cached_stage(
            f"measure/{name}", report / f"{name}.json", common | search | single, measure, budget, progress
        )
        cot_key = common | {
            "cot_heights": cfg.cot_heights,
            "top_length": eval_env_cfg(task_cfg, stairs).terrain.top_length,
        }
        costs = cached_stage(f"cot/{name}", report / f"{name}_cot.json", cot_key, cot, budget, progress)
        trace_key = {"px": px, "checkpoint": str(checkpoint), "trace_height": cfg.trace_height}
        trace_key["command_frame"] = cfg.command_frame
        trace_key |= heading
        trace_key |= {"trace_seconds": cfg.trace_seconds, "eval_seed": e.seed}
        traced = cached_stage(f"trace/{name}", report / f"{name}_trace.json", trace_key, trace, budget, progress)
        if measured is not None:
            rows.append(measured | {"cot": costs["cot"] if costs is not None else None})
        if traced is not None:
            traces[f"P_x = {px:g} m"] = traced
    if rows:
        files = write_sweep_report(rows, report)
        if traces:
            plot_trace(traces, report / "trace.png")
            files.append(report / "trace.png")
        progress(f"wrote {', '.join(str(f) for f in files)}")
    if budget.deferred:
        progress(f"{len(budget.deferred)} stage(s) deferred; run again to continue")
        return BUDGET_SPENT
    return 0


def write_sweep_report(rows: Sequence[dict], out_dir: Path) -> list[Path]:
    """sweep.json (the per-P_x rows), sweep.md and sweep.png: (a) max single-step height vs P_x with the
    seed's reported values (fig. 3), (b) cost of transport vs P_x per riser height (fig. 6)."""
    from matplotlib.figure import Figure

    out_dir = Path(out_dir)
    files = [out_dir / "sweep.json", out_dir / "sweep.md", out_dir / "sweep.png"]
    files[0].write_text(json.dumps({"results": list(rows), "paper_max_step_height": PAPER_MAX_STEP}, indent=2) + "\n")
    files[1].write_text(format_sweep_markdown(rows))
    fig = Figure(figsize=(10.0, 3.8), layout="constrained")
    ax, ax_cot = fig.subplots(1, 2)
    px = [r["px"] for r in rows]
    height = [100 * r["max_step_height"] if r["max_step_height"] is not None else math.nan for r in rows]
    ax.plot(px, height, "o-", label="this repo")
    ax.plot(list(PAPER_MAX_STEP), [100 * v for v in PAPER_MAX_STEP.values()], "s", color="gray", label="paper")
    failed = [p for p, r in zip(px, rows, strict=True) if r["max_step_height"] is None]
    if failed:
        lowest = min(p[0] for p in rows[0]["probes"]) if rows[0].get("probes") else 0.05
        ax.plot(failed, [0.0] * len(failed), "x", color="tab:red", label=f"< {100 * lowest:g} cm")
    ax.set_xlabel("height scan length P_x [m]")
    ax.set_ylabel("max single-step height [cm]")
    ax.set_title(f"(a) Max single step (>= {100 * rows[0]['threshold']:g} % success)")
    ax.legend(fontsize="small")
    heights = sorted({c["riser_height"] for r in rows if r.get("cot") for c in r["cot"]})
    measured = False
    for k, h in enumerate(heights):
        values = []
        for r in rows:
            match = [c for c in (r.get("cot") or []) if c["riser_height"] == h]
            value = match[0]["cost_of_transport"] if match else None
            values.append(math.nan if value is None else value)
        measured = measured or any(math.isfinite(v) for v in values)
        ax_cot.plot(px, values, "o-", color=f"C{k}", label=f"{100 * h:g} cm")
    if not measured:  # eq. 10 needs a climb: say so instead of an empty frame
        note = "no climbing episode:\nCOT undefined"
        ax_cot.text(0.5, 0.5, note, ha="center", va="center", transform=ax_cot.transAxes)
        ax_cot.set_xlim(min(px) - 0.1, max(px) + 0.1)
    ax_cot.set_xlabel("height scan length P_x [m]")
    ax_cot.set_ylabel("COT (eq. 10)")
    ax_cot.set_title("(b) Cost of transport, climbing episodes (median)")
    if heights:
        ax_cot.legend(fontsize="small", title="riser")
    fig.savefig(files[2], dpi=120)
    return files


def format_sweep_markdown(rows: Sequence[dict]) -> str:
    """The sweep's table: per P_x the max single step (and the paper's), and success / COT per COT height."""
    heights = sorted({c["riser_height"] for r in rows if r.get("cot") for c in r["cot"]})
    lines = [
        "# Perception sweep (prior-knowledge seed)",
        "",
        f"Max single step: largest probed height with success >= {100 * rows[0]['threshold']:g} % "
        f"({rows[0]['episodes']} episodes per height, {rows[0]['search']} search). COT: eq. 10 with the signed "
        "joint work, from the episode start to the climb, median over climbing episodes; '-' where none climbed.",
        "",
        "| P_x [m] | max step [m] | paper [m] | "
        + " | ".join(f"{100 * h:g} cm: success / COT" for h in heights)
        + " |",
        "|---|---|---|" + "---|" * len(heights),
    ]
    for r in rows:
        step = "-" if r["max_step_height"] is None else f"{r['max_step_height']:.2f}"
        paper = PAPER_MAX_STEP.get(r["px"])
        cells = []
        for h in heights:
            match = [c for c in (r.get("cot") or []) if c["riser_height"] == h]
            if not match:
                cells.append("-")
                continue
            c = match[0]
            value = "-" if c["cost_of_transport"] is None else f"{c['cost_of_transport']:.3f}"
            cells.append(f"{100 * c['success_rate']:.1f} % / {value}")
        row = f"| {r['px']:g} | {step} | {'-' if paper is None else f'{paper:.2f}'} | " + " | ".join(cells)
        lines.append(row + " |")
    probed = [r for r in rows if r.get("probe_results")]  # results measured before it have no probe details
    if probed:
        lines += [
            "",
            "Max-step probes in probing order: height [m]: success % (climbed / falls / NaN or diverged resets of "
            f"{probed[0]['probe_results'][0]['trials']} episodes)",
            "",
            "| P_x [m] | probes |",
            "|---|---|",
        ]
        for r in probed:
            cells = [
                f"{p['riser_height']:.3f}: {100 * p['success_rate']:.0f} % ({p['climbed']} / {p['falls']} / "
                f"{p['nonfinite']})"
                for p in r["probe_results"]
            ]
            lines.append(f"| {r['px']:g} | " + "; ".join(cells) + " |")
    return "\n".join(lines) + "\n"
