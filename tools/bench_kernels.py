"""Micro-benchmark of every kernel launcher in ``newton_stairs.kernels`` at a given world count.

Run from the repository root (after ``pip install -e .``):

    python tools/bench_kernels.py --device cpu --worlds 4096 --json runs/bench_kernels_cpu.json

(on a GPU machine: ``--device cuda:0``). Prints a markdown table of milliseconds per call: the median
over repeats, each repeat being many back-to-back calls closed by one device synchronisation, so the
Python launcher's checks are included as the env pays them; a warm-up call first loads (or compiles)
each module. Inputs are random and sized like the seeds' setup: 8 joints and 8 actions (wheeled biped),
2 wheels, 2 feet, a 1.25 m x 0.5 m height scan at 5 cm (26 x 11 = 286 points) on a shared 40 m x 20 m
grid, and a policy observation group with that scan and uniform noise on (obs_dim 322). Rows marked
"thread per ..." force one thread layout, for comparison with the launcher's automatic choice.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import warp as wp

from newton_stairs.kernels import contact_gate, height_scan, metrics, observations, rewards


def _random_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    quat = rng.normal(size=(n, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    pos = rng.uniform((0.0, 0.0, 0.3), (30.0, 15.0, 1.0), (n, 3))
    return np.concatenate([pos, quat], axis=1).astype(np.float32)


def build_cases(world_count: int, device: str) -> list[tuple[str, str, callable]]:
    """(name, launch shape, zero-argument callable) for every launcher."""
    rng = np.random.default_rng(0)
    w, joints, actions, feet, wheels = world_count, 8, 8, 2, 2

    def f32(*shape, scale=1.0):
        return wp.array((rng.normal(size=shape) * scale).astype(np.float32), device=device)

    def zeros(*shape, dtype=wp.float32):
        return wp.zeros(shape, dtype=dtype, device=device)

    pose = wp.array(_random_poses(rng, w), dtype=wp.transform, device=device)
    vel = wp.array(rng.normal(size=(w, 6)).astype(np.float32), dtype=wp.spatial_vector, device=device)
    commands = f32(w, 3)
    wheel_forces = wp.array((rng.normal(size=(w, wheels, 3)) * 100).astype(np.float32), dtype=wp.vec3, device=device)
    gates = [zeros(w) for _ in range(3)]

    pattern_np = height_scan.make_scan_pattern(1.25, 0.5, 0.05)
    pattern = wp.array(pattern_np, dtype=wp.vec2, device=device)
    rays = pattern_np.shape[0]
    grid = height_scan.HeightGrid(
        wp.array(rng.uniform(0.0, 1.0, (800, 400)).astype(np.float32), device=device), (0.0, 0.0), 0.05
    )
    grid_offset = wp.zeros(w, dtype=wp.vec3, device=device)
    scan = zeros(w, rays)
    terrain_z = zeros(w)

    joint_args = {name: f32(w, joints) for name in ("joint_torque", "joint_q", "joint_qd", "last_joint_qd")}
    limits = {
        "soft_lower": wp.full((w, joints), -1.0, device=device),
        "soft_upper": wp.full((w, joints), 1.0, device=device),
    }
    feet_args = {"foot_force": f32(w, feet, scale=50.0), "feet_air_time": zeros(w, feet)}
    action_args = {"actions": f32(w, actions), "last_actions": f32(w, actions)}
    pk_weights = wp.array(np.ones(8, np.float32), device=device)
    pk_terms, total = zeros(w, 8), zeros(w)
    cg_weights, cg_terms = wp.array(np.ones(5, np.float32), device=device), zeros(w, 5)
    sums = zeros(w, 8)

    layout = observations.ObsLayout(
        [
            ("base_lin_vel_b", 3, 2.0, 0.1),
            ("base_ang_vel_b", 3, 0.25, 0.2),
            ("projected_gravity_b", 3, 1.0, 0.05),
            ("commands", 3, 2.0),
            ("joint_pos_rel", joints, 1.0, 0.01),
            ("joint_vel", joints, 0.05, 1.5),
            ("last_actions", actions),
            ("height_scan", rays, 5.0, 0.1, 1.0, 0.5),
        ]
    )
    obs = zeros(w, layout.obs_dim)
    flags = [zeros(w, dtype=wp.int32) for _ in range(5)]
    energies = [zeros(w) for _ in range(3)]
    riser_x = wp.full(w, 5.0, device=device)
    joint_q_full = f32(w, joints + 7)
    joint_qd_full = f32(w, joints + 6)

    return [
        (
            "compute_contact_gates",
            f"{w} x {wheels} wheels",
            lambda: contact_gate.compute_contact_gates(
                wheel_forces,
                *gates,
                tau_low_up=20.0,
                tau_high_up=120.0,
                tau_low_down=40.0,
                tau_high_down=200.0,
            ),
        ),
        (
            "compute_height_scan (auto layout)",
            f"{w} x {rays} points",
            lambda: height_scan.compute_height_scan(pose, grid_offset, pattern, grid, scan),
        ),
        (
            "compute_height_scan (thread per world)",
            f"{w} x {rays} points",
            lambda: height_scan.compute_height_scan(pose, grid_offset, pattern, grid, scan, per_point=False),
        ),
        (
            "compute_height_scan (thread per point)",
            f"{w} x {rays} points",
            lambda: height_scan.compute_height_scan(pose, grid_offset, pattern, grid, scan, per_point=True),
        ),
        (
            "compute_terrain_height",
            f"{w}",
            lambda: height_scan.compute_terrain_height(pose, grid_offset, grid, terrain_z),
        ),
        (
            "compute_prior_knowledge_rewards",
            f"{w} x 8 terms",
            lambda: rewards.compute_prior_knowledge_rewards(
                base_pose=pose,
                base_vel=vel,
                commands=commands,
                **joint_args,
                **limits,
                **feet_args,
                **action_args,
                weights=pk_weights,
                terms=pk_terms,
                total=total,
                dt=0.02,
            ),
        ),
        (
            "compute_contact_guided_rewards",
            f"{w} x 5 terms",
            lambda: rewards.compute_contact_guided_rewards(
                base_pose=pose,
                base_vel=vel,
                commands=commands,
                terrain_z=terrain_z,
                weights=cg_weights,
                terms=cg_terms,
                total=total,
                base_height_target=0.45,
            ),
        ),
        (
            "update_reward_state",
            f"{w}",
            lambda: rewards.update_reward_state(
                dt=0.02,
                **feet_args,
                **action_args,
                joint_qd=joint_args["joint_qd"],
                last_joint_qd=joint_args["last_joint_qd"],
                terms=pk_terms,
                weights=pk_weights,
                episode_sums=sums,
            ),
        ),
        *[
            (
                f"compute_observations (policy + scan, {label})",
                f"{w} x {layout.obs_dim}",
                lambda per_column=per_column: observations.compute_observations(
                    layout,
                    obs,
                    base_pose=pose,
                    base_vel=vel,
                    commands=commands,
                    joint_pos=joint_args["joint_q"],
                    joint_default_pos=joint_args["last_joint_qd"],
                    joint_vel=joint_args["joint_qd"],
                    last_actions=action_args["last_actions"],
                    height_scan=scan,
                    seed=1,
                    per_column=per_column,
                ),
            )
            for label, per_column in (("auto layout", None), ("thread per world", False), ("thread per column", True))
        ],
        (
            "detect_nonfinite",
            f"{w}",
            lambda: metrics.detect_nonfinite(pose, vel, joint_q_full, joint_qd_full, flags[0]),
        ),
        (
            "compute_fall",
            f"{w}",
            lambda: metrics.compute_fall(pose, terrain_z, flags[1], max_tilt=1.0, min_base_height=0.2),
        ),
        (
            "update_stair_progress",
            f"{w}",
            lambda: metrics.update_stair_progress(
                pose, terrain_z, riser_x, *flags[2:5], max_tilt=1.0, min_base_height=0.2
            ),
        ),
        (
            "accumulate_joint_energy",
            f"{w} x {joints} joints",
            lambda: metrics.accumulate_joint_energy(
                joint_args["joint_torque"], joint_args["joint_qd"], energies[0], energies[1], dt=0.02
            ),
        ),
        (
            "compute_cost_of_transport",
            f"{w}",
            lambda: metrics.compute_cost_of_transport(energies[0], energies[2], pose, energies[2], mass=15.0),
        ),
    ]


def time_call(fn, device: str, min_seconds: float, repeats: int) -> float:
    """Median milliseconds per call over ``repeats`` batches; each batch runs for about ``min_seconds``."""
    fn()  # warm-up: compile or load the module
    wp.synchronize_device(device)
    start = time.perf_counter()
    fn()
    wp.synchronize_device(device)
    single = max(time.perf_counter() - start, 1e-7)
    calls = max(1, int(min_seconds / single))
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        wp.synchronize_device(device)
        samples.append((time.perf_counter() - start) / calls * 1e3)
    return statistics.median(samples)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--device", default="cpu", help="Warp device, e.g. cpu or cuda:0")
    parser.add_argument("--worlds", type=int, default=4096, help="world count (default 4096)")
    parser.add_argument("--min-seconds", type=float, default=0.2, help="duration of one timed batch")
    parser.add_argument("--repeats", type=int, default=5, help="timed batches per kernel (median reported)")
    parser.add_argument("--json", type=Path, default=None, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.worlds <= 0:
        print(f"error: --worlds must be > 0, got {args.worlds}", file=sys.stderr)
        return 2

    wp.config.quiet = True
    wp.init()
    device = str(wp.get_device(args.device))
    rows = []
    for name, shape, fn in build_cases(args.worlds, device):
        rows.append(
            {
                "kernel": name,
                "shape": shape,
                "ms_per_call": time_call(fn, device, args.min_seconds, args.repeats),
            }
        )

    device_name = wp.get_device(device).name
    print(f"Kernel launchers, {args.worlds} worlds, device {device} ({device_name}), warp {wp.__version__}\n")
    print("| launcher | launch size | ms / call |")
    print("|---|---|---:|")
    for row in rows:
        print(f"| {row['kernel']} | {row['shape']} | {row['ms_per_call']:.3f} |")
    # One env step calls each launcher once; the two explicit height-scan layouts are comparisons only.
    step = sum(r["ms_per_call"] for r in rows if "thread per" not in r["kernel"])
    print(f"| **sum of one call each (auto layout)** | | {step:.3f} |")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        payload = {"device": device, "worlds": args.worlds, "warp": wp.__version__, "results": rows}
        args.json.write_text(json.dumps(payload, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
