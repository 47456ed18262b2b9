"""Env-steps/s of ``StairsEnv.step`` (random actions) versus raw Newton stepping of the same scene, in one run.

    python tools/bench_env.py --device cuda:0 --worlds 1024 4096 8192 --json results/bench_env_gpu.json
    python tools/bench_env.py --device cpu --worlds 16 64 --steps 50              # CPU smoke

For each world count one env is built; "raw" replays the env's own scene graph (physics substeps and the
contact sensors only, no env kernels), "env" is the full ``StairsEnv.step`` (action kernel, physics,
gates, height scans, rewards, metrics, resets, observations; one captured graph) fed with random actions
from torch. Both are timed over the same number of steps after a warm-up, closed by a device sync.
"""

from __future__ import annotations

import dataclasses
import json
import platform
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import tyro


@dataclass
class Args:
    worlds: tuple[int, ...] = (1024, 4096, 8192)
    steps: int = 200
    """Timed control steps per measurement."""
    warmup: int = 20
    task: str = "wheeled-stairs"
    device: str | None = None
    height_scan_px: float | None = None
    """Override the policy's height-scan P_x [m] (the wheeled task has none by default)."""
    json: Path | None = None


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def _rate(step, args: Args, n: int, device) -> float:
    """env-steps/s of ``step(k)`` over ``args.steps`` calls after ``args.warmup`` untimed ones."""
    import warp as wp

    for k in range(args.warmup):
        step(k)
    wp.synchronize_device(device)
    start = time.perf_counter()
    for k in range(args.steps):
        step(args.warmup + k)
    wp.synchronize_device(device)
    return args.steps * n / (time.perf_counter() - start)


def main(args: Args) -> list[dict]:
    import torch
    import warp as wp

    from newton_stairs.config import TASKS
    from newton_stairs.env import StairsEnv

    wp.config.log_level = wp.LOG_WARNING
    device = wp.get_device(args.device)
    rows = []
    for n in args.worlds:
        cfg = dataclasses.replace(TASKS[args.task](), num_envs=n)
        if args.height_scan_px is not None:
            cfg = dataclasses.replace(cfg, obs=dataclasses.replace(cfg.obs, height_scan_px=args.height_scan_px))
        t0 = time.perf_counter()
        env = StairsEnv(cfg, str(device))
        build = time.perf_counter() - t0
        gen = torch.Generator(device=env.device).manual_seed(0)
        actions = torch.randn(args.steps + args.warmup, n, env.num_actions, device=env.device, generator=gen)
        raw = _rate(lambda k, env=env: env.scene.step(), args, n, device)
        full = _rate(lambda k, env=env, actions=actions: env.step(actions[k]), args, n, device)
        rows.append(
            {
                "worlds": n,
                "build_s": round(build, 1),
                "raw_env_steps_per_s": round(raw),
                "env_env_steps_per_s": round(full),
                "env_over_raw": round(full / raw, 3),
            }
        )
        print(rows[-1], flush=True)
        del env
    name = device.name if device.is_cuda else (platform.processor() or platform.machine())
    print(f"\ntask {args.task}, device {device} ({name}), commit {_commit()}, {args.steps} timed steps")
    print("| worlds | raw Newton stepping [env-steps/s] | StairsEnv.step [env-steps/s] | env / raw | build [s] |")
    print("|---:|---:|---:|---:|---:|")
    for r in rows:
        print(
            f"| {r['worlds']} | {r['raw_env_steps_per_s']:,} | {r['env_env_steps_per_s']:,} | "
            f"{r['env_over_raw']:.2f} | {r['build_s']} |"
        )
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        meta = {"task": args.task, "device": str(device), "device_name": name, "commit": _commit(), "steps": args.steps}
        args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")
    return rows


if __name__ == "__main__":
    main(tyro.cli(Args))
