"""Does the scan biped fail at tall risers because of what it sees? One episode per world on one single step of
physical riser height h (the evaluation's env: mean action, the long landing, seed 0), while the policy's height
scan (and only it: physics, the critic, rewards and the success rule keep the real terrain) reads a grid whose
stair cells are scaled so the riser looks p high (p = 0: the flat, what a blind policy assumes; side walls and
cells above the riser top left as they are). One JSON per checkpoint in perceived/:

    python results/cpu_pilot_2026-12-18c_perceived/perceived.py --worlds 64 \
        <label>=<checkpoint> ... --pairs 0.2:0.2 0.2:0.15 0.2:0.1 0.2:0 0.15:0.15 0.15:0.2

(--pairs h:p, in m.)
"""

import argparse
import json
from pathlib import Path

import numpy as np
import warp as wp

from newton_stairs.env import StairsEnv
from newton_stairs.evaluation import EvalCfg, HeightResult, checkpoint_spec, eval_env_cfg, load_policy, run_episodes
from newton_stairs.experiments import PROBE_FIELDS
from newton_stairs.kernels import height_scan
from newton_stairs.kernels.height_scan import HeightGrid, make_scan_pattern

HERE = Path(__file__).parent
parser = argparse.ArgumentParser()
parser.add_argument("--worlds", type=int, default=64)
parser.add_argument("--pairs", nargs="+", default=["0.2:0.2", "0.2:0.15", "0.2:0.1", "0.2:0", "0.15:0.15", "0.15:0.2"])
parser.add_argument("--out", type=Path, default=HERE / "perceived")
parser.add_argument("runs", nargs="+")
args = parser.parse_args()

real_scan = height_scan.compute_height_scan


def perceived_grid(grid: HeightGrid, height: float, perceived: float) -> tuple[HeightGrid, int]:
    """``grid`` with its stair cells (0 < z <= height) scaled by perceived / height; the changed cell count."""
    z = grid.heights.numpy()
    stair = (z > 1e-6) & (z <= height + 1e-4)
    scaled = np.where(stair, z * (perceived / height), z).astype(np.float32)
    return HeightGrid(wp.array(scaled, dtype=wp.float32, device=grid.heights.device), grid.origin, grid.cell_size), int(
        stair.sum()
    )


def probe(spec, height: float, perceived: float, worlds: int) -> dict:
    cfg = EvalCfg(riser_heights=(height,), episodes=worlds, num_steps=1, max_envs=worlds)
    env_cfg = eval_env_cfg(spec.task_cfg, cfg)
    policy_rays = len(make_scan_pattern(env_cfg.obs.height_scan_px, env_cfg.obs.height_scan_py))
    swapped = {}

    def scan(base_pose, grid_offset, pattern, real_grid, out, *rest, **kw):
        # the env captures its step as a graph in its constructor, so the swap is in place before it
        if pattern.shape[0] == policy_rays and out.shape[1] == policy_rays:
            if id(real_grid) not in swapped:
                swapped[id(real_grid)] = perceived_grid(real_grid, height, perceived)
            real_grid = swapped[id(real_grid)][0]
        return real_scan(base_pose, grid_offset, pattern, real_grid, out, *rest, **kw)

    height_scan.compute_height_scan = scan
    try:
        env = StairsEnv(env_cfg, "cpu")
        policy = load_policy(spec.checkpoint, env)
        levels, quotas = np.zeros(env.num_envs, np.int32), np.ones(env.num_envs, np.int64)
        episodes = run_episodes(env, policy, levels, quotas, cfg.seed)
    finally:
        height_scan.compute_height_scan = real_scan
    assert env.policy_scan.shape[1] == policy_rays != env.critic_scan.shape[1] and len(swapped) == 1
    cells = next(iter(swapped.values()))[1]
    r = HeightResult.from_episodes(height, episodes)
    row = {"riser_height": height, "perceived_height": perceived, "scaled_cells": cells}
    row.update({k: getattr(r, k) for k in PROBE_FIELDS if k != "riser_height"})
    row["success_rate"], row["interval"] = r.success_rate, list(r.interval)
    return row


out = args.out
out.mkdir(exist_ok=True)
for run in args.runs:
    label, path = run.split("=", 1)
    spec = checkpoint_spec(Path(path))
    rows = []
    for pair in args.pairs:
        h, p = (float(v) for v in pair.split(":"))
        rows.append(probe(spec, h, p, args.worlds))
        print(label, json.dumps(rows[-1]), flush=True)
    (out / f"{label}.json").write_text(json.dumps({"checkpoint": path, "worlds": args.worlds, "rows": rows}, indent=1))
