"""Scene build time and raw Newton stepping throughput (env-steps/s) for several world counts.

    python tools/bench_scene.py                                  # CPU: 1, 16, 256 worlds
    python tools/bench_scene.py --device cuda:0 --worlds 1024 4096 8192 --json results/bench_scene.json

One env-step is one control step (``SimCfg.decimation`` physics substeps) of one world, replayed from
the captured graph, with the wheel/foot contact sensor updated. Targets are held at the default pose,
so the wheeled bipeds fall over during the run: contacts are exercised. A first build in the process
warms the kernel cache and is reported apart (``first_build_s``).
"""

from __future__ import annotations

import json
import platform
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import tyro


@dataclass
class Args:
    worlds: tuple[int, ...] = (1, 16, 256)
    """World counts to measure."""
    steps: int = 100
    """Timed control steps per world count (after 5 warm-up steps)."""
    robot: Literal["wheeled_biped", "biped"] = "wheeled_biped"
    device: str | None = None
    """Warp device; default: Warp's preferred device."""
    riser_height: float = 0.10
    json: Path | None = None
    """Also write the results here."""


def main(args: Args) -> list[dict]:
    import warp as wp

    from newton_stairs.authoring.stairs import StairsParams
    from newton_stairs.config import RobotCfg
    from newton_stairs.scene import Scene

    wp.config.log_level = wp.LOG_WARNING
    device = wp.get_device(args.device)
    stairs = StairsParams(riser_height=args.riser_height)
    t0 = time.perf_counter()
    Scene(RobotCfg(args.robot), stairs, 1, str(device))
    first_build = time.perf_counter() - t0
    rows = []
    for n in args.worlds:
        t0 = time.perf_counter()
        scene = Scene(RobotCfg(args.robot), stairs, n, str(device))
        build = time.perf_counter() - t0
        for _ in range(5):
            scene.step()
        wp.synchronize_device(device)
        t0 = time.perf_counter()
        for _ in range(args.steps):
            scene.step()
        wp.synchronize_device(device)
        elapsed = time.perf_counter() - t0
        rows.append(
            {
                "worlds": n,
                "build_s": round(build, 2),
                "builder_s": round(scene.build_times.builder, 3),
                "finalize_s": round(scene.build_times.finalize, 3),
                "solver_s": round(scene.build_times.solver, 3),
                "capture_s": round(scene.build_times.capture, 3),
                "env_steps_per_s": round(args.steps * n / elapsed),
            }
        )
        del scene
    print(f"robot {args.robot}, device {device} ({device.name}), {platform.processor() or platform.machine()}")
    print(f"first build in this process (kernel load/compile): {first_build:.1f} s")
    print("| worlds | build [s] | (builder / finalize / solver / capture) [s] | env-steps/s |")
    print("|---:|---:|---|---:|")
    for r in rows:
        split = f"{r['builder_s']} / {r['finalize_s']} / {r['solver_s']} / {r['capture_s']}"
        print(f"| {r['worlds']} | {r['build_s']} | {split} | {r['env_steps_per_s']:,} |")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        meta = {"robot": args.robot, "device": str(device), "device_name": device.name, "first_build_s": first_build}
        args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2) + "\n")
    return rows


if __name__ == "__main__":
    main(tyro.cli(Args))
