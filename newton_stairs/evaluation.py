"""Stair-climbing evaluation: success rates with Wilson intervals, per riser height and policy.

Success (contact-guided seed): "a trial was regarded as successful when the robot climbed the stair and
maintained stable locomotion without falling during the remaining episode". One trial is one episode,
which runs until its time-out or its termination:

- climbed: the base passed the last riser while upright with every wheel or foot over the top landing (the
  env's latched ``climbed`` flag, ``kernels/metrics.py``; until 2026-12-16 the base alone decided, which
  counted robots that walked around the side of the stairs or leaned over the top riser);
- success: climbed, and the episode ended by its time-out. A fall terminates the episode, so a fall before
  or after climbing is a failure, and so is an episode that never reaches the top of the stairs;
- fell: terminated before the time-out (tilt, base height, base or thigh contact); a world whose state
  turned NaN/inf, or diverged (``TerminationCfg.max_joint_speed`` / ``max_base_speed``), is terminated too,
  counted apart as ``nonfinite`` and, as any termination, a failure;
- time to climb: control steps from the episode's start to the step ``climbed`` latched, times the dt.

:func:`classify_episode` is the same rule in plain NumPy on a scripted trajectory (the reference the tests
hold the env's latched flags to).

Design: one env per task holds every evaluated height as a terrain level (``TerrainCfg(riser_heights=...,
curriculum=False)``) with worlds assigned to heights round-robin, so all heights run in one pass and one
graph. Every level gets the same tread (``EvalCfg.tread_depth``): the riser height is the only thing that
varies, whatever set of heights is evaluated together (the training curriculum shortens treads with the
level index). World ``w`` of height ``h`` owes a fixed quota of episodes (the height's episodes split
evenly over its worlds) and only its first ``quota`` episodes count; a world that is done keeps running
and its later episodes are discarded. Counting the first N episodes to finish instead would favour short
episodes, i.e. falls. Each policy starts from a clean reset of every world with the same env seed, so the
policies of one comparison meet the same first spawn states and commands. Host reads every step are fine
here (this is not the training loop).
"""

from __future__ import annotations

import collections
import contextlib
import dataclasses
import functools
import io
import json
import math
import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from newton_stairs.config import (
    RISER_HEIGHT_RANGE,
    STEP_SEARCH_RANGE,
    TREAD_DEPTH_RANGE,
    EnvCfg,
    TerrainCfg,
    check,
    check_length,
    landing_for_episode,
)

# =================================================================================================
# statistics
# =================================================================================================


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (Wilson 1927; Brown, Cai & DasGupta 2001, eq. 4).

    With p = successes / trials and z the two-sided normal quantile of ``confidence``:
    ``(p + z^2 / 2n -+ z sqrt(p (1 - p) / n + z^2 / 4n^2)) / (1 + z^2 / n)``. Unlike the normal
    approximation it stays inside [0, 1] and is not degenerate at 0 or n successes. ``trials == 0`` gives
    the uninformative (0, 1).
    """
    for name, value in (("successes", successes), ("trials", trials)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer):
            raise ValueError(f"{name} must be an integer, got {value!r}")
    if trials < 0 or not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials, got successes={successes}, trials={trials}")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    if trials == 0:
        return 0.0, 1.0
    n, p = float(trials), successes / trials
    z = statistics.NormalDist().inv_cdf(0.5 + confidence / 2)
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    # the bounds are exactly 0 (1) at 0 (n) successes; rounding must not move them off
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return low, high


def _regularized_beta(a: float, b: float, x: float) -> float:
    """I_x(a, b) by its continued fraction (modified Lentz; Press et al., Numerical Recipes, 6.4)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    if x > (a + 1.0) / (a + b + 2.0):  # the fraction converges fast below the mean: use the symmetry
        return 1.0 - _regularized_beta(b, a, 1.0 - x)
    log_front = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    tiny, c, d = 1e-300, 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    f = d
    for m in range(1, 300):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):  # fmt: skip
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            f *= c * d
        if abs(c * d - 1.0) < 1e-14:
            break
    return math.exp(log_front) * f / a


def student_t_cdf(t: float, df: int) -> float:
    """P(T <= t) of Student's t with ``df`` degrees of freedom (via the regularized incomplete beta)."""
    tail = 0.5 * _regularized_beta(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t > 0 else tail


def student_t_quantile(p: float, df: int) -> float:
    """The ``p`` quantile of Student's t with ``df`` >= 1 degrees of freedom (bisection on the CDF)."""
    if not 0 < p < 1:
        raise ValueError(f"p must be in (0, 1), got {p}")
    if isinstance(df, bool) or not isinstance(df, int | np.integer) or df < 1:
        raise ValueError(f"df must be an integer >= 1, got {df!r}")
    if p < 0.5:
        return -student_t_quantile(1.0 - p, df)
    low, high = 0.0, 1.0
    while student_t_cdf(high, df) < p:
        high *= 2.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if student_t_cdf(mid, df) < p else (low, mid)
        if high - low < 1e-12 * max(1.0, high):
            break
    return 0.5 * (low + high)


def seed_interval(rates: Sequence[float], confidence: float = 0.95) -> tuple[float, float] | None:
    """Student-t interval of the mean success rate over seeds: ``mean -+ t_{n-1} s / sqrt(n)`` with the
    sample std ``s`` of the seeds' rates, clipped to [0, 1]; None for fewer than 2 seeds. It covers the
    seed-to-seed spread of training, which each seed's Wilson interval (its episodes) does not."""
    n = len(rates)
    if n < 2:
        return None
    mean, sd = float(np.mean(rates)), float(np.std(rates, ddof=1))
    half = student_t_quantile(0.5 + confidence / 2, n - 1) * sd / math.sqrt(n)
    return max(0.0, mean - half), min(1.0, mean + half)


# =================================================================================================
# the success rule on a scripted trajectory
# =================================================================================================


@dataclass(frozen=True)
class EpisodeOutcome:
    success: bool
    climbed: bool
    fell: bool
    """Terminated before the time-out."""
    climb_step: int | None
    """1-based control step at which ``climbed`` latched (time to climb = climb_step * dt), None if never."""
    length: int
    """Control steps the episode lasted."""


def classify_episode(
    x_trace: Sequence[float],
    upright_trace: Sequence[bool],
    last_riser_x: float,
    *,
    on_landing_trace: Sequence[bool] | None = None,
    climb_margin: float = 0.0,
    terminated_at: int | None = None,
) -> EpisodeOutcome:
    """The success rule on one episode's per-step trace: the NumPy reference of the env's latched flags.

    x_trace: base x after each control step [m], world frame. upright_trace: the upright test after each
    step (tilt and base height, ``pose_is_upright``). on_landing_trace: after each step, whether every wheel
    or foot is over the top landing (None: at every step). The episode ends at the first step that is not upright
    (a fall terminates it), at ``terminated_at`` (0-based step of a termination the pose does not show: a
    base or thigh contact), or at the end of the trace (its time-out). ``climbed`` latches at the first
    upright step with ``x >= last_riser_x + climb_margin`` and every wheel or foot over the landing, as
    ``update_stair_progress_kernel`` does (a NaN x never counts; a base past the riser beside the stairs, or
    leaning over the top riser with the feet below it, does not). Success = climbed and not fell.
    """
    x = np.asarray(x_trace, dtype=np.float64)
    upright = np.asarray(upright_trace, dtype=bool)
    landing = np.ones(x.shape, bool) if on_landing_trace is None else np.asarray(on_landing_trace, dtype=bool)
    if x.ndim != 1 or x.shape != upright.shape or x.shape != landing.shape or x.size == 0:
        raise ValueError(
            "x_trace, upright_trace and on_landing_trace must be equal-length 1-D traces, got "
            f"{x.shape}, {upright.shape}, {landing.shape}"
        )
    if terminated_at is not None and not 0 <= terminated_at < x.size:
        raise ValueError(f"terminated_at must index the trace (0..{x.size - 1}), got {terminated_at}")
    climb_step = None
    for t in range(x.size):
        if not upright[t]:
            return EpisodeOutcome(False, climb_step is not None, True, climb_step, t + 1)
        if climb_step is None and x[t] >= last_riser_x + climb_margin and landing[t]:
            climb_step = t + 1
        if t == terminated_at:
            return EpisodeOutcome(False, climb_step is not None, True, climb_step, t + 1)
    return EpisodeOutcome(climb_step is not None, climb_step is not None, False, climb_step, x.size)


# =================================================================================================
# configuration
# =================================================================================================


@dataclass(frozen=True)
class EvalCfg:
    """What an evaluation runs, apart from the policies. Field names are the ``newton-stairs eval`` flags."""

    riser_heights: tuple[float, ...] = (0.05, 0.10, 0.15)
    """Riser heights [m] (contact-guided seed, Table 1)."""
    episodes: int = 1000
    """Episodes (trials) per height and policy."""
    seed: int = 0
    """Env seed: spawn noise and commands."""
    tread_depth: float = 0.50
    """Tread of every evaluated level [m] (prior-knowledge seed: 0.5 m); a multiple of the height-grid cell."""
    num_steps: int | None = None
    """Risers per staircase; None keeps the task's (5); 1 is the single-step terrain."""
    lin_vel_x_range: tuple[float, float] | None = None
    """Forward speed commands [m/s]; None takes the task's range, or its upper bound when the range reaches
    zero or below (biped-stairs trains from -0.5..0.5 m/s: a backward command never meets the stairs)."""
    episode_length_s: float | None = None
    """None keeps the task's (20 s)."""
    max_envs: int = 4096
    """Parallel worlds at most; fewer when height x episodes is smaller."""
    wall_height: float | None = None
    """Side walls above the landing [m]; None keeps the task's (0.5 m; a run trained before the walls existed
    is rebuilt with them too), 0 opens the sides as before ``1f7c948``."""
    top_length: float | None = None
    """Top landing depth [m]; None: long enough that a robot walking at the fastest forward command is still on
    it when the episode ends (``config.landing_for_episode``), so "no fall for the rest of the episode" is not
    a speed limit; 2.0 gives the landing of evaluations before ``landing_for_episode``, which ended in a drop."""
    lane_lookahead: float | None = None
    """Lane keeping [m] of the heading hold (``CommandCfg.lane_lookahead``): None keeps the task's (0, off, for
    every run so far); > 0 steers the held heading back toward the stairs' centreline, the point this far
    ahead, as an operator would. Needs a task with a heading hold (``commands.heading_stiffness > 0``)."""
    sample_actions: bool = False
    """Sample every action from the policy's Gaussian (its learned std, as in training; torch seeded with
    ``seed``) instead of acting with its mean, the default and how a deployed policy acts. Needs rsl-rl
    checkpoints (model_<it>.pt): a TorchScript export holds only the mean."""

    def __post_init__(self):
        check(len(self.riser_heights) > 0, "riser_heights", "needs at least one height")
        for h in self.riser_heights:
            check_length(h, RISER_HEIGHT_RANGE, "riser_heights", each=True)
        check(len(set(self.riser_heights)) == len(self.riser_heights), "riser_heights", "must not repeat a height")
        check(self.episodes > 0, "episodes", f"must be > 0, got {self.episodes}")
        check_length(self.tread_depth, TREAD_DEPTH_RANGE, "tread_depth")
        check(self.num_steps is None or self.num_steps >= 1, "num_steps", f"must be >= 1, got {self.num_steps}")
        if self.lin_vel_x_range is not None:
            lo, hi = self.lin_vel_x_range
            check(0 < lo <= hi, "lin_vel_x_range", f"must satisfy 0 < lo <= hi m/s, got {self.lin_vel_x_range}")
        check(
            self.episode_length_s is None or self.episode_length_s > 0,
            "episode_length_s",
            f"must be > 0, got {self.episode_length_s}",
        )
        check(
            self.wall_height is None or self.wall_height >= 0,
            "wall_height",
            f"must be >= 0 (0: no walls), got {self.wall_height}",
        )
        check(
            self.lane_lookahead is None or (math.isfinite(self.lane_lookahead) and self.lane_lookahead >= 0),
            "lane_lookahead",
            f"must be >= 0 m (0: off), got {self.lane_lookahead}",
        )
        check(
            self.top_length is None or self.top_length > 0,
            "top_length",
            f"must be > 0 m, got {self.top_length}",
        )
        check(
            self.max_envs >= len(self.riser_heights),
            "max_envs",
            f"must be >= the number of riser heights ({len(self.riser_heights)}), got {self.max_envs}",
        )

    @property
    def num_envs(self) -> int:
        return min(len(self.riser_heights) * self.episodes, self.max_envs)


def eval_env_cfg(task_cfg: EnvCfg, cfg: EvalCfg) -> EnvCfg:
    """The task's env with one fixed level per evaluated height and no curricula."""
    t, c = task_cfg.terrain, task_cfg.commands
    cells = cfg.tread_depth / t.cell_size
    check(
        math.isclose(cells, round(cells), abs_tol=1e-6),
        "tread_depth",
        f"must be a multiple of the height-grid cell ({t.cell_size} m), got {cfg.tread_depth}",
    )
    if cfg.lin_vel_x_range is not None:
        speed = cfg.lin_vel_x_range
    else:
        lo, hi = c.lin_vel_x_range
        check(hi > 0, "lin_vel_x_range", f"is needed: task {task_cfg.task} commands no forward speed")
        speed = (lo, hi) if lo > 0 else (hi, hi)
    terrain = dataclasses.replace(
        t,
        riser_heights=tuple(cfg.riser_heights),
        tread_range=(cfg.tread_depth, cfg.tread_depth),
        num_steps=cfg.num_steps if cfg.num_steps is not None else t.num_steps,
        num_steps_choices=(),  # one fixed staircase per height (a run trained on mixed counts: the preset's)
        num_steps_per_world=False,
        curriculum=False,
        init_level_max=0,
        wall_height=t.wall_height if cfg.wall_height is None else cfg.wall_height,
    )
    seconds = task_cfg.episode_length_s if cfg.episode_length_s is None else cfg.episode_length_s
    if cfg.top_length is not None:
        top = cfg.top_length
    else:  # from the evaluated layout alone: a run trained on a shorter landing is measured on the long one too
        top = landing_for_episode(dataclasses.replace(terrain, top_length=TerrainCfg.top_length), speed[1], seconds)
    terrain = dataclasses.replace(terrain, top_length=top)
    lane = c.lane_lookahead if cfg.lane_lookahead is None else cfg.lane_lookahead
    check(
        lane == 0 or c.heading_stiffness > 0,
        "lane_lookahead",
        f"needs a task with a heading hold (commands.heading_stiffness > 0); task {task_cfg.task} has none",
    )
    return dataclasses.replace(
        task_cfg,
        num_envs=cfg.num_envs,
        seed=cfg.seed,
        episode_length_s=seconds,
        terrain=terrain,
        commands=dataclasses.replace(c, lin_vel_x_range=speed, curriculum=False, lane_lookahead=lane),
    )


def world_quotas(num_envs: int, heights: int, episodes: int) -> tuple[np.ndarray, np.ndarray]:
    """(level, quota) per world: levels round-robin, each height's episodes split evenly over its worlds."""
    levels = np.arange(num_envs) % heights
    quotas = np.zeros(num_envs, dtype=np.int64)
    for h in range(heights):
        worlds = np.flatnonzero(levels == h)
        quotas[worlds] = episodes // worlds.size + (np.arange(worlds.size) < episodes % worlds.size)
    return levels.astype(np.int32), quotas


# =================================================================================================
# policies
# =================================================================================================


@dataclass(frozen=True)
class PolicySpec:
    """One policy to evaluate: a ready callable, or a checkpoint loaded onto the evaluation env."""

    name: str
    task_cfg: EnvCfg
    policy: Callable | None = None
    """obs TensorDict -> actions; a TorchScript module is given ``obs["policy"]``."""
    checkpoint: Path | None = None
    """rsl-rl ``model_<it>.pt`` of a run folder or an exported TorchScript ``policy.pt``."""
    method: str = ""
    """Label that groups seeds of one method (the run's algo); default: the name."""
    train_cfg: object | None = None
    """The run's TrainCfg (checkpoints of a run folder): :func:`method_labels` tells runs of one algo apart by it."""
    iteration: int | None = None
    """The checkpoint's training iteration (``model_<it>.pt``), if its name says it."""


# settings in which seeds of one method differ, or which change only speed or bookkeeping: runs that differ in
# nothing else are seeds of one method (the per-method statistics' groups)
SEED_FIELDS = frozenset(
    {
        "seed",
        "run_dir",
        "device",
        "save_interval",
        "max_iterations",
        "teacher_checkpoint",
        "algo_cfg.matmul_precision",
        "algo_cfg.use_mixed_precision",
        "algo_cfg.torch_compile_mode",
        "env.seed",
    }
)


def _flat(value, prefix: str = "") -> dict[str, str]:
    """A (nested) config as ``{dotted.key: str(value)}``."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        value = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {k: v for key, item in value.items() for k, v in _flat(item, f"{prefix}{key}.").items()}
    return {prefix[:-1]: str(value)}


def method_labels(specs: Sequence[PolicySpec], shown: int = 2) -> list[str]:
    """Each policy's method label: its ``method`` (else its name), and for policies of one method whose runs
    differ in more than :data:`SEED_FIELDS` (a training or env setting, the checkpoint's iteration) the
    differing settings appended, e.g. ``gated-ppo-bc (algo_cfg.entropy_coef=0.001)``, so that only seeds are
    summarised together; at most ``shown`` settings are named (then ``+N more``), and labels that would still
    coincide for different runs get ``#k``."""
    keys = []
    for spec in specs:
        if spec.train_cfg is None:
            keys.append(None)
            continue
        # an export's iteration is unknown (not a difference); a run's settings are complete (load_run_config)
        flat = ({} if spec.iteration is None else {"iteration": str(spec.iteration)}) | _flat(spec.train_cfg)
        keys.append({k: v for k, v in (flat | _flat(spec.task_cfg, "env.")).items() if k not in SEED_FIELDS})
    labels = [spec.method or spec.name for spec in specs]
    out = list(labels)
    for label in dict.fromkeys(labels):
        group = [i for i, lab in enumerate(labels) if lab == label and keys[i] is not None]
        names = list(dict.fromkeys(k for i in group for k in keys[i]))
        differ = [k for k in names if len({keys[i][k] for i in group if k in keys[i]}) > 1]
        if not differ:
            continue
        variants: dict[tuple, str] = {}
        uses: collections.Counter[str] = collections.Counter()  # runs so far per shortened label
        for i in group:
            values = tuple(keys[i].get(k, "-") for k in differ)
            if values not in variants:
                named = [f"{k}={v}" for k, v in zip(differ[:shown], values, strict=False)]
                more = [f"+{len(differ) - shown} more"] if len(differ) > shown else []
                text = f"{label} ({', '.join(named + more)})"
                uses[text] += 1
                variants[values] = text if uses[text] == 1 else f"{text} #{uses[text]}"
            out[i] = variants[values]
    return out


def as_policy(module) -> Callable:
    """obs TensorDict -> actions for an rsl-rl inference policy, a TorchScript module or any callable."""
    import torch

    if isinstance(module, torch.jit.ScriptModule):
        return lambda obs: module(obs["policy"])
    return module


def is_torchscript(path: Path) -> bool:
    """A TorchScript archive holds its code (``<archive>/code/``); an rsl-rl checkpoint is a pickled dict."""
    import zipfile

    if not zipfile.is_zipfile(path):
        return False
    with zipfile.ZipFile(path) as archive:
        return any("/code/" in f"/{name}" for name in archive.namelist())


def run_folder_of(path: Path) -> Path | None:
    """The training run folder a checkpoint belongs to (``<run>/model_<it>.pt`` or
    ``<run>/exported/policy.pt``), if its ``config.json`` is there."""
    for folder in (path.parent, path.parent.parent):
        if (folder / "config.json").is_file():
            return folder
    return None


def checkpoint_spec(path: Path, name: str | None = None, task: str | None = None) -> PolicySpec:
    """A PolicySpec for a checkpoint file; its task comes from its run folder, else from ``task``.

    Raises ConfigError (``--checkpoint``, ``--task``) for a missing file, a run checkpoint without its
    ``config.json``, a TorchScript policy outside a run folder without ``task``, or a ``task`` that
    contradicts the run's.
    """
    from newton_stairs.config import TASKS
    from newton_stairs.runner import checkpoint_iteration, load_run_config

    path = Path(path)
    check(path.is_file(), "checkpoint", f"no such file: {path}")
    run = run_folder_of(path)
    torchscript = is_torchscript(path)
    if run is None:
        check(torchscript, "checkpoint", f"{path} is not TorchScript and has no run folder (config.json) beside it")
        check(task is not None, "task", f"is needed for {path} (a TorchScript policy outside a run folder)")
        check(task in TASKS, "task", f"must be one of {', '.join(TASKS)}, got {task!r}")
        return PolicySpec(name or f"{path.parent.name}/{path.stem}", TASKS[task](), checkpoint=path)
    train_cfg, env_cfg = load_run_config(run)
    check(
        task is None or task in (train_cfg.task, train_cfg.env_task),
        "task",
        f"{task} contradicts the run of {path} (task {train_cfg.env_task})",
    )
    # the algo as trained: load_run_config rebuilds a student whose teacher file is gone as plain ppo
    algo = json.loads((run / "config.json").read_text())["train"]["algo"]
    default = f"{algo}/{run.name}" + ("" if torchscript else f"/{path.stem}")
    # the run's own env config (e.g. its height-scan length), so the policy sees the observations it trained on
    # seeds of one method share algo and scan: biped runs of different P_x are different methods
    method = algo if env_cfg.task != "biped-stairs" else f"{algo} P_x={env_cfg.obs.height_scan_px:g}"
    return PolicySpec(
        name or default,
        env_cfg,
        checkpoint=path,
        method=method,
        train_cfg=train_cfg,
        iteration=checkpoint_iteration(path),
    )


def load_policy(path: Path, env, sample: bool = False) -> Callable:
    """obs -> actions of a checkpoint on ``env``'s device: TorchScript, or the actor of an rsl-rl checkpoint
    rebuilt from its run's config on ``env`` (only the actor's weights are read), deterministic (its mean), or
    with ``sample`` drawn from its Gaussian with the learned std (torch's global generator)."""
    import torch

    from newton_stairs.runner import load_run_config, make_runner

    path = Path(path)
    if is_torchscript(path):
        check(not sample, "sample_actions", f"needs an rsl-rl checkpoint (model_<it>.pt): {path} is TorchScript, "
              "which holds only the policy's mean")  # fmt: skip
        return as_policy(torch.jit.load(str(path), map_location=env.device).eval())
    run = run_folder_of(path)
    check(run is not None, "checkpoint", f"{path} has no run folder (config.json) beside it")
    train_cfg, _ = load_run_config(run)
    if train_cfg.algo in ("ppo-bc", "gated-ppo-bc"):
        # the student's actor is a plain rsl-rl actor: rebuilding it needs no teacher
        train_cfg = dataclasses.replace(train_cfg, algo="ppo", teacher_checkpoint=None)
    with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints both models on construction
        runner = make_runner(train_cfg, env, None, env.device)
    runner.load(str(path), load_cfg={"actor": True}, map_location=env.device)
    actor = runner.get_inference_policy(env.device)
    return functools.partial(actor, stochastic_output=True) if sample else actor


# =================================================================================================
# episodes
# =================================================================================================


class EpisodeRecorder:
    """Per-world episode outcomes read from the env's buffers after every step; keeps each world's first
    ``quotas[w]`` episodes.

    After a step, a finished world's episode is in the snapshot buffers (``last_success``, ``last_climbed``)
    and ``terminated`` / ``nonfinite``; a running world's latched ``climbed`` is current.
    """

    def __init__(self, env, quotas: np.ndarray):
        import torch
        import warp as wp

        n = env.num_envs
        self.quotas = np.asarray(quotas, dtype=np.int64)
        if self.quotas.shape != (n,):
            raise ValueError(f"quotas must have shape ({n},), got {self.quotas.shape}")
        self.dt = env.dt
        self.counts = np.zeros(n, dtype=np.int64)
        self._climbed = wp.to_torch(env.climbed)
        self._last_climbed = wp.to_torch(env.last_climbed)
        self._last_success = wp.to_torch(env.last_success)
        self._terminated = wp.to_torch(env.terminated)
        self._nonfinite = wp.to_torch(env.nonfinite)
        self._steps = torch.zeros(n, dtype=torch.int64, device=env.device)
        self._climb_step = torch.zeros(n, dtype=torch.int64, device=env.device)  # 0: not climbed yet
        self._rows: list[np.ndarray] = []
        # cost of transport (eq. 10) from the episode's start to the step it climbed, both energy forms
        self._env = env
        self._cot_now = [wp.zeros(n, dtype=float, device=env.wp_device) for _ in range(2)]
        self._cot_now_t = [wp.to_torch(a) for a in self._cot_now]
        self._cot = torch.full((n, 2), float("nan"), device=env.device)
        self._cot_rows: list[np.ndarray] = []

    @property
    def finished(self) -> bool:
        return bool((self.counts >= self.quotas).all())

    def record(self, dones) -> None:
        """Call once after each ``env.step`` with the dones it returned."""
        import torch

        from newton_stairs.kernels import metrics

        done = dones != 0
        self._steps += 1
        climbed_now = torch.where(done, self._last_climbed > 0, self._climbed != 0)
        latch = (self._climb_step == 0) & climbed_now
        self._climb_step = torch.where(latch, self._steps, self._climb_step)
        # a running world that climbed this step: its energy and distance so far (a world done in the same
        # step was reset already, so its climb keeps a NaN cost of transport)
        env = self._env
        for k, energy in enumerate((env.energy_signed, env.energy_positive)):
            metrics.compute_cost_of_transport(
                energy, env.x_start, env.base_pose, self._cot_now[k], mass=env.robot.total_mass
            )
            self._cot[:, k] = torch.where(latch & ~done, self._cot_now_t[k], self._cot[:, k])
        if not bool(done.any()):
            return
        worlds = done.nonzero()[:, 0]
        columns = (
            worlds,
            self._last_success[worlds] > 0,
            self._last_climbed[worlds] > 0,
            self._terminated[worlds] > 0,
            self._nonfinite[worlds] != 0,
            self._climb_step[worlds],
            self._steps[worlds],
        )
        rows = torch.stack([c.to(torch.int64) for c in columns], 1).cpu().numpy()
        keep = self.counts[rows[:, 0]] < self.quotas[rows[:, 0]]  # a world appears once per step
        self.counts[rows[:, 0]] += 1
        self._rows.append(rows[keep])
        self._cot_rows.append(self._cot[worlds].cpu().numpy()[keep])
        self._steps[worlds] = 0
        self._climb_step[worlds] = 0
        self._cot[worlds] = float("nan")

    def table(self) -> dict[str, np.ndarray]:
        """Per recorded episode: world, success, climbed, fell, nonfinite, time_to_climb [s] (NaN if it never
        climbed), length [s], cot / cot_positive: cost of transport (eq. 10) from the start to the climb with
        the signed / positive joint work (NaN if it never climbed)."""
        rows = np.concatenate(self._rows) if self._rows else np.zeros((0, 7), dtype=np.int64)
        cot = np.concatenate(self._cot_rows) if self._cot_rows else np.zeros((0, 2))
        world, last_success, climbed, terminated, nonfinite, climb_step, steps = rows.T
        return {
            "world": world,
            "success": (last_success == 1) & (terminated == 0),
            "climbed": climbed == 1,
            "fell": (terminated == 1) & (nonfinite == 0),
            "nonfinite": nonfinite == 1,
            "time_to_climb": np.where(climb_step > 0, climb_step * self.dt, np.nan),
            "length": steps * self.dt,
            "cot": cot[:, 0].astype(np.float64),
            "cot_positive": cot[:, 1].astype(np.float64),
        }


def reset_all_worlds(env, levels: np.ndarray, seed: int) -> None:
    """Every world on its level, the env's random stream back at ``seed``, a clean reset of every world."""
    env.reset(levels, seed)


def run_episodes(env, policy: Callable, levels: np.ndarray, quotas: np.ndarray, seed: int) -> dict[str, np.ndarray]:
    """Runs ``policy`` from a clean reset until every world finished its quota; the recorded episodes."""
    import torch

    reset_all_worlds(env, levels, seed)
    limit = int(quotas.max()) * env.max_episode_length  # every episode ends by its time-out at the latest
    with torch.inference_mode():
        recorder = EpisodeRecorder(env, quotas)
        obs = env.get_observations()
        for _ in range(limit):
            obs, _, dones, _ = env.step(policy(obs))
            recorder.record(dones)
            if recorder.finished:
                break
    if not recorder.finished:
        raise RuntimeError(f"episodes did not end within {limit} steps (an episode outlived its time-out)")
    table = recorder.table()
    table["level"] = np.asarray(levels)[table["world"]]
    return table


# =================================================================================================
# results
# =================================================================================================


@dataclass(frozen=True)
class HeightResult:
    riser_height: float
    """[m]"""
    trials: int
    successes: int
    success_rate: float
    interval: tuple[float, float]
    """Wilson 95 % interval of the success rate."""
    climbed: int
    falls: int
    """Episodes terminated before their time-out (NaN and diverged resets excluded)."""
    nonfinite: int
    """Episodes ended by a NaN/inf or diverged state (failures, counted apart)."""
    time_to_climb: float | None
    """Mean over the climbing episodes [s]; None when none climbed."""
    cost_of_transport: float | None = None
    """Median COT (eq. 10, signed joint work) from the start to the climb over the climbing episodes; None when
    none climbed (the prior-knowledge seed's fig. 6)."""
    cost_of_transport_positive: float | None = None
    """The same with the positive joint work only (no credit for negative work)."""

    @classmethod
    def from_episodes(cls, riser_height: float, episodes: dict[str, np.ndarray]) -> HeightResult:
        trials, successes = int(episodes["success"].size), int(episodes["success"].sum())
        climb = episodes["time_to_climb"][episodes["climbed"]]
        return cls(
            riser_height=float(riser_height),
            trials=trials,
            successes=successes,
            success_rate=successes / trials if trials else 0.0,
            interval=wilson_interval(successes, trials),
            climbed=int(episodes["climbed"].sum()),
            falls=int(episodes["fell"].sum()),
            nonfinite=int(episodes["nonfinite"].sum()),
            time_to_climb=float(climb.mean()) if climb.size else None,
            cost_of_transport=_median(episodes.get("cot"), episodes["climbed"]),
            cost_of_transport_positive=_median(episodes.get("cot_positive"), episodes["climbed"]),
        )


def _median(values: np.ndarray | None, rows: np.ndarray) -> float | None:
    """Median of the finite values in ``rows``; None when there are none (or no column)."""
    if values is None:
        return None
    chosen = values[rows]
    chosen = chosen[np.isfinite(chosen)]
    return float(np.median(chosen)) if chosen.size else None


@dataclass(frozen=True)
class EvalResult:
    name: str
    method: str
    task: str
    heights: tuple[HeightResult, ...]
    checkpoint: str | None = None
    settings: dict = field(default_factory=dict)
    """The resolved evaluation setting (env size, episode length, commands, terrain, seed, device)."""
    episodes: dict = field(default_factory=dict, repr=False, compare=False)
    """Per-episode arrays (``EpisodeRecorder.table`` + level); not written to eval.json."""
    solver_overflows: int | None = None
    """World-substeps of the episodes in which a solver or collision buffer overflowed (contacts or constraint
    rows dropped, ``scene.solver_overflows``); 0 in a sound evaluation; None in a report written before it was
    counted."""

    JSON_KEYS = ("name", "method", "task", "checkpoint", "settings", "solver_overflows")
    """The fields eval.json keeps as they are (``heights`` besides; ``episodes`` not)."""

    def to_json(self) -> dict:
        out = {k: getattr(self, k) for k in self.JSON_KEYS}
        out["heights"] = [dataclasses.asdict(h) | {"interval": list(h.interval)} for h in self.heights]
        return out

    @classmethod
    def from_json(cls, row: dict) -> EvalResult:
        """The inverse of ``to_json`` (one ``results`` row of an eval.json; no per-episode arrays)."""
        fields = {f.name for f in dataclasses.fields(HeightResult)}
        heights = tuple(
            HeightResult(**({k: v for k, v in h.items() if k in fields} | {"interval": tuple(h["interval"])}))
            for h in row["heights"]
        )
        return cls(heights=heights, **{k: row.get(k, {} if k == "settings" else None) for k in cls.JSON_KEYS})


def evaluate_policies(
    specs: Sequence[PolicySpec], cfg: EvalCfg, device: str = "cpu", progress: Callable[[str], None] | None = None
) -> list[EvalResult]:
    """Evaluates every policy at every height of ``cfg``; one env per distinct task, shared by its policies."""
    import torch

    from newton_stairs.env import StairsEnv

    in_memory = [s.name for s in specs if cfg.sample_actions and s.policy is not None]
    check(not in_memory, "sample_actions", f"needs checkpoint files; in-memory policies: {', '.join(in_memory)}")
    levels, quotas = world_quotas(cfg.num_envs, len(cfg.riser_heights), cfg.episodes)
    envs: dict[EnvCfg, StairsEnv] = {}
    results = []
    for spec, method in zip(specs, method_labels(specs), strict=True):
        env_cfg = eval_env_cfg(spec.task_cfg, cfg)
        if env_cfg not in envs:
            envs[env_cfg] = StairsEnv(env_cfg, device)
        env = envs[env_cfg]
        if progress is not None:
            progress(
                f"evaluating {spec.name} on {env_cfg.task}: {cfg.episodes} episodes per height, {env.num_envs} worlds"
            )
        if spec.policy is not None:
            policy = as_policy(spec.policy)
        else:
            policy = load_policy(spec.checkpoint, env, sample=cfg.sample_actions)
        if cfg.sample_actions:
            torch.manual_seed(cfg.seed)  # every policy draws its action noise from the same seeded stream
        overflows_before = int(env.scene.solver_overflows.numpy()[0])
        episodes = run_episodes(env, policy, levels, quotas, cfg.seed)
        overflows = int(env.scene.solver_overflows.numpy()[0]) - overflows_before
        if overflows and progress is not None:
            progress(
                f"warning: {spec.name}: {overflows} world-substeps overflowed a solver buffer (contacts or "
                "constraint rows dropped); raise sim.njmax / sim.nconmax of its task"
            )
        heights = tuple(
            HeightResult.from_episodes(h, {k: v[episodes["level"] == i] for k, v in episodes.items()})
            for i, h in enumerate(cfg.riser_heights)
        )
        settings = {
            "device": env.device,
            "num_envs": env.num_envs,
            "episodes_per_height": cfg.episodes,
            "episode_length_s": env_cfg.episode_length_s,
            "control_dt": env.dt,
            "lin_vel_x_range": list(env_cfg.commands.lin_vel_x_range),
            "command_frame": env_cfg.commands.frame,
            "heading_stiffness": env_cfg.commands.heading_stiffness,
            "lane_lookahead": env_cfg.commands.lane_lookahead,
            "num_steps": env_cfg.terrain.num_steps,
            "tread_depth": cfg.tread_depth,
            "seed": cfg.seed,
            "wall_height": env_cfg.terrain.wall_height,
            "top_length": env_cfg.terrain.top_length,
            "actions": "sampled" if cfg.sample_actions else "mean",
        }
        results.append(
            EvalResult(
                name=spec.name,
                method=method,
                task=env_cfg.task,
                heights=heights,
                checkpoint=None if spec.checkpoint is None else str(spec.checkpoint),
                settings=settings,
                episodes=episodes,
                solver_overflows=overflows,
            )
        )
    return results


def evaluate(
    policy: Callable,
    task_cfg: EnvCfg,
    riser_heights: Sequence[float] = (0.05, 0.10, 0.15),
    episodes_per_height: int = 1000,
    device: str = "cpu",
    seed: int = 0,
    *,
    name: str = "policy",
    **options,
) -> EvalResult:
    """One policy (obs TensorDict -> actions, or a TorchScript module) at each riser height;
    ``options`` are the other :class:`EvalCfg` fields."""
    cfg = EvalCfg(riser_heights=tuple(riser_heights), episodes=episodes_per_height, seed=seed, **options)
    return evaluate_policies([PolicySpec(name, task_cfg, policy=policy)], cfg, device)[0]


# =================================================================================================
# maximum single-step height (prior-knowledge seed, Fig. 3)
# =================================================================================================


@dataclass(frozen=True)
class StepHeightSearch:
    height: float | None
    """Largest probed height with success >= threshold [m]; None when even ``low`` fails."""
    probes: tuple[tuple[float, float], ...]
    """(height [m], success rate) in probing order."""


def max_step_height(
    success_at: Callable[[float], float],
    low: float = STEP_SEARCH_RANGE[0],
    high: float = STEP_SEARCH_RANGE[1],
    tolerance: float = 0.01,
    threshold: float = 0.5,
) -> StepHeightSearch:
    """Bisection for the largest single-step height whose success rate is >= ``threshold``.

    Assumes success falls with height. Probes ``low`` and ``high`` first (``high`` passing returns it:
    the search range is the limit), then halves [pass, fail] until it is at most ``tolerance`` wide and
    returns its passing end, so a sharp threshold t is found within ``tolerance`` below it. A noisy
    success estimate can misplace heights whose true rate is within the noise of ``threshold``.
    """
    if not 0 < low < high:
        raise ValueError(f"need 0 < low < high, got low={low}, high={high}")
    if tolerance <= 0:
        raise ValueError(f"tolerance must be > 0, got {tolerance}")
    if not 0 < threshold <= 1:
        raise ValueError(f"threshold must be in (0, 1], got {threshold}")
    probes: list[tuple[float, float]] = []

    def passes(height: float) -> bool:
        rate = float(success_at(height))
        probes.append((height, rate))
        return rate >= threshold

    if not passes(low):
        return StepHeightSearch(None, tuple(probes))
    if passes(high):
        return StepHeightSearch(high, tuple(probes))
    good, bad = low, high
    while bad - good > tolerance:
        mid = round((good + bad) / 2, 6)
        good, bad = (mid, bad) if passes(mid) else (good, mid)
    return StepHeightSearch(good, tuple(probes))


def single_step_success(
    spec: PolicySpec, cfg: EvalCfg, device: str = "cpu", record: list[HeightResult] | None = None
) -> Callable[[float], float]:
    """success_at(height) for :func:`max_step_height`: ``cfg.episodes`` episodes on the single-step terrain;
    each probe's whole :class:`HeightResult` (climbs, falls, NaN or diverged resets) is appended to ``record``
    when given."""

    def success_at(height: float) -> float:
        one = dataclasses.replace(cfg, riser_heights=(height,), num_steps=1)
        result = evaluate_policies([spec], one, device)[0].heights[0]
        if record is not None:
            record.append(result)
        return result.success_rate

    return success_at


# =================================================================================================
# joint trace through the walk-to-stairs transition (prior-knowledge seed, Fig. 4)
# =================================================================================================

SAGITTAL_JOINTS = ("hip_pitch", "knee", "ankle")
"""Joint-name suffixes of the sagittal-plane joints that Fig. 4 plots (those the robot has)."""


def single_episode_env(
    spec: PolicySpec, riser_height: float, seconds: float | None, seed: int = 0, device: str = "cpu"
):
    """(env, policy) for one episode of one world on the task's staircase of ``riser_height``: the env built,
    the policy loaded onto it, the world reset (the staircase is placed at reset). ``seconds`` None: the task's
    episode length."""
    from newton_stairs.env import StairsEnv

    cfg = EvalCfg(riser_heights=(riser_height,), episodes=1, seed=seed, episode_length_s=seconds, max_envs=1)
    env = StairsEnv(eval_env_cfg(spec.task_cfg, cfg), device)
    policy = as_policy(spec.policy) if spec.policy is not None else load_policy(spec.checkpoint, env)
    env.reset(np.zeros(1, dtype=np.int32), seed)
    return env, policy


def play_episode(env, policy: Callable, visit: Callable[[float], None]) -> tuple[bool, bool]:
    """Runs world 0's episode to its end, calling ``visit(t)`` [s] with the state before every control step;
    returns (fell, climbed)."""
    import torch

    with torch.inference_mode():
        obs = env.get_observations()
        for step in range(env.max_episode_length):
            visit(step * env.dt)
            obs, _, dones, _ = env.step(policy(obs))
            if bool(dones[0]):  # the world was reset within this step: its state is the next episode's
                return bool(env.terminated.numpy()[0]), bool(env.last_climbed.numpy()[0])
    return False, bool(env.climbed.numpy()[0])


def record_trace(
    spec: PolicySpec, riser_height: float, seconds: float = 8.0, seed: int = 0, device: str = "cpu"
) -> dict:
    """One episode of one world on the task's staircase of ``riser_height``: per control step the time, base x,
    and the angle [rad] and torque [N m] of every sagittal joint (both legs), until the episode ends.

    Returns a JSON-ready dict: ``time``, ``base_x``, ``joints`` (names), ``angle`` / ``torque`` (steps x
    joints), ``first_riser_x`` and ``last_riser_x`` [m] (the transition), ``fell``, ``climbed``.
    """
    import warp as wp

    env, policy = single_episode_env(spec, riser_height, seconds, seed, device)
    names = env.robot.action_joints
    columns = [i for i, n in enumerate(names) if n.endswith(SAGITTAL_JOINTS)]
    joint_pos, joint_torque = wp.to_torch(env.joint_pos), wp.to_torch(env.joint_torque)
    base = wp.to_torch(env.base_pose)
    rows = []

    def visit(t: float) -> None:
        rows.append((t, float(base[0, 0]), joint_pos[0, columns].tolist(), joint_torque[0, columns].tolist()))

    fell, climbed = play_episode(env, policy, visit)
    level = env.terrain.levels[0]
    return {
        "riser_height": riser_height,
        "control_dt": env.dt,
        "joints": [names[i] for i in columns],
        "time": [r[0] for r in rows],
        "base_x": [r[1] for r in rows],
        "angle": [r[2] for r in rows],
        "torque": [r[3] for r in rows],
        "first_riser_x": float(level.first_riser_x),
        "last_riser_x": float(level.last_riser_x),
        "fell": fell,
        "climbed": climbed,
    }


def plot_trace(traces: dict[str, dict], path: Path) -> None:
    """Fig. 4 layout: a row of joint angles and a row of joint torques per sagittal joint, one line per
    policy (its first leg), with the stair phase (base past the first riser) shaded per policy."""
    from matplotlib.figure import Figure

    joints = sorted(
        {n.split("_", 1)[1] for t in traces.values() for n in t["joints"]}, key=lambda j: SAGITTAL_JOINTS.index(j)
    )
    fig = Figure(figsize=(3.2 * len(joints), 5.2), layout="constrained")
    axes = fig.subplots(2, len(joints), squeeze=False, sharex=True)
    for k, (label, t) in enumerate(traces.items()):
        time, x = np.asarray(t["time"]), np.asarray(t["base_x"])
        angle, torque = np.asarray(t["angle"]).reshape(len(time), -1), np.asarray(t["torque"]).reshape(len(time), -1)
        on_stairs = time[x >= t["first_riser_x"]]
        for c, joint in enumerate(joints):
            names = [n for n in t["joints"] if n.endswith(joint)]
            if not names:
                continue
            column = t["joints"].index(names[0])
            color = f"C{k}"
            axes[0, c].plot(time, angle[:, column], color=color, label=label)
            axes[1, c].plot(time, torque[:, column], color=color)
            for row in (0, 1):
                if on_stairs.size:
                    axes[row, c].axvspan(on_stairs[0], time[-1], color=color, alpha=0.08)
            axes[0, c].set_title(f"{names[0].split('_', 1)[0]} {joint.replace('_', ' ')}")
    for c in range(len(joints)):
        axes[0, c].set_ylabel("angle [rad]")
        axes[1, c].set_ylabel("torque [N m]")
        axes[1, c].set_xlabel("time [s]")
    axes[0, 0].legend(fontsize="small")
    fig.suptitle("Walk-to-stairs transition (shaded: base past the first riser)")
    fig.savefig(path, dpi=120)


def record_gate_trace(
    spec: PolicySpec, riser_height: float, seconds: float | None = None, seed: int = 0, device: str = "cpu"
) -> dict:
    """The contact-guided seed's fig. 3 (contact-trigger activation at the risers) for one episode of one world
    of the wheeled biped on the staircase of ``riser_height``: per control step the time, base x, each wheel's
    horizontal and vertical contact force ``f_xy``, ``f_z`` [N] (what eqs. 4-5 read; Newton's contact sensor)
    and ``gate_up``, ``gate_down`` and the BC weight ``w`` (eq. 6) as the env's gate kernel computed them on
    the device, until the episode ends (``seconds``; None: the task's episode length).

    Every policy of the wheeled task has them (the env computes the gates for any algo; only gated PPO-BC
    trains with them). Returns a JSON-ready dict: ``checkpoint``, ``time``, ``base_x``, ``f_xy`` / ``f_z``
    (steps x wheels), ``gate_up``, ``gate_down``, ``w``, ``tau_up`` / ``tau_down`` (the ramps' thresholds [N]),
    ``riser_x`` (every riser's x [m]), ``fell``, ``climbed``, ``summary`` (:func:`gate_summary`). Raises
    ConfigError (``checkpoint``) for a biped policy.
    """
    check(
        spec.task_cfg.robot.kind == "wheeled_biped",
        "checkpoint",
        f"{spec.name}: contact gates exist for the wheeled biped only, not for {spec.task_cfg.task}",
    )
    env, policy = single_episode_env(spec, riser_height, seconds, seed, device)
    rows = []

    def visit(t: float) -> None:
        # before the step at t the buffers hold the previous step's contact and gates, i.e. the state at t;
        # t = 0 (just reset) has no contact solve behind it yet. env.out alternates between two buffer sets
        # (the step flips them): read it anew each time
        if t > 0.0:
            f = env.scene.contact_forces.numpy()[0].astype(np.float64)
            rows.append((t, float(env.base_pose.numpy()[0, 0]), np.hypot(f[:, 0], f[:, 1]), np.abs(f[:, 2]),
                         env.out["bc_weight"].numpy()[0].astype(np.float64)))  # fmt: skip

    fell, climbed = play_episode(env, policy, visit)
    level, g = env.terrain.levels[0], env.cfg.gates
    bc = np.array([r[4] for r in rows]).reshape(-1, 3)  # [w, gate_up, gate_down] (the env's bc_weight layout)
    return {
        "checkpoint": None if spec.checkpoint is None else str(spec.checkpoint),
        "riser_height": riser_height,
        "control_dt": env.dt,
        "wheels": ["left", "right"],
        "time": [r[0] for r in rows],
        "base_x": [r[1] for r in rows],
        "f_xy": [r[2].tolist() for r in rows],
        "f_z": [r[3].tolist() for r in rows],
        "w": bc[:, 0].tolist(),
        "gate_up": bc[:, 1].tolist(),
        "gate_down": bc[:, 2].tolist(),
        "tau_up": [v * env.robot_weight for v in g.tau_up],
        "tau_down": [v * env.robot_weight for v in g.tau_down],
        "riser_x": [float(level.first_riser_x + i * level.tread_depth) for i in range(level.num_steps)],
        "fell": fell,
        "climbed": climbed,
        "summary": gate_summary([r[3] for r in rows], bc),
    }


def gate_summary(f_z: Sequence[np.ndarray], bc: np.ndarray) -> dict:
    """Counts of one gate trace: recorded steps, steps with no wheel on the ground (both ``f_z`` = 0), steps
    with gate_up > 0 and with gate_down = 1, and the mean of w (``bc``: rows of [w, gate_up, gate_down])."""
    lifted = np.asarray(f_z).reshape(len(bc), -1).max(axis=1) <= 0 if len(bc) else np.zeros(0, bool)
    return {
        "steps": len(bc),
        "steps_no_wheel_contact": int(lifted.sum()),
        "steps_gate_up_active": int((bc[:, 1] > 0).sum()),
        "steps_gate_down_full": int((bc[:, 2] >= 1).sum()),
        "mean_w": float(bc[:, 0].mean()) if len(bc) else None,
    }


GATE_PLOT_WINDOW_S = 0.2
"""Width of the moving mean drawn over the per-step gates [s]: per control step the wheels of a policy whose
actions alternate from step to step touch down and lift off, and the gates follow them."""


def _moving_mean(values: np.ndarray, width: int) -> np.ndarray:
    """Centred moving mean of ``width`` samples (fewer at the ends, and for a series shorter than ``width``)."""
    if values.size == 0:
        return values
    kernel = np.ones(min(max(1, width), values.size))
    return np.convolve(values, kernel, "same") / np.convolve(np.ones_like(values), kernel, "same")


def plot_gate_trace(traces: dict[str, dict], path: Path) -> None:
    """Fig. 3 layout, one column per policy, over time: base x with the risers, the larger wheel's horizontal
    contact force with the gate_up ramp's thresholds, its vertical force with gate_down's, and w (eq. 6) per
    control step with the moving means of w, gate_up and gate_down; dotted lines mark the base passing a riser."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4.4 * len(traces), 8.0), layout="constrained")
    axes = fig.subplots(4, len(traces), squeeze=False, sharex="col")
    for c, (label, t) in enumerate(traces.items()):
        time, x = np.asarray(t["time"]), np.asarray(t["base_x"])
        width = round(GATE_PLOT_WINDOW_S / t["control_dt"])
        axes[0, c].plot(time, x, color="k", lw=1.0)
        for riser in t["riser_x"]:
            axes[0, c].axhline(riser, color="grey", ls="--", lw=0.6)
        axes[0, c].set_ylabel("base x [m] (dashed: risers)")
        panels = (("f_xy", "tau_up", "max wheel f_xy [N]"), ("f_z", "tau_down", "max wheel f_z [N]"))
        for row, (key, tau, ylabel) in enumerate(panels, start=1):
            force = np.asarray(t[key]).reshape(len(time), -1).max(axis=1)
            axes[row, c].plot(time, force, color="C0", lw=0.5)
            for v in t[tau]:
                axes[row, c].axhline(v, color="k", ls="--", lw=0.6)
            axes[row, c].set_ylabel(ylabel)
        axes[3, c].plot(time, t["w"], color="0.75", lw=0.5, label="w per step")
        for key, color in (("w", "k"), ("gate_up", "C3"), ("gate_down", "C0")):
            mean = _moving_mean(np.asarray(t[key], dtype=float), width)
            axes[3, c].plot(time, mean, color=color, lw=1.2, label=f"{key}, {GATE_PLOT_WINDOW_S:g} s mean")
        axes[3, c].set_ylim(-0.05, 2.1)
        axes[3, c].set_ylabel("gates, BC weight w")
        axes[3, c].set_xlabel("time [s]")
        # the first step the base is past each riser it reaches, marked in every panel of the column
        crossings = [time[np.argmax(x >= riser)] for riser in t["riser_x"] if (x >= riser).any()]
        for row in range(4):
            for when in crossings:
                axes[row, c].axvline(when, color="grey", ls=":", lw=0.8)
        outcome = "climbed" if t["climbed"] else "fell" if t["fell"] else "did not climb"
        axes[0, c].set_title(f"{label} ({100 * t['riser_height']:g} cm risers, {outcome})", fontsize="medium")
    axes[3, 0].legend(fontsize="x-small", loc="upper right")
    fig.suptitle("Wheel contact and the contact gates (eqs. 4-6) through one episode (dotted: base passes a riser)")
    fig.savefig(path, dpi=120)


def write_gate_trace(
    specs: Sequence[PolicySpec], riser_height: float, out_dir: Path, seconds: float | None = None, seed: int = 0,
    device: str = "cpu",
) -> list[Path]:  # fmt: skip
    """gates.json ({policy name: record_gate_trace}) and gates.png (plot_gate_trace) in ``out_dir``."""
    traces = {spec.name: record_gate_trace(spec, riser_height, seconds, seed, device) for spec in specs}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = [out_dir / "gates.json", out_dir / "gates.png"]
    files[0].write_text(json.dumps(traces) + "\n")
    plot_gate_trace(traces, files[1])
    return files


# =================================================================================================
# report
# =================================================================================================


def _pct(rate: float) -> str:
    return f"{100 * rate:.1f}"


def _cell(h: HeightResult) -> str:
    return f"{_pct(h.success_rate)} [{_pct(h.interval[0])}, {_pct(h.interval[1])}]"


def _cm(height: float) -> str:
    return f"{100 * height:g} cm"


@dataclass(frozen=True)
class SeedSummary:
    """One method's success rate at one height over its policies (seeds)."""

    mean: float
    std: float
    """Sample standard deviation of the seeds' rates."""
    policies: int
    interval: tuple[float, float]
    """Student-t 95 % interval of the mean over seeds (:func:`seed_interval`)."""


def method_summary(results: Sequence[EvalResult]) -> dict[str, list[SeedSummary]]:
    """Methods with several policies (seeds): per height the mean, sample std and t interval of their rates."""
    by_method: dict[str, list[EvalResult]] = {}
    for r in results:
        by_method.setdefault(r.method, []).append(r)
    summary = {}
    for method, group in by_method.items():
        if len(group) < 2:
            continue
        rates = np.array([[h.success_rate for h in r.heights] for r in group])
        summary[method] = [
            SeedSummary(float(column.mean()), float(column.std(ddof=1)), len(group), seed_interval(column))
            for column in rates.T
        ]
    return summary


def _setting(results: Sequence[EvalResult], key: str) -> str:
    """A setting's value, or its values in order of first appearance (``a / b``) when the rows differ
    (a report merged from several evaluations, e.g. of different devices)."""
    values = list(dict.fromkeys(str(r.settings.get(key)) for r in results))
    return " / ".join(values)


def format_markdown(results: Sequence[EvalResult]) -> str:
    heights = [h.riser_height for h in results[0].heights]
    s = {key: _setting(results, key) for key in dict.fromkeys(k for r in results for k in r.settings)}
    # reports written before the setting existed acted with the mean
    actions = s.get("actions", "mean").replace("None", "mean").replace("mean", "each policy's mean")
    actions = actions.replace("sampled", "sampled from each policy's Gaussian, as in training")
    walls = "" if "wall_height" not in s else f", side walls {s['wall_height']} m above the landing (0: none)"
    # reports written before the setting existed had a 2 m landing that ended in a drop
    walls += f", a {s.get('top_length', '2.0')} m top landing"
    # reports written before these settings existed do not say them
    frame = f" ({s['command_frame']} frame)" if "command_frame" in s else ""
    if "heading_stiffness" in s:
        frame += f", heading hold k = {s['heading_stiffness']} 1/s (0: off)"
    if "lane_lookahead" in s:
        frame += f", lane keeping {s['lane_lookahead']} m ahead (0: off)"
    lines = [
        "# Stair evaluation",
        "",
        f"{s.get('episodes_per_height')} episodes per height and policy, {s.get('episode_length_s')} s each, "
        f"forward command {s.get('lin_vel_x_range')} m/s{frame}, {s.get('num_steps')} riser(s) with "
        f"{s.get('tread_depth')} m treads{walls}, seed {s.get('seed')}, {s.get('num_envs')} worlds on "
        f"{s.get('device')}; actions: {actions}. "
        "Success: climbed onto the top landing (base past the last riser, every wheel or foot on the landing) "
        "and no fall until the time-out.",
        "",
        "## Success rate [%] (Wilson 95 % interval)",
        "",
        "| policy | " + " | ".join(_cm(h) for h in heights) + " |",
        "|---|" + "---|" * len(heights),
    ]
    lines += [f"| {r.name} | " + " | ".join(_cell(h) for h in r.heights) + " |" for r in results]
    summary = method_summary(results)
    if summary:
        lines += [
            "",
            "## Per method over seeds: mean +- std of the seeds' success rates [%] [Student-t 95 % interval of the "
            "mean]",
            "",
        ]
        lines += [
            "| method | seeds | " + " | ".join(_cm(h) for h in heights) + " |",
            "|---|---|" + "---|" * len(heights),
        ]
        for method, cells in summary.items():
            row = " | ".join(
                f"{_pct(c.mean)} +- {_pct(c.std)} [{_pct(c.interval[0])}, {_pct(c.interval[1])}]" for c in cells
            )
            lines.append(f"| {method} | {cells[0].policies} | {row} |")
    lines += [
        "",
        "## Per height",
        "",
        "| policy | task | riser [m] | trials | successes | success [%] | 95 % interval [%] | climbed | falls "
        "| NaN or diverged resets | time to climb [s] | COT (eq. 10) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        for h in r.heights:
            climb = "-" if h.time_to_climb is None else f"{h.time_to_climb:.2f}"
            cot = "-" if h.cost_of_transport is None else f"{h.cost_of_transport:.3f}"
            lines.append(
                f"| {r.name} | {r.task} | {h.riser_height:.2f} | {h.trials} | {h.successes} | {_pct(h.success_rate)} "
                f"| {_pct(h.interval[0])}-{_pct(h.interval[1])} | {h.climbed} | {h.falls} | {h.nonfinite} | {climb} "
                f"| {cot} |"
            )
    overflowed = [f"{r.name} ({r.solver_overflows})" for r in results if r.solver_overflows]
    if overflowed:
        lines += [
            "",
            "A solver buffer overflowed (contacts or constraint rows dropped) in these policies' world-substeps: "
            + ", ".join(overflowed)
            + ".",
        ]
    return "\n".join(lines) + "\n"


def plot_success(results: Sequence[EvalResult], path: Path) -> None:
    """Grouped bars: success [%] per riser height, one bar per policy, Wilson 95 % error bars."""
    from matplotlib.figure import Figure  # no pyplot: no global backend state, renders with Agg

    heights = [h.riser_height for h in results[0].heights]
    x = np.arange(len(heights))
    width = 0.8 / len(results)
    fig = Figure(figsize=(max(5.0, 1.6 * len(heights) + 0.4 * len(results)), 3.8), layout="constrained")
    ax = fig.add_subplot()
    for k, r in enumerate(results):
        rate = np.array([h.success_rate for h in r.heights]) * 100
        low = np.array([h.interval[0] for h in r.heights]) * 100
        high = np.array([h.interval[1] for h in r.heights]) * 100
        offset = (k - (len(results) - 1) / 2) * width
        ax.bar(x + offset, rate, width, label=r.name, yerr=[rate - low, high - rate], capsize=3)
    ax.set_xticks(x, [_cm(h) for h in heights])
    ax.set_xlabel("riser height")
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    ax.set_title("Stair success (Wilson 95 % interval)")
    fig.legend(loc="outside right upper", fontsize="small")
    fig.savefig(path, dpi=120)


def write_report(results: Sequence[EvalResult], out_dir: Path) -> list[Path]:
    """Writes eval.json, eval.md and eval.png (matplotlib) into ``out_dir``; returns the files."""
    if not results:
        raise ValueError("no results to report")
    if len({tuple(h.riser_height for h in r.heights) for r in results}) != 1:
        raise ValueError("all results must share the same riser heights")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = [out_dir / "eval.json", out_dir / "eval.md", out_dir / "eval.png"]
    report = {"results": [r.to_json() for r in results]}
    summary = method_summary(results)
    if summary:
        report["methods"] = {
            method: [dataclasses.asdict(c) | {"interval": list(c.interval)} for c in cells]
            for method, cells in summary.items()
        }
    files[0].write_text(json.dumps(report, indent=2) + "\n")
    files[1].write_text(format_markdown(results))
    plot_success(results, files[2])
    return files
