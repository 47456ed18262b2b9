"""This pilot's tables: the evaluations (evals/<label>_single, evals/<label>_five), the logged training success
and terrain level over windows of iterations (logs/*.log.gz, parsed as ../cpu_pilot_2026-12-17e_gate/
training_means.py does) and the committed checkpoints' curriculum levels per riser count:

    python results/cpu_pilot_2026-12-17h_blind_rung/table.py
"""

import json
import sys
from pathlib import Path

import numpy as np
import torch

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "cpu_pilot_2026-12-17e_gate"))
from training_means import window_means  # noqa: E402

RUNS = {
    "start": "GPU it. 2525 (the start)",
    "rung02": "first rung 0.02 m",
    **{f"rung02-{it}": "first rung 0.02 m, continued" for it in (3550, 3650, 3724)},
    "rung05": "first rung 0.05 m (control)",
}
KEYS = ("/episode/success", "/terrain/level", "/terrain/riser_height")
WINDOWS = ((2526, 2575), (2726, 2775), (2926, 2975), (3126, 3175), (3275, 3324), (3475, 3524), (3675, 3724))
LOGS = {
    "first rung 0.02 m": ("train_rung0.02_it2526-3324", "train_rung0.02_it3325-3724"),
    "first rung 0.05 m (control)": ("train_rung0.05_it2526-3324",),
}
LEVELS = {
    "GPU it. 2525 (the start)": HERE.parent / "campaign_2026-12-17e_h100/checkpoints/px0/model_2525.pt",
    "first rung 0.02 m, it. 3324": HERE / "checkpoints/px0-rung0.02/model_3324.pt",
    "first rung 0.02 m, it. 3724": HERE / "checkpoints/px0-rung0.02/model_3724.pt",
    "first rung 0.05 m, it. 3324": HERE / "checkpoints/px0-rung0.05/model_3324.pt",
}


def cell(h) -> str:
    lo, hi = h["interval"]
    return f"{100 * h['success_rate']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] ({h['climbed']} / {h['falls']})"


def eval_tables(evals: Path, runs: dict) -> None:
    """The single-step and five-riser tables of ``evals/<label>_<part>/eval.json`` (12-17i: a header again where
    the heights change)."""
    for part, title in (("single", "Single step"), ("five", "Five-riser staircase")):
        print(f"\n{title}: success % [Wilson 95 %] (climbed / falls), 100 episodes per height, mean action\n")
        header = None
        for label, name in runs.items():
            path = evals / f"{label}_{part}" / "eval.json"
            if not path.is_file():
                continue
            for r in json.loads(path.read_text())["results"]:
                heights = [h["riser_height"] for h in r["heights"]]
                if heights != header:
                    print("" if header is None else "\n", end="")
                    print("| run | checkpoint | " + " | ".join(f"{100 * h:.0f} cm" for h in heights) + " |")
                    print("|---|---|" + "---|" * len(heights))
                    header = heights
                it = r["name"].rsplit("model_", 1)[-1]
                print(f"| {name} | {it} | " + " | ".join(cell(h) for h in r["heights"]) + " |")


def training_table(logs_dir: Path, logs: dict, windows, keys) -> None:
    print("\nTraining (logged means over the iterations of each window)\n")
    print("| run | iterations | " + " | ".join(keys) + " |\n|---|---|" + "---|" * len(keys))
    for name, names in logs.items():
        for log in names:
            path = logs_dir / f"{log}.log.gz"
            if path.is_file():
                for lo, hi, means in window_means(path, windows, keys):
                    print(f"| {name} | {lo}-{hi} | " + " | ".join(f"{m:.3f}" for m in means) + " |")


def level_table(levels: dict) -> None:
    print("\nCurriculum levels per riser count (world index mod 3 -> 1, 2, 5 risers)\n")
    print("| checkpoint | risers | mean level | worlds at level 0, 1, ..., 9 | level risers [m] |")
    print("|---|---|---|---|---|")
    for label, path in levels.items():
        if not path.is_file():
            continue
        terrain = json.loads((path.parent / "config.json").read_text())["env"]["terrain"]
        heights = np.linspace(*terrain["riser_range"], terrain["num_levels"])
        levels_now = np.asarray(
            torch.load(path, map_location="cpu", weights_only=False)["infos"]["curricula"]["terrain_levels"]
        )
        counts = terrain["num_steps_choices"]
        for k, count in enumerate(counts):
            group = levels_now[k :: len(counts)]
            spread = ", ".join(str(n) for n in np.bincount(group, minlength=len(heights)))
            span = f"{heights[0]:.3f}, {heights[1]:.3f}, ..., {heights[-1]:.3f}"
            print(f"| {label} | {count} | {group.mean():.2f} | {spread} | {span} |")


if __name__ == "__main__":
    eval_tables(HERE / "evals", RUNS)
    training_table(HERE / "logs", LOGS, WINDOWS, KEYS)
    level_table(LEVELS)
