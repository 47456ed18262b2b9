"""Constraint rows a policy's worlds use, to size ``SimCfg.njmax`` (``scene.DEFAULT_NJMAX``).

    python tools/solver_capacity.py --checkpoint results/campaign_2026-12-17e_h100/checkpoints/px0.75/model_6525.pt \
        --riser-range 0.02 0.30 --worlds 64 --steps 400 --njmax 256 --json capacity.json

Runs a checkpoint on its run's training env (curriculum terrain, levels drawn up to ``--init-level-max``; actions
sampled from the policy's Gaussian, as in training) with MuJoCo Warp's constraint-row capacity set to ``--njmax``
(above any use, so nothing is dropped) and reads each world's constraint rows (``nefc``) after every
control step (its last substep). Prints the peak per world (max, 99th percentile, median), the control steps whose
busiest world needs more than 64, 96 or 128 rows (Newton sizes the biped's rows at 64), and the world-substeps in
which a solver buffer overflowed all the same (``scene.solver_overflows``, every substep). ``--json`` writes them.
Exit 2 on bad input.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from newton_stairs.config import ConfigError, check, tool_main

THRESHOLDS = (64, 96, 128)
"""Row counts [rows per world] the report counts control steps above."""


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: Path
    """rsl-rl model_<it>.pt of a run folder (its config.json gives the task and env)."""
    worlds: int = 64
    """Worlds."""
    steps: int = 400
    """Control steps."""
    njmax: int = 256
    """Constraint rows per world to run with (``sim.njmax``); above the peak, so no row is dropped."""
    riser_range: tuple[float, float] | None = None
    """The curriculum's lowest and highest riser [m] (``terrain.riser_range``); default the run's."""
    init_level_max: int = 0
    """Highest initial terrain level (``terrain.init_level_max``): 9 starts worlds on every level."""
    seed: int = 0
    """Env seed and torch's action-noise seed."""
    json: Path | None = None
    """Also write the report as JSON here."""


def probe(args: Args) -> dict:
    import numpy as np
    import torch

    from newton_stairs.env import StairsEnv
    from newton_stairs.evaluation import checkpoint_spec, load_policy

    check(args.worlds >= 1, "worlds", f"must be >= 1, got {args.worlds}")
    check(args.steps >= 1, "steps", f"must be >= 1, got {args.steps}")
    check(args.njmax >= 1, "njmax", f"must be >= 1, got {args.njmax}")
    spec = checkpoint_spec(args.checkpoint)
    cfg = spec.task_cfg
    check(
        0 <= args.init_level_max < cfg.terrain.num_levels,
        "init_level_max",
        f"must be in [0, {cfg.terrain.num_levels - 1}], got {args.init_level_max}",
    )
    terrain = dataclasses.replace(cfg.terrain, init_level_max=args.init_level_max)
    if args.riser_range is not None:
        try:
            terrain = dataclasses.replace(terrain, riser_range=tuple(args.riser_range))
        except ConfigError as err:
            raise ConfigError("riser_range", err.message) from None
    cfg = dataclasses.replace(
        cfg,
        num_envs=args.worlds,
        seed=args.seed,
        terrain=terrain,
        sim=dataclasses.replace(cfg.sim, njmax=args.njmax),
    )
    env = StairsEnv(cfg, "cpu")
    data = env.scene.solver.mjw_data
    policy = load_policy(args.checkpoint, env, sample=True)
    torch.manual_seed(args.seed)
    rows = np.zeros((args.steps, args.worlds), np.int64)
    with torch.inference_mode():
        obs = env.get_observations()
        for step in range(args.steps):
            obs, _, _, _ = env.step(policy(obs))
            rows[step] = data.nefc.numpy()
    peak = rows.max(0)
    busiest = rows.max(1)
    return {
        "checkpoint": str(args.checkpoint),
        "task": cfg.task,
        "worlds": args.worlds,
        "steps": args.steps,
        "njmax": int(data.njmax),
        "riser_range": list(cfg.terrain.riser_range),
        "init_level_max": args.init_level_max,
        "peak_rows": {"max": int(peak.max()), "p99": float(np.percentile(peak, 99)), "median": float(np.median(peak))},
        "steps_above": {str(t): int((busiest > t).sum()) for t in THRESHOLDS},
        "overflowing_world_substeps": int(env.scene.solver_overflows.numpy()[0]),
    }


def main(args: Args) -> None:
    report = probe(args)
    peak = report["peak_rows"]
    print(
        f"{report['task']}, {report['worlds']} worlds x {report['steps']} control steps, risers "
        f"{report['riser_range'][0]:g}-{report['riser_range'][1]:g} m, njmax {report['njmax']}: peak constraint "
        f"rows per world max {peak['max']}, p99 {peak['p99']:.1f}, median {peak['median']:.0f}"
    )
    above = ", ".join(f"> {t}: {n}" for t, n in report["steps_above"].items())
    print(f"control steps whose busiest world needs more rows: {above}")
    print(f"world-substeps with a solver buffer overflow: {report['overflowing_world_substeps']}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    tool_main(main, Args)
