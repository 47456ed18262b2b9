"""Learning curves of training runs from their TensorBoard logs: a JSON of every scalar and a PNG chart.

    python tools/training_curves.py runs/gpu/teacher runs/gpu/ppo runs/gpu/ppo-bc runs/gpu/gated-ppo-bc \
        --out results/gpu_short_runs

Reads rsl-rl's event files (``Train/mean_reward``, ``Perf/total_fps``, ``Loss/bc`` ...) with TensorBoard's
own reader and draws the chart with matplotlib.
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


def read_run(run: Path) -> dict[str, list[tuple[int, float]]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    files = sorted(run.glob("events.out.tfevents.*"))
    if not files:
        raise SystemExit(f"error: {run} has no TensorBoard events file")
    acc = EventAccumulator(str(files[-1]), size_guidance={"scalars": 0})
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


def run_label(run: Path, runs: tuple[Path, ...]) -> str:
    """The run folder's name, or parent/name where several runs share a name (<algo>/seed0)."""
    clash = sum(r.name == run.name for r in runs) > 1
    return f"{run.parent.name}/{run.name}" if clash else run.name


def main(args: Args) -> None:
    data = {run_label(run, args.runs): read_run(run) for run in args.runs}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.with_suffix(".json").write_text(json.dumps(data, indent=1) + "\n")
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
        print(name, {k: round(v, 3) for k, v in last.items()})


if __name__ == "__main__":
    main(tyro.cli(Args))
