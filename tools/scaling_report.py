"""Multi-GPU scaling from training runs with 1, 2, 4 ... processes (issue 8): throughput, scaling efficiency
and learning per wall-clock minute, from the runs' TensorBoard logs.

    python tools/scaling_report.py runs/gpu/scaling/gpus1 runs/gpu/scaling/gpus2 runs/gpu/scaling/gpus4 \
        --out results/scaling

Each run folder is one ``newton-stairs train --distributed --nproc-per-node G`` run (G read from its name,
``gpus<G>``). Throughput is rsl-rl's ``Perf/total_fps`` (rank 0's iteration time over the steps of every
rank), averaged from the third logged iteration on; efficiency = fps_G / (G * fps_1). Learning per minute
is ``Train/mean_reward/time`` (mean episode return against wall-clock seconds): the report gives each run's
return at the longest time every run reached, so a faster setting must also learn at least as fast. Writes
``<out>.json``, ``<out>.md`` and ``<out>.png``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import tyro


@dataclass
class Args:
    runs: tyro.conf.Positional[tuple[Path, ...]]
    """Run folders named gpus<G>."""
    out: Path = Path("results/scaling")


def gpu_count(run: Path) -> int:
    match = re.fullmatch(r"gpus(\d+)", run.name)
    if match is None:
        raise SystemExit(f"error: run folder {run} must be named gpus<G> (the process count)")
    return int(match.group(1))


def summarise(runs: dict[int, dict[str, list[tuple[float, float]]]]) -> dict:
    """Per process count: mean fps (from the third iteration), efficiency against 1 process, and the mean
    return at the common wall-clock horizon (the shortest run's last logged time; None, and no returns,
    while some run has not finished an episode)."""
    fps = {}
    for g, scalars in runs.items():
        values = [v for _, v in scalars["Perf/total_fps"]]
        fps[g] = float(np.mean(values[2:] or values))  # the first iterations include warm-up
    curves = {g: s.get("Train/mean_reward/time", []) for g, s in runs.items()}
    # the common horizon: the shortest run's last logged time (None until every run finished an episode)
    horizon = min(c[-1][0] for c in curves.values()) if all(curves.values()) else None
    rows = []
    for g in sorted(runs):
        before = [v for t, v in curves[g] if horizon is not None and t <= horizon]
        rows.append(
            {
                "gpus": g,
                "env_steps_per_s": round(fps[g]),
                "efficiency": round(fps[g] / (g * fps[1]), 3) if 1 in fps else None,
                "return_at_horizon": before[-1] if before else None,
            }
        )
    return {"horizon_s": horizon, "rows": rows}


def main(args: Args) -> None:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    runs = {}
    for run in args.runs:
        files = sorted(run.glob("events.out.tfevents.*"))
        if not files:
            raise SystemExit(f"error: {run} has no TensorBoard events file")
        acc = EventAccumulator(str(files[-1]), size_guidance={"scalars": 0})
        acc.Reload()
        runs[gpu_count(run)] = {t: [(e.step, e.value) for e in acc.Scalars(t)] for t in acc.Tags()["scalars"]}
    report = summarise(runs)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps(report, indent=2) + "\n")
    horizon = "-" if report["horizon_s"] is None else f"{report['horizon_s']:.0f} s"
    lines = [
        f"| GPUs | env-steps/s | scaling efficiency | mean return at {horizon} |",
        "|---:|---:|---:|---:|",
    ]
    for r in report["rows"]:
        eff = "-" if r["efficiency"] is None else f"{r['efficiency']:.2f}"
        ret = "-" if r["return_at_horizon"] is None else f"{r['return_at_horizon']:.2f}"
        lines.append(f"| {r['gpus']} | {r['env_steps_per_s']:,} | {eff} | {ret} |")
    args.out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 3.5), layout="constrained")
    ax_fps, ax_ret = fig.subplots(1, 2)
    gpus = [r["gpus"] for r in report["rows"]]
    ax_fps.plot(gpus, [r["env_steps_per_s"] for r in report["rows"]], "o-", label="measured")
    if 1 in runs:
        one = report["rows"][0]["env_steps_per_s"]
        ax_fps.plot(gpus, [g * one for g in gpus], "--", color="gray", label="linear")
    ax_fps.set_xlabel("GPUs")
    ax_fps.set_ylabel("env-steps/s")
    ax_fps.legend(fontsize="small")
    for g in sorted(runs):
        curve = runs[g].get("Train/mean_reward/time", [])
        if curve:
            t, v = zip(*curve, strict=True)
            ax_ret.plot(np.array(t) / 60, v, label=f"{g} GPU(s)")
    ax_ret.set_xlabel("wall-clock [min]")
    ax_ret.set_ylabel("mean episode return")
    ax_ret.legend(fontsize="small")
    fig.savefig(args.out.with_suffix(".png"), dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main(tyro.cli(Args))
