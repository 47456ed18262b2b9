"""Resumable experiment pipelines: one command per seed's experiment, re-run to continue.

``newton-stairs reproduce contact-guided`` trains the wheels-held teacher, then per seed the ppo, ppo-bc
and gated-ppo-bc students (with the teacher's final checkpoint), then evaluates the students at the
given riser heights into ``<root>/eval`` (eval.json, eval.md, eval.png).

``newton-stairs sweep perception`` trains one biped-stairs policy per height-scan length P_x and bisects
its largest single step (:func:`~newton_stairs.evaluation.max_step_height`) into ``<root>/report``
(``px<P_x>.json`` per P_x, ``sweep.json`` and ``sweep.png``: max step height vs P_x, fig. 3 of the
prior-knowledge seed).

Skip / resume rules, per stage (each prints one status line with its wall time):

- a training stage is *finished* when its run folder's newest checkpoint stores ``iter >= iterations - 1``
  (``skipped``); a run folder with an older checkpoint is continued by the runner's resume (``resumed``);
  an empty one is trained from scratch (``ran``);
- the evaluation stage is finished when ``<root>/eval/eval.json`` lists exactly the checkpoints, heights
  and episodes it would evaluate; a P_x measurement is finished when its ``px<P_x>.json`` names the same
  checkpoint and search settings. Retraining a run further therefore re-runs what depends on it.

``--minutes`` is a wall budget for the whole invocation: a stage that would start after the budget is
spent is not started (``deferred``), the command exits 3, and the next invocation continues from there. A
stage that has started is never cut short, so keep ``--iterations`` small enough for one stage to fit.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from newton_stairs.config import REPO_ROOT, AlgoCfg, EnvCfg, biped_stairs, check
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

    run_dir = cfg.resolved_run_dir
    last = latest_checkpoint(run_dir) if run_dir.is_dir() else None
    done = last is not None and checkpoint_iteration(last) >= cfg.max_iterations - 1
    if done:
        _status(progress, stage, "skipped", 0.0, f"finished: {last}")
        return last
    if budget.spent():
        budget.deferred.append(stage)
        _status(progress, stage, "deferred", 0.0, "the --minutes budget is spent")
        return None
    start = time.monotonic()
    runner.train(cfg, env_cfg=env_cfg)
    final = latest_checkpoint(run_dir)
    _status(progress, stage, "ran" if last is None else "resumed", time.monotonic() - start, f"-> {final}")
    return final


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
    save_interval: int = 100
    algo_cfg: AlgoCfg = AlgoCfg()
    eval: EvalCfg = field(default_factory=EvalCfg)

    def __post_init__(self):
        check(len(self.seeds) > 0, "seeds", "needs at least one seed")
        check(len(set(self.seeds)) == len(self.seeds), "seeds", f"must not repeat a seed, got {self.seeds}")
        check(self.iterations > 0, "iterations", f"must be > 0, got {self.iterations}")
        check(self.minutes is None or self.minutes > 0, "minutes", f"must be > 0, got {self.minutes}")
        check(self.num_envs > 0, "num_envs", f"must be > 0, got {self.num_envs}")


def reproduce_contact_guided(cfg: ReproduceCfg, progress: Callable[[str], None] = print) -> int:
    """Teacher -> students per seed -> evaluation of the students; returns the exit code (0 or 3)."""
    from newton_stairs.evaluation import checkpoint_spec, evaluate_policies, write_report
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
    teacher_cfg = TrainCfg(
        task="wheeled-stairs", algo="teacher", seed=cfg.teacher_seed, run_dir=root / "teacher", **common
    )
    teacher = train_stage("teacher", teacher_cfg, budget, progress)
    students: list[tuple[str, Path]] = []
    for seed in cfg.seeds:
        for algo in STUDENT_ALGOS:
            stage = f"{algo}/seed{seed}"
            if algo != "ppo" and teacher is None:
                budget.deferred.append(stage)
                _status(progress, stage, "deferred", 0.0, "needs the teacher's final checkpoint")
                continue
            student_cfg = TrainCfg(
                task="wheeled-stairs",
                algo=algo,
                seed=seed,
                run_dir=root / algo / f"seed{seed}",
                teacher_checkpoint=None if algo == "ppo" else teacher,
                **common,
            )
            final = train_stage(stage, student_cfg, budget, progress)
            if final is not None:
                students.append((stage, final))
    if budget.deferred:
        _status(progress, "eval", "deferred", 0.0, f"{len(budget.deferred)} stage(s) unfinished; run again")
        return BUDGET_SPENT
    out = root / "eval"
    if _eval_finished(out / "eval.json", [p for _, p in students], cfg.eval):
        _status(progress, "eval", "skipped", 0.0, f"finished: {out / 'eval.json'}")
        return 0
    if budget.spent():
        _status(progress, "eval", "deferred", 0.0, "the --minutes budget is spent")
        return BUDGET_SPENT
    start = time.monotonic()
    specs = [checkpoint_spec(path, name) for name, path in students]
    results = evaluate_policies(specs, cfg.eval, resolve_device(cfg.device), progress=progress)
    write_report(results, out)
    _status(progress, "eval", "ran", time.monotonic() - start, f"-> {out}")
    return 0


def _eval_finished(report: Path, checkpoints: Sequence[Path], cfg: EvalCfg) -> bool:
    if not report.is_file():
        return False
    results = json.loads(report.read_text())["results"]
    same_settings = all(
        [h["riser_height"] for h in r["heights"]] == list(cfg.riser_heights)
        and r["settings"].get("episodes_per_height") == cfg.episodes
        for r in results
    )
    return same_settings and [r["checkpoint"] for r in results] == [str(p) for p in checkpoints]


# =================================================================================================
# prior-knowledge seed: perception sweep
# =================================================================================================


@dataclass(frozen=True)
class SweepCfg:
    """``newton-stairs sweep perception``."""

    root: Path = REPO_ROOT / "runs" / "sweep" / "perception"
    px: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25)
    iterations: int = 1500
    seed: int = 0
    num_envs: int = 4096
    device: str = "auto"
    save_interval: int = 100
    algo_cfg: AlgoCfg = AlgoCfg()
    eval: EvalCfg = field(default_factory=EvalCfg)
    """Episodes, seed, tread, speed and episode length of every single-step probe."""
    low: float = 0.05
    high: float = 0.50
    tolerance: float = 0.01
    threshold: float = 0.5

    def __post_init__(self):
        check(len(self.px) > 0, "px", "needs at least one P_x")
        check(len(set(self.px)) == len(self.px), "px", f"must not repeat a value, got {self.px}")
        for px in self.px:
            check(0 <= px <= 1.25, "px", f"each must be in [0, 1.25] m, got {px}")
        check(self.iterations > 0, "iterations", f"must be > 0, got {self.iterations}")
        check(self.num_envs > 0, "num_envs", f"must be > 0, got {self.num_envs}")
        check(0.05 <= self.low < self.high <= 0.50, "low", f"need 0.05 <= low < high <= 0.50 m, got {self.low}")
        check(self.tolerance > 0, "tolerance", f"must be > 0, got {self.tolerance}")
        check(0 < self.threshold <= 1, "threshold", f"must be in (0, 1], got {self.threshold}")


def sweep_perception(cfg: SweepCfg, progress: Callable[[str], None] = print) -> int:
    """Per P_x: train, bisect the max single step; then sweep.json + sweep.png. Returns the exit code."""
    from newton_stairs.evaluation import PolicySpec, max_step_height, single_step_success
    from newton_stairs.runner import resolve_device

    budget = Budget(None)
    root, report = Path(cfg.root), Path(cfg.root) / "report"
    report.mkdir(parents=True, exist_ok=True)
    device = resolve_device(cfg.device)
    search = {"low": cfg.low, "high": cfg.high, "tolerance": cfg.tolerance, "threshold": cfg.threshold}
    rows = []
    for px in cfg.px:
        name = f"px{px:g}"
        env_cfg = dataclasses.replace(biped_stairs(height_scan_px=px), num_envs=cfg.num_envs, seed=cfg.seed)
        train_cfg = TrainCfg(
            task="biped-stairs",
            algo="ppo",
            num_envs=cfg.num_envs,
            max_iterations=cfg.iterations,
            seed=cfg.seed,
            device=cfg.device,
            run_dir=root / name,
            save_interval=cfg.save_interval,
            algo_cfg=cfg.algo_cfg,
        )
        checkpoint = train_stage(f"train/{name}", train_cfg, budget, progress, env_cfg=env_cfg)
        path = report / f"{name}.json"
        measured = {
            "px": px,
            "checkpoint": str(checkpoint),
            "episodes": cfg.eval.episodes,
            "eval_seed": cfg.eval.seed,
            **search,
        }
        if path.is_file() and {k: v for k, v in json.loads(path.read_text()).items() if k in measured} == measured:
            row = json.loads(path.read_text())
            _status(progress, f"measure/{name}", "skipped", 0.0, f"finished: {path}")
        else:
            start = time.monotonic()
            spec = PolicySpec(name, biped_stairs(height_scan_px=px), checkpoint=checkpoint, method="ppo")
            found = max_step_height(single_step_success(spec, cfg.eval, device), **search)
            row = measured | {"max_step_height": found.height, "probes": [list(p) for p in found.probes]}
            path.write_text(json.dumps(row, indent=2) + "\n")
            _status(progress, f"measure/{name}", "ran", time.monotonic() - start, f"-> {path}")
        rows.append(row)
    files = write_sweep_report(rows, report)
    progress(f"wrote {', '.join(str(f) for f in files)}")
    return 0


def write_sweep_report(rows: Sequence[dict], out_dir: Path) -> list[Path]:
    """sweep.json (the per-P_x rows) and sweep.png: max single-step height vs P_x (None plotted at 0, as x)."""
    from matplotlib.figure import Figure

    files = [Path(out_dir) / "sweep.json", Path(out_dir) / "sweep.png"]
    files[0].write_text(json.dumps({"results": list(rows)}, indent=2) + "\n")
    fig = Figure(figsize=(5.0, 3.6), layout="constrained")
    ax = fig.add_subplot()
    px = [r["px"] for r in rows]
    height = [100 * r["max_step_height"] if r["max_step_height"] is not None else math.nan for r in rows]
    ax.plot(px, height, "o-", label="max step height")
    failed = [p for p, r in zip(px, rows, strict=True) if r["max_step_height"] is None]
    if failed:
        ax.plot(failed, [0.0] * len(failed), "x", color="tab:red", label=f"< {100 * rows[0]['low']:g} cm")
    ax.set_xlabel("height scan length P_x [m]")
    ax.set_ylabel("max single-step height [cm]")
    ax.set_title(f"Max single step (>= {100 * rows[0]['threshold']:g} % success)")
    ax.legend(fontsize="small")
    fig.savefig(files[1], dpi=120)
    return files
