"""Termination-penalty ablation on CPU: the wheels-held teacher trained with and without the one-shot fall
penalty (``RewardCfg.termination_penalty``), then both learning curves in one JSON + PNG.

    python tools/termination_ablation.py --penalties 0 -5 --iterations 150 --num-envs 64 \
        --out results/termination_penalty_cpu

Without the penalty a falling robot's per-step reward is negative under the minimal reward, so PPO learns
to end episodes early: the mean episode length falls while the return rises. With it the episodes stop
shortening. Runs go to runs/termination_ablation/pen<value>; the curves come from tools/training_curves.py.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import tyro

from newton_stairs.config import REPO_ROOT


@dataclass
class Args:
    penalties: tuple[float, ...] = (0.0, -5.0)
    iterations: int = 150
    num_envs: int = 64
    device: str = "cpu"
    root: Path = REPO_ROOT / "runs" / "termination_ablation"
    out: Path = REPO_ROOT / "results" / "termination_penalty_cpu"


def main(args: Args) -> None:
    from newton_stairs.config import TASKS
    from newton_stairs.runner import TrainCfg, train

    runs = []
    for penalty in args.penalties:
        run = args.root / f"pen{penalty:g}"
        cfg = TrainCfg(
            task="wheeled-stairs",
            algo="teacher",
            num_envs=args.num_envs,
            max_iterations=args.iterations,
            device=args.device,
            run_dir=run,
            save_interval=args.iterations,
        )
        env = TASKS["wheeled-stairs-teacher"]()
        env = dataclasses.replace(env, rewards=dataclasses.replace(env.rewards, termination_penalty=penalty))
        train(cfg, env_cfg=env)
        runs.append(run)
    curves = [sys.executable, str(REPO_ROOT / "tools" / "training_curves.py"), *map(str, runs), "--out", str(args.out)]
    subprocess.run(curves, check=True)


if __name__ == "__main__":
    main(tyro.cli(Args))
