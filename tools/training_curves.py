"""Learning curves of training runs from their TensorBoard logs: a JSON of every scalar and a PNG chart.

    python tools/training_curves.py runs/gpu/teacher runs/gpu/ppo runs/gpu/ppo-bc runs/gpu/gated-ppo-bc \
        --out results/gpu_short_runs

Reads rsl-rl's event files (``Train/mean_reward``, ``Perf/total_fps``, ``Loss/bc`` ...) with TensorBoard's
own reader and draws the chart with matplotlib. A run resumed over several processes has one events file
per process: they are merged in the order they were written (a later file's value wins at a repeated
iteration). The JSON's ``throughput`` gives each run's env-steps/s from its events' wall-clock times
(num_envs x num_steps_per_env per iteration, from the run's config.json) and, for runs trained at the same
time (``reproduce --jobs``), their total env-steps over the wall-clock time any of them was training.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import tyro

PLOTS = (
    ("Train/mean_reward", "mean episode return"),
    ("Train/mean_episode_length", "mean episode length [steps]"),
    ("/episode/success", "stair success (training episodes)"),
    ("/terrain/riser_height", "curriculum riser height [m] (mean)"),
    ("Perf/total_fps", "env-steps/s (collection + update)"),
    ("Loss/bc", "L_bc (students)"),
)


@dataclass
class Args:
    runs: tyro.conf.Positional[tuple[Path, ...]]
    """Run folders (each holds one rsl-rl events file)."""
    out: Path = Path("results/curves")
    """Writes <out>.json and <out>.png."""


TIMED_TAG = "Perf/total_fps"
"""Written by rsl-rl at every iteration: its wall-clock times time the iterations."""


def event_files(run: Path) -> list[Path]:
    """The run's events files in the order they were written (the name's unix time, then the name)."""
    files = list(run.glob("events.out.tfevents.*"))
    if not files:
        raise SystemExit(f"error: {run} has no TensorBoard events file")
    return sorted(files, key=lambda f: (int(f.name.split(".")[3]), f.name))


def _scalars(path: Path) -> dict[str, list]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(path), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: acc.Scalars(tag) for tag in acc.Tags()["scalars"]}


def read_run(run: Path) -> dict[str, list[tuple[int, float]]]:
    """Every scalar tag -> [(iteration, value)], merged over the run's events files."""
    merged: dict[str, dict[int, float]] = {}
    for path in event_files(run):
        for tag, events in _scalars(path).items():
            merged.setdefault(tag, {}).update((e.step, e.value) for e in events)
    return {tag: sorted(values.items()) for tag, values in merged.items()}


def run_segments(run: Path) -> list[tuple[float, float, int]]:
    """(first, last wall-clock time [s], iterations timed between them) per events file."""
    segments = []
    for path in event_files(run):
        events = _scalars(path).get(TIMED_TAG, [])
        if len(events) >= 2:
            segments.append((events[0].wall_time, events[-1].wall_time, len(events) - 1))
    return segments


def steps_per_iteration(run: Path) -> int:
    train = json.loads((run / "config.json").read_text())["train"]
    return int(train["num_envs"]) * int(train["algo_cfg"]["num_steps_per_env"])


def union_seconds(intervals: list[tuple[float, float]]) -> float:
    """Length of the union of [start, end] intervals."""
    total, end = 0.0, float("-inf")
    for lo, hi in sorted(intervals):
        if hi > end:
            total += hi - max(lo, end)
            end = hi
    return total


def throughput(runs: dict[str, Path]) -> dict:
    """Per run: iterations timed, wall seconds, env-steps/s; all: total env-steps / union of their times."""
    rows, intervals, total_steps = {}, [], 0
    for name, run in runs.items():
        segments = run_segments(run)
        steps = steps_per_iteration(run) * sum(n for _, _, n in segments)
        seconds = sum(hi - lo for lo, hi, _ in segments)
        rows[name] = {
            "iterations_timed": sum(n for _, _, n in segments),
            "wall_s": round(seconds, 1),
            "env_steps_per_s": round(steps / seconds) if seconds > 0 else None,
        }
        intervals += [(lo, hi) for lo, hi, _ in segments]
        total_steps += steps
    span = union_seconds(intervals)
    overall = {"env_steps": total_steps, "wall_s": round(span, 1)}
    overall["env_steps_per_s"] = round(total_steps / span) if span > 0 else None
    return {"runs": rows, "all": overall}


def run_label(run: Path, runs: tuple[Path, ...]) -> str:
    """The run folder's name, or parent/name where several runs share a name (<algo>/seed0)."""
    clash = sum(r.name == run.name for r in runs) > 1
    return f"{run.parent.name}/{run.name}" if clash else run.name


def main(args: Args) -> None:
    labels = {run_label(run, args.runs): run for run in args.runs}
    data = {name: read_run(run) for name, run in labels.items()}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    speed = throughput(labels)
    args.out.with_suffix(".json").write_text(json.dumps(data | {"throughput": speed}, indent=1) + "\n")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(PLOTS), figsize=(4.2 * len(PLOTS), 3.4))
    colors = {name: f"C{i}" for i, name in enumerate(data)}  # one colour per run in every panel
    for ax, (tag, label) in zip(axes, PLOTS, strict=True):
        for name, scalars in data.items():
            if tag in scalars:
                steps, values = zip(*scalars[tag], strict=True)
                ax.plot(steps, values, label=name, color=colors[name])
        ax.set_xlabel("iteration")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out.with_suffix(".png"), dpi=110)
    for name, scalars in data.items():
        last = {tag: scalars[tag][-1][1] for tag, _ in PLOTS if tag in scalars}
        print(name, {k: round(v, 3) for k, v in last.items()}, speed["runs"][name])
    print("all runs:", speed["all"])


if __name__ == "__main__":
    main(tyro.cli(Args))
