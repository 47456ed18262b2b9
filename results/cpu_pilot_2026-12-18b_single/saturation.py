"""Is the biped's max single step its actuators' limit or its policy's? For each checkpoint and riser height: one
episode per world (the evaluation's env: one single step, mean action, the long landing, seed 0), and over the
control steps while the base is between 0.3 m before the riser and 0.5 m past it, per joint: the share of steps
whose actuator torque is at >= 95 % of the joint's effort limit and the share whose angle is within 0.05 rad of a
hard limit; and per episode the peak |torque| / limit. Split by the episode's outcome (success, climbed then fell,
fell before climbing, neither) and counted, with the episodes that never came within 0.3 m of the riser. One
JSON per checkpoint and height in saturation/:

    python results/cpu_pilot_2026-12-18b_single/saturation.py --worlds 64 --heights 0.15 0.2 <label>=<checkpoint> ...
"""

import argparse
import json
from pathlib import Path

import numpy as np
import torch
import warp as wp

from newton_stairs.env import StairsEnv
from newton_stairs.evaluation import EvalCfg, checkpoint_spec, eval_env_cfg, load_policy

HERE = Path(__file__).parent
parser = argparse.ArgumentParser()
parser.add_argument("--worlds", type=int, default=64)
parser.add_argument("--heights", type=float, nargs="+", default=[0.15, 0.2])
parser.add_argument("runs", nargs="+")
args = parser.parse_args()


def probe(spec, height: float, worlds: int) -> dict:
    cfg = EvalCfg(riser_heights=(height,), episodes=worlds, num_steps=1, max_envs=worlds)
    env = StairsEnv(eval_env_cfg(spec.task_cfg, cfg), "cpu")
    policy = load_policy(spec.checkpoint, env)
    env.reset(np.zeros(worlds, dtype=np.int32), 0)
    names = env.robot.action_joints

    def named(values):
        return dict(zip(names, values, strict=True))

    dofs = env.joint_dof.numpy()
    model = env.scene.model
    effort = model.joint_effort_limit.numpy()[dofs]
    lower, upper = model.joint_limit_lower.numpy()[dofs], model.joint_limit_upper.numpy()[dofs]
    riser = float(env.terrain.levels[0].first_riser_x)
    pos, tau, base = wp.to_torch(env.joint_pos), wp.to_torch(env.joint_torque), wp.to_torch(env.base_pose)
    sat_steps = np.zeros((worlds, len(names)))
    lim_steps = np.zeros((worlds, len(names)))
    zone_steps = np.zeros(worlds)
    peak = np.zeros((worlds, len(names)))
    live = np.ones(worlds, bool)
    outcome = np.full(worlds, "neither", dtype=object)
    with torch.inference_mode():
        obs = env.get_observations()
        for _ in range(env.max_episode_length):
            x = base[:, 0].numpy() - riser
            zone = live & (x > -0.3) & (x < 0.5)
            frac = np.abs(tau.numpy()) / effort
            q = pos.numpy()
            zone_steps += zone
            sat_steps += zone[:, None] & (frac >= 0.95)
            lim_steps += zone[:, None] & ((q <= lower + 0.05) | (q >= upper - 0.05))
            peak = np.where(zone[:, None], np.maximum(peak, frac), peak)
            obs, _, dones, _ = env.step(policy(obs))
            ended = live & dones.numpy().astype(bool)
            if ended.any():
                fell, climbed = env.terminated.numpy().astype(bool), env.last_climbed.numpy().astype(bool)
                outcome[ended & climbed & ~fell] = "success"
                outcome[ended & climbed & fell] = "climbed then fell"
                outcome[ended & ~climbed & fell] = "fell before climbing"
                live &= ~ended
            if not live.any():
                break
    counts = {
        kind: int((outcome == kind).sum())
        for kind in ("success", "climbed then fell", "fell before climbing", "neither")
    }
    counts["never within 0.3 m of the riser"] = int((zone_steps == 0).sum())
    rows = {}
    for kind in ("success", "climbed then fell", "fell before climbing", "neither"):
        m = (outcome == kind) & (zone_steps > 0)
        if not m.any():
            continue
        steps = zone_steps[m].sum()
        rows[kind] = {
            "episodes": int(m.sum()),
            "zone_steps": int(steps),
            "saturated_share": named((sat_steps[m].sum(0) / steps).round(4).tolist()),
            "at_limit_share": named((lim_steps[m].sum(0) / steps).round(4).tolist()),
            "median_peak_torque_frac": named(np.median(peak[m], 0).round(3).tolist()),
        }
    return {
        "riser_height": height,
        "worlds": worlds,
        "outcomes": counts,
        "effort_limit": named(effort.tolist()),
        "by_outcome": rows,
    }


for arg in args.runs:
    label, checkpoint = arg.split("=", 1)
    spec = checkpoint_spec(Path(checkpoint))
    for h in args.heights:
        row = {"checkpoint": checkpoint, **probe(spec, h, args.worlds)}
        out = HERE / "saturation" / f"{label}_{round(h * 100)}cm.json"
        out.parent.mkdir(exist_ok=True)
        out.write_text(json.dumps(row, indent=1) + "\n")
        print(f"{label} {h} m outcomes: {row['outcomes']}", flush=True)
        for kind, r in row["by_outcome"].items():
            sat = {k: v for k, v in r["saturated_share"].items() if v > 0.01}
            lim = {k: v for k, v in r["at_limit_share"].items() if v > 0.01}
            print(f"{label} {h} m {kind}: {r['episodes']} episodes, saturated {sat}, at limit {lim}", flush=True)
