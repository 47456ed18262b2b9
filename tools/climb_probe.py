"""Where is each robot when its episode's ``climbed`` flag latches? A check of the success rule on a policy.

    python tools/climb_probe.py --checkpoint runs/gpu/prior-knowledge/px0.75/model_1099.pt \
        --riser-height 0.15 --worlds 64 --num-steps 1 --json probe.json

Runs one episode per world (the evaluation's env: one staircase of ``--riser-height``, no curricula) and, at the
control step a world's flag latches, records its base (x past the last riser, y, z, the terrain height under it) and
the position of each wheel or foot. A base far to the side (|y| beyond half the stair width) or feet below the top
mean the rule counted a robot that did not climb. Also, for every world's episode, how far the base got (the
furthest base x before the episode ended), whether it ended early (a fall), to tell a robot that stands still from
one that stalls at the first riser, how much its heading turned in all (a robot that drives in circles turns many
radians), how far it got from the stairs' heading (+x) and from their centreline (|y|). For each episode that ended
early, where it fell: its base (x from the first riser, y, z, tilt from upright) at the control step before the end,
and the base and thigh contact forces of the ending step. ``--approach-length 12`` puts the stairs out of reach, to
tell falls on the stairs from falls on the flat; ``--top-length 2`` shortens the top landing to the old one, whose
far edge is within reach, to tell falls off it from the others; ``--wall-height 0`` removes the side walls;
``--heading-stiffness 0.5`` turns on the heading hold of the yaw-rate command, ``--lane-lookahead 2`` steers it back
toward the centreline 2 m ahead. ``--sample-actions --sample-only 6 7`` samples only the wheel actions (the others
act with the mean), to tell which action noise a policy relies on; ``--action-offset 0 0 0 0 0 0 0.5 0.5`` adds a
constant to every action taken (here the wheels'). Also, over the control steps of every world's episode, the
actions taken and (wheeled biped) contact gates ``[w, gate_up, gate_down]`` in two zones of base x: on the flat,
more than 0.8 m before the first riser, and at the first riser (0.25 m before it to 0.05 m past it), to tell a robot
that pushes against the riser from one that stands at it; ``--teacher`` adds a teacher's leg actions on the same
states and L_bc against them; ``--legs-from-teacher`` acts with them instead of the student's legs, and
``--wheel-action 0`` holds both wheels' velocity targets at 0 (``--wheel-action-within 0.25``: only from 0.25 m
before the first riser on), to tell the teacher's legs on the student's wheels from the student's legs. Prints one
line per latch, the counts, the furthest-x quantiles, the heading, where the falls were and the zones; ``--json``
writes them.
Exit 2 on bad input.
"""

from __future__ import annotations

import dataclasses
import fnmatch
import json
import math
from pathlib import Path
from typing import Literal

from newton_stairs.config import RISER_HEIGHT_RANGE, ConfigError, check, check_length, tool_main


@dataclasses.dataclass(frozen=True)
class Args:
    checkpoint: Path
    """rsl-rl model_<it>.pt of a run folder, or an exported TorchScript policy.pt beside its config.json."""
    riser_height: float = 0.15
    """Riser height [m] of the staircase."""
    worlds: int = 64
    """Worlds, one episode each."""
    num_steps: int | None = None
    """Risers; default the task's; 1 = single step."""
    max_steps: int | None = None
    """Control steps to run at most; default the episode length."""
    approach_length: float | None = None
    """Flat ground before the first riser [m]; default the task's. A long one (e.g. 12) makes the episode a
    walk on the flat, to tell falls the stairs cause from falls of the gait itself."""
    top_length: float | None = None
    """Top landing depth [m]; default the evaluation's, long enough for the rest of the episode. A short one (e.g.
    2, the landing before ``landing_for_episode``) ends in a drop within reach, to tell falls off it from others."""
    wall_height: float | None = None
    """Side walls this much above the top landing [m]; default the task's; 0: none, to tell falls the walls
    cause (a thigh on a wall, or the height scan reading a wall as a step) from the others."""
    heading_stiffness: float | None = None
    """Heading hold of the yaw-rate command [1/s] (``commands.heading_stiffness``); default the run's. E.g. 0.5
    on a run trained without it, to tell whether a gait that turns away follows a yaw command back."""
    lane_lookahead: float | None = None
    """Lane keeping of the heading hold [m] (``commands.lane_lookahead``); default the run's (0, off). E.g. 2
    steers the held heading back toward the centreline 2 m ahead, to tell a robot that drifts into a side wall
    for want of a steering command from one that cannot follow it."""
    json: Path | None = None
    """Also write the latches as JSON here."""
    sample_actions: bool = False
    """Sample actions from the policy's Gaussian (as in training; rsl-rl checkpoints) instead of its mean."""
    sample_only: tuple[int, ...] = ()
    """With --sample-actions: sample only these action indices (wheeled student: 0-5 legs, 6-7 wheels) and
    act with the mean on the others, to tell which action noise a policy relies on; default all."""
    action_offset: tuple[float, ...] = ()
    """Added to every action the policy takes, one value per action (e.g. ``0 0 0 0 0 0 0.5 0.5``: the wheeled
    student's two wheel actions up by 0.5), to tell whether a stronger push on some joints gets a policy over
    the riser; the zones then report the actions taken, offset included. Default: none."""
    teacher: Path | None = None
    """A teacher checkpoint (rsl-rl model_<it>.pt) for a wheeled student: also report, per zone, its leg actions
    on the student's states and the BC loss L_bc = |mu_s[0:6] - mu_t[0:6]|^2 against them."""
    teacher_command_frame: Literal["base", "world"] | None = None
    """With --teacher: the frame of the command the teacher reads ("base" or "world"); default the teacher
    run's (its config.json), else the student's."""
    legs_from_teacher: bool = False
    """With --teacher: the student's body acts with the teacher's leg actions (its mean, on the student's
    states) and the policy's own wheel actions, to tell whether the teacher's legs climb on wheels that the
    student drives."""
    wheel_action: float | None = None
    """Wheeled student: every wheel action is this constant instead of the policy's (0: a velocity target of 0,
    the wheels braked by their drive), applied after ``--action-offset``. Default: the policy's."""
    wheel_action_within: float | None = None
    """With --wheel-action: only in worlds whose base is past this distance before the first riser [m] (e.g.
    0.25: the policy's wheels on the approach, braked at the riser); default everywhere."""


ZONES = {"flat": (None, -0.8), "at_first_riser": (-0.25, 0.05)}
"""Zones of base x relative to the first riser's x [m], [low, high) (None: unbounded)."""


class ZoneStats:
    """Sums over (world, control step) samples whose base x lies in each zone: actions (mean, std), gates and,
    with a teacher, its leg actions and L_bc."""

    def __init__(self, first_riser_x: float):
        self.first_riser_x = first_riser_x
        self.sums: dict[str, dict] = {name: {} for name in ZONES}

    def add(self, going, base_x, actions, gates=None, teacher=None) -> None:
        import numpy as np

        rel = base_x - self.first_riser_x
        for name, (low, high) in ZONES.items():
            m = going & (rel < high) & (True if low is None else rel >= low)
            if not m.any():
                continue
            parts = {"actions": actions[m], "actions_sq": actions[m] ** 2}
            if gates is not None:
                parts["gates"] = gates[m]
            if teacher is not None:
                legs = teacher.shape[1]
                parts["teacher_legs"] = teacher[m]
                parts["l_bc"] = ((actions[m, :legs] - teacher[m]) ** 2).sum(axis=1, keepdims=True)
            zone = self.sums[name]
            zone["samples"] = zone.get("samples", 0) + int(m.sum())
            for key, value in parts.items():
                zone[key] = zone.get(key, 0.0) + np.asarray(value, dtype=np.float64).sum(axis=0)

    def report(self) -> dict:
        import numpy as np

        out = {}
        for name, (low, high) in ZONES.items():
            zone, n = self.sums[name], self.sums[name].get("samples", 0)
            row = {"base_x_from_first_riser": [low, high], "samples": n}
            if n:
                mean = zone["actions"] / n
                row["actions_mean"] = mean.tolist()
                row["actions_std"] = np.sqrt(np.maximum(zone["actions_sq"] / n - mean**2, 0.0)).tolist()
                if "gates" in zone:
                    row["gates_mean"] = (zone["gates"] / n).tolist()
                if "teacher_legs" in zone:
                    row["teacher_legs_mean"] = (zone["teacher_legs"] / n).tolist()
                    row["l_bc_mean"] = float(zone["l_bc"][0] / n)
            out[name] = row
        return out


def _teacher(path: Path, checkpoint: Path, obs, num_legs: int):
    """obs -> the teacher's leg actions (its mean), its actor rebuilt from its run's config, else the student's."""
    from newton_stairs.algorithms.ppo_bc import TeacherCheckpointError, load_teacher
    from newton_stairs.evaluation import run_folder_of
    from newton_stairs.runner import load_run_config, to_rsl_rl_cfg

    run = run_folder_of(path) or run_folder_of(checkpoint)
    check(run is not None, "teacher", f"needs a run folder (config.json) beside {path} or the checkpoint")
    train_cfg, env_cfg = load_run_config(run)
    try:
        return load_teacher(path, obs, to_rsl_rl_cfg(train_cfg, env_cfg)["actor"], num_legs, "cpu")
    except TeacherCheckpointError as err:
        raise ConfigError("teacher", str(err)) from None


def _partly_sampled(mean_policy, checkpoint: Path, indices: tuple[int, ...], num_actions: int):
    """obs -> the mean action plus the policy's Gaussian noise (its learned std) on ``indices`` only."""
    import torch

    actor = torch.load(checkpoint, map_location="cpu", weights_only=False)["actor_state_dict"]
    check("distribution.std_param" in actor, "sample_only", f"{checkpoint} has no scalar std (distribution.std_param)")
    std = actor["distribution.std_param"].float()
    check(std.numel() == num_actions, "sample_only", f"std has {std.numel()} entries, the env {num_actions} actions")
    check(max(indices) < num_actions, "sample_only", f"action indices must be < {num_actions}, got {indices}")
    mask = torch.zeros(num_actions)
    mask[list(indices)] = 1.0

    def act(obs):
        mean = mean_policy(obs)
        scale = (std * mask).to(mean.device)
        return mean + torch.randn(mean.shape, device=mean.device) * scale

    return act


def _offset(policy, offset: tuple[float, ...], num_actions: int):
    """obs -> the policy's action plus the constant ``offset`` (one value per action)."""
    import torch

    check(len(offset) == num_actions, "action_offset", f"needs {num_actions} values, one per action, got {len(offset)}")
    shift = torch.tensor(offset, dtype=torch.float32)

    def act(obs):
        actions = policy(obs)
        return actions + shift.to(actions.device)

    return act


def _overridden(env_cfg, section: str, values: dict):
    """``env_cfg`` with the non-None ``values`` set in its ``section`` (e.g. "terrain"); the section's own checks
    (e.g. whole grid cells) raise named as this tool's flags."""
    values = {name: value for name, value in values.items() if value is not None}
    if not values:
        return env_cfg
    try:
        part = dataclasses.replace(getattr(env_cfg, section), **values)
    except ConfigError as err:
        raise ConfigError(err.field.removeprefix(f"{section}."), err.message) from None
    return dataclasses.replace(env_cfg, **{section: part})


def probe(args: Args) -> dict:
    import numpy as np
    import torch

    from newton_stairs.env import StairsEnv
    from newton_stairs.evaluation import EvalCfg, checkpoint_spec, eval_env_cfg, load_policy
    from newton_stairs.scene import CONTACT_SHAPES

    spec = checkpoint_spec(args.checkpoint)
    cfg = EvalCfg(riser_heights=(args.riser_height,), episodes=args.worlds, num_steps=args.num_steps)
    env_cfg = dataclasses.replace(eval_env_cfg(spec.task_cfg, cfg), num_envs=args.worlds)
    terrain = {"approach_length": args.approach_length, "top_length": args.top_length, "wall_height": args.wall_height}
    env_cfg = _overridden(env_cfg, "terrain", terrain)
    commands = {"heading_stiffness": args.heading_stiffness, "lane_lookahead": args.lane_lookahead}
    env_cfg = _overridden(env_cfg, "commands", commands)
    if args.teacher is not None:
        from newton_stairs.runner import teacher_command_frame_of

        frame = args.teacher_command_frame or teacher_command_frame_of(args.teacher) or env_cfg.teacher_command_frame
        env_cfg = dataclasses.replace(env_cfg, teacher_command_frame=frame)
    env = StairsEnv(env_cfg, "cpu")
    check(args.wheel_action is None or env.num_actions > env.leg_count, "wheel_action", "needs the wheeled student")
    # the keyword only when asked: the probe also runs against an env of a commit whose load_policy lacks it
    options = {"sample": True} if args.sample_actions and not args.sample_only else {}
    policy = load_policy(spec.checkpoint, env, **options)
    if args.sample_only:
        policy = _partly_sampled(policy, args.checkpoint, args.sample_only, env.num_actions)
    if args.action_offset:
        policy = _offset(policy, args.action_offset, env.num_actions)
    torch.manual_seed(0)
    # the wheels / feet, found as the env finds them, but here, so the probe also runs against an env of a
    # commit before the env had them (e.g. bbc84e6, the rule without the feet)
    pattern = CONTACT_SHAPES[env.robot.kind].split("/")[0]
    feet = [i for i, label in enumerate(env.robot.body_labels) if fnmatch.fnmatch(label.split("/")[-1], pattern)]
    env.reset(np.zeros(args.worlds, dtype=np.int32), 0)
    level = env.terrain.levels[0]
    riser_x = env.last_riser_x.numpy()
    latched, ended = np.zeros(args.worlds, bool), np.zeros(args.worlds, bool)
    furthest, ended_early = np.full(args.worlds, -np.inf), np.zeros(args.worlds, bool)
    turned, heading, off_heading = np.zeros(args.worlds), None, np.zeros(args.worlds)
    off_centre = np.zeros(args.worlds)
    rows, falls = [], []
    steps = env.max_episode_length if args.max_steps is None else min(args.max_steps, env.max_episode_length)
    zones = ZoneStats(level.first_riser_x)
    q = env.scene.state_0.body_q.numpy().reshape(args.worlds, env.bodies, 7)
    with torch.inference_mode():
        obs = env.get_observations()
        teacher = None if args.teacher is None else _teacher(args.teacher, args.checkpoint, obs, env.leg_count)
        for step in range(steps):
            actions = policy(obs)
            if args.legs_from_teacher:
                actions[:, : env.leg_count] = teacher(obs)
            if args.wheel_action is not None:
                near = slice(None)
                if args.wheel_action_within is not None:
                    near = torch.as_tensor(q[:, 0, 0] >= level.first_riser_x - args.wheel_action_within)
                actions[near, env.leg_count :] = args.wheel_action
            zones.add(
                ~ended,
                q[:, 0, 0],
                actions.cpu().numpy(),
                obs["bc_weight"].cpu().numpy() if "bc_weight" in obs.keys() else None,
                None if teacher is None else teacher(obs).cpu().numpy(),
            )
            # copies: on CPU .numpy() is a view of the arrays that the step overwrites
            before, terrain_before = q.copy(), env.terrain_z.numpy().copy()
            obs, _, dones, extras = env.step(actions)
            done = dones.cpu().numpy().astype(bool)
            climbed = env.climbed.numpy() != 0
            # (worlds, bodies, 7) after the step (a world reset in it: its new state)
            q = env.scene.state_0.body_q.numpy().reshape(args.worlds, env.bodies, 7)
            terrain_z = env.terrain_z.numpy()
            for w in np.nonzero(climbed & ~latched & ~ended)[0]:
                latched[w] = True
                rows.append(
                    {
                        "world": int(w),
                        "step": step + 1,
                        "base_x_past_riser": float(q[w, 0, 0] - riser_x[w]),
                        "base_y": float(q[w, 0, 1]),
                        "base_z": float(q[w, 0, 2]),
                        "terrain_z_under_base": float(terrain_z[w]),
                        "feet_x_past_riser": [float(q[w, b, 0] - riser_x[w]) for b in feet],
                        "feet_y": [float(q[w, b, 1]) for b in feet],
                        "feet_z": [float(q[w, b, 2]) for b in feet],
                    }
                )
            # a world that reset in this step shows its new episode's state: count its episode up to the last one
            going = ~ended & ~done
            furthest[going] = np.maximum(furthest[going], q[going, 0, 0])
            x, y, z, w = q[:, 0, 3:].T
            now = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
            if heading is not None:  # |change of heading| this step, wrapped to [-pi, pi)
                turned[going] += np.abs((now - heading + np.pi) % (2 * np.pi) - np.pi)[going]
            heading = now
            off_heading[going] = np.maximum(off_heading[going], np.abs(now)[going])
            off_centre[going] = np.maximum(off_centre[going], np.abs(q[going, 0, 1]))
            time_out = extras["time_outs"].cpu().numpy().astype(bool)
            ending = np.nonzero(~ended & done & ~time_out)[0]
            if ending.size:  # base, left and right thigh: the step's sensor, which a reset leaves as it was
                sensor = env.scene.forbidden_forces
                forces = None if sensor is None else np.linalg.norm(sensor.numpy(), axis=-1)
            for w in ending:  # its state after the step is its next episode's
                qx, qy = before[w, 0, 3], before[w, 0, 4]
                falls.append(
                    {
                        "world": int(w),
                        "step": step + 1,
                        "base_x_from_first_riser": float(before[w, 0, 0] - level.first_riser_x),
                        "base_y": float(before[w, 0, 1]),
                        "base_z": float(before[w, 0, 2]),
                        "terrain_z_under_base": float(terrain_before[w]),
                        "tilt": float(np.arccos(np.clip(1 - 2 * (qx * qx + qy * qy), -1.0, 1.0))),
                        "forbidden_contact_force": None if forces is None else [float(f) for f in forces[w]],
                    }
                )
            ended_early |= ~ended & done & ~time_out
            ended |= done
    actions = "mean"
    if args.sample_actions:
        actions = "sampled" + (f" on {list(args.sample_only)}" if args.sample_only else "")
    if args.action_offset:
        actions += f" + offset {list(args.action_offset)}"
    if args.legs_from_teacher:
        actions += "; legs: the teacher's mean"
    if args.wheel_action is not None:
        actions += f"; wheels: {args.wheel_action:g}"
        if args.wheel_action_within is not None:
            actions += f" from {args.wheel_action_within:g} m before the first riser"
    return {
        "checkpoint": str(args.checkpoint),
        "riser_height": args.riser_height,
        "num_steps": level.num_steps,
        "top_height": level.top_height,
        "stair_half_width": level.width / 2,
        "worlds": args.worlds,
        "control_steps": steps,
        "actions": actions,
        "first_riser_x": level.first_riser_x,
        "last_riser_x": level.last_riser_x,
        "landing_end_x": level.last_riser_x + level.top_length,
        "wall_height": level.wall_height,
        "heading_stiffness": env.cfg.commands.heading_stiffness,
        "lane_lookahead": env.cfg.commands.lane_lookahead,
        "latched": rows,
        "falls": falls,
        "furthest_base_x": [float(x) for x in furthest],
        "heading_turned": [float(t) for t in turned],
        "heading_max_abs": [float(h) for h in off_heading],
        "lateral_max_abs": [float(y) for y in off_centre],
        "ended_early": [bool(e) for e in ended_early],
        "teacher": None if args.teacher is None else str(args.teacher),
        "teacher_command_frame": env.cfg.teacher_command_frame if args.teacher is not None else None,
        "zones": zones.report(),
    }


def fall_summary(report: dict) -> str:
    """One line: how many episodes ended early, where their bases were (before the first riser, over the stairs
    and the landing, past the landing's end), how many touched with the base or a thigh (the fall rule's
    forbidden contacts) and the quartiles of |y| and tilt."""
    import inspect

    import numpy as np

    from newton_stairs.kernels import metrics

    falls = report["falls"]
    if not falls:
        return "falls: none"
    x = np.array([f["base_x_from_first_riser"] for f in falls])
    landing_end = report["landing_end_x"] - report["first_riser_x"]
    before, past = int((x < 0).sum()), int((x >= landing_end).sum())

    def quartiles(values):
        return ", ".join(f"{v:.2f}" for v in np.quantile(values, [0.25, 0.5, 0.75]))

    # the force above which the env's fall rule ends an episode (it calls compute_fall with the default)
    threshold = inspect.signature(metrics.compute_fall).parameters["contact_threshold"].default
    forces = [f["forbidden_contact_force"] for f in falls if f["forbidden_contact_force"] is not None]
    touched = sum(max(f) > threshold for f in forces)
    return (
        f"falls: {len(falls)}, base before the first riser {before}, over the stairs and landing "
        f"{len(falls) - before - past}, past the landing's end {past}; {touched} with a base or thigh contact "
        f"(> {threshold:g} N in the ending step); |y| [m] quartiles "
        f"{quartiles([abs(f['base_y']) for f in falls])}, tilt [rad] quartiles {quartiles([f['tilt'] for f in falls])}"
    )


def main(args: Args) -> None:
    check(args.checkpoint.is_file(), "checkpoint", f"no such file: {args.checkpoint}")
    check_length(args.riser_height, RISER_HEIGHT_RANGE, "riser_height")
    check(args.worlds >= 1, "worlds", f"must be >= 1, got {args.worlds}")
    check(args.num_steps is None or args.num_steps >= 1, "num_steps", f"must be >= 1, got {args.num_steps}")
    check(args.max_steps is None or args.max_steps >= 1, "max_steps", f"must be >= 1, got {args.max_steps}")
    check(args.approach_length is None or args.approach_length > 0, "approach_length",
          f"must be > 0 m, got {args.approach_length}")  # fmt: skip
    check(not args.sample_only or args.sample_actions, "sample_only", "needs --sample-actions")
    check(all(i >= 0 for i in args.sample_only), "sample_only", f"action indices must be >= 0, got {args.sample_only}")
    offset = args.action_offset
    check(all(math.isfinite(v) for v in offset), "action_offset", f"values must be finite, got {offset}")
    check(args.teacher is None or args.teacher.is_file(), "teacher", f"no such file: {args.teacher}")
    check(args.teacher_command_frame is None or args.teacher is not None, "teacher_command_frame", "needs --teacher")
    check(not args.legs_from_teacher or args.teacher is not None, "legs_from_teacher", "needs --teacher")
    wheel = args.wheel_action
    check(wheel is None or math.isfinite(wheel), "wheel_action", f"must be finite, got {wheel}")
    within = args.wheel_action_within
    check(within is None or wheel is not None, "wheel_action_within", "needs --wheel-action")
    check(within is None or within >= 0, "wheel_action_within", f"must be >= 0 m, got {within}")
    if args.sample_actions:
        from newton_stairs.evaluation import is_torchscript

        check(not is_torchscript(args.checkpoint), "sample_actions",
              f"needs an rsl-rl checkpoint (model_<it>.pt): {args.checkpoint} is TorchScript")  # fmt: skip
    report = probe(args)
    for r in report["latched"]:
        points = zip(r["feet_x_past_riser"], r["feet_y"], r["feet_z"], strict=True)
        feet = ", ".join(f"({x:+.3f}, {y:+.3f}, {z:.3f})" for x, y, z in points)
        print(
            f"world {r['world']} step {r['step']}: base x past riser {r['base_x_past_riser']:+.3f} y {r['base_y']:+.3f}"
            f" z {r['base_z']:.3f} (terrain {r['terrain_z_under_base']:.3f}); feet (x past riser, y, z) {feet}"
        )
    print(
        f"climbed latched in {len(report['latched'])} of {report['worlds']} worlds "
        f"(top at {report['top_height']:.3f} m, stairs |y| < {report['stair_half_width']:.2f} m)"
    )
    import numpy as np

    furthest = np.asarray(report["furthest_base_x"])
    reached = furthest[np.isfinite(furthest)]
    quantiles = ", ".join(f"{x:.2f}" for x in np.quantile(reached, [0, 0.25, 0.5, 0.75, 1])) if reached.size else "-"
    print(
        f"furthest base x [m] (min, quartiles, max): {quantiles}; first riser at {report['first_riser_x']:.2f}, last "
        f"at {report['last_riser_x']:.2f}; {sum(report['ended_early'])} of {report['worlds']} episodes ended early"
    )
    turned = np.quantile(report["heading_turned"], [0, 0.25, 0.5, 0.75, 1])
    print(f"heading turned over the episode [rad] (min, quartiles, max): {', '.join(f'{t:.1f}' for t in turned)}")
    off = np.quantile(report["heading_max_abs"], [0, 0.25, 0.5, 0.75, 1])
    print(f"largest |heading| from the stairs' +x [rad] (min, quartiles, max): {', '.join(f'{h:.2f}' for h in off)}")
    side = np.quantile(report["lateral_max_abs"], [0, 0.25, 0.5, 0.75, 1])
    print(
        f"largest |base y| from the centreline [m] (min, quartiles, max): {', '.join(f'{y:.2f}' for y in side)}; "
        f"the stairs' half width {report['stair_half_width']:g}"
    )
    print(fall_summary(report))

    def vec(values):
        return "[" + ", ".join(f"{v:+.3f}" for v in values) + "]"

    for name, zone in report["zones"].items():
        low, high = zone["base_x_from_first_riser"]
        where = f"more than {-high:g} m before" if low is None else f"{low:+g} to {high:+g} m from"
        line = f"{name} (base x {where} the first riser): {zone['samples']} samples"
        if zone["samples"]:
            line += f"; actions mean {vec(zone['actions_mean'])} std {vec(zone['actions_std'])}"
            if "gates_mean" in zone:
                line += f"; gates w, up, down {vec(zone['gates_mean'])}"
            if "teacher_legs_mean" in zone:
                line += f"; teacher legs {vec(zone['teacher_legs_mean'])}, L_bc {zone['l_bc_mean']:.3f}"
        print(line)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    tool_main(main, Args)
