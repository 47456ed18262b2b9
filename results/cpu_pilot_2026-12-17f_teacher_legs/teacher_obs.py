"""The teacher's observation terms, averaged per zone: in its own env (wheels held) against the ``teacher`` group
a wheeled student's env writes, with the teacher's legs acting on the student's body (its wheels the student's).

    python results/cpu_pilot_2026-12-17f_teacher_legs/teacher_obs.py STUDENT_CHECKPOINT TEACHER_CHECKPOINT \
        [--riser-height 0.05] [--worlds 64] [--json out.json]

Zones as in tools/climb_probe.py: the flat (base more than 0.8 m before the first riser) and the first riser
(0.25 m before it to 0.05 m past it). Values are the observation columns (scaled as the policy reads them).
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
from climb_probe import ZONES, _teacher  # noqa: E402

from newton_stairs.env import StairsEnv  # noqa: E402
from newton_stairs.evaluation import EvalCfg, checkpoint_spec, eval_env_cfg, load_policy  # noqa: E402
from newton_stairs.runner import teacher_command_frame_of  # noqa: E402


def zone_means(checkpoint: Path, teacher_path: Path | None, riser: float, worlds: int) -> dict:
    """Per zone, the mean of each term of the teacher's input: its own ``policy`` group (teacher_path None) or
    the student env's ``teacher`` group, the legs acting with the teacher's mean on the student's states."""
    spec = checkpoint_spec(checkpoint)
    env_cfg = eval_env_cfg(spec.task_cfg, EvalCfg(riser_heights=(riser,), episodes=worlds))
    env_cfg = dataclasses.replace(env_cfg, num_envs=worlds)
    if teacher_path is not None:
        env_cfg = dataclasses.replace(env_cfg, teacher_command_frame=teacher_command_frame_of(teacher_path))
    env = StairsEnv(env_cfg, "cpu")
    group = "policy" if teacher_path is None else "teacher"
    layout = env.layouts[group]
    policy = load_policy(spec.checkpoint, env)
    env.reset(np.zeros(worlds, dtype=np.int32), 0)
    first = env.terrain.levels[0].first_riser_x
    sums = {zone: {name: 0.0 for name in layout.slices} for zone in ZONES}
    counts = dict.fromkeys(ZONES, 0)
    ended = np.zeros(worlds, bool)
    with torch.inference_mode():
        obs = env.get_observations()
        teacher = None if teacher_path is None else _teacher(teacher_path, checkpoint, obs, env.leg_count)
        for _ in range(env.max_episode_length):
            actions = policy(obs)
            if teacher is not None:
                actions[:, : env.leg_count] = teacher(obs)
            x = env.scene.state_0.body_q.numpy().reshape(worlds, env.bodies, 7)[:, 0, 0] - first
            values = obs[group].cpu().numpy()
            for zone, (low, high) in ZONES.items():
                inside = ~ended & (x < high) & (True if low is None else x >= low)
                counts[zone] += int(inside.sum())
                for name, (offset, size) in layout.slices.items():
                    sums[zone][name] = sums[zone][name] + values[inside, offset : offset + size].sum(axis=0)
            obs, _, dones, _ = env.step(actions)
            ended |= dones.cpu().numpy().astype(bool)

    def mean(total, n):
        return [round(float(v), 3) for v in np.asarray(total) / max(n, 1)]

    return {
        zone: {"samples": counts[zone]} | {name: mean(total, counts[zone]) for name, total in terms.items()}
        for zone, terms in sums.items()
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("student", type=Path)
    parser.add_argument("teacher", type=Path)
    parser.add_argument("--riser-height", type=float, default=0.05)
    parser.add_argument("--worlds", type=int, default=64)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    report = {
        "teacher_in_its_env": zone_means(args.teacher, None, args.riser_height, args.worlds),
        "teacher_legs_on_the_student": zone_means(args.student, args.teacher, args.riser_height, args.worlds),
        "student": str(args.student),
        "teacher": str(args.teacher),
        "riser_height": args.riser_height,
    }
    own, student = report["teacher_in_its_env"], report["teacher_legs_on_the_student"]
    for zone in ZONES:
        print(f"{zone}: samples {own[zone]['samples']} (teacher's env) / {student[zone]['samples']} (student's)")
        for name in own[zone]:
            if name != "samples":
                print(f"  {name:20s} teacher's env {own[zone][name]}\n  {'':20s} student's     {student[zone][name]}")
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
