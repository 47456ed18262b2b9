"""Prints the terrain-curriculum levels that the committed checkpoints' curricula hold: over all worlds for the
runs that draw a world's riser count at each reset, per count for the run that keeps one per world (world index
mod 3 -> 1, 2, 5 risers); with each level's riser height from the run's config (python levels.py, in this folder).
Other checkpoints (each with its run's config.json beside it): python levels.py LABEL=PATH ...
"""

import json
import sys
from pathlib import Path

import numpy as np
import torch

CHECKPOINTS = [
    (
        "drawn at each reset, it. 5195 (the 12-17b pilot)",
        "../cpu_pilot_2026-12-17b_mixed/checkpoints/px0.75-mixed/model_5195.pt",
    ),
    ("drawn at each reset, it. 6394", "checkpoints/px0.75-drawn/model_6394.pt"),
    ("kept per world, it. 5994", "checkpoints/px0.75-per-world/model_5994.pt"),
    ("kept per world, seed 1, it. 5993", "checkpoints/px0.75-per-world-seed1/model_5993.pt"),
]
if sys.argv[1:]:
    CHECKPOINTS = [tuple(arg.split("=", 1)) for arg in sys.argv[1:]]

print("| checkpoint | worlds | mean level | worlds at level 0, 1, ..., 9 | share on risers >= 0.15 m |")
print("|---|---|---|---|---|")
for label, name in CHECKPOINTS:
    path = Path(name)
    if not path.is_file():
        continue
    run = json.loads((path.parent / "config.json").read_text())["env"]["terrain"]
    heights = np.linspace(*run["riser_range"], run["num_levels"])  # the levels' risers, linear in between
    levels = np.asarray(
        torch.load(path, map_location="cpu", weights_only=False)["infos"]["curricula"]["terrain_levels"]
    )
    if run.get("num_steps_per_world"):  # configs saved before it existed: drawn at each reset
        counts = run["num_steps_choices"]
        groups = [(f"{c} riser(s)", levels[k :: len(counts)]) for k, c in enumerate(counts)]
    else:
        groups = [("all", levels)]
    for worlds, group in groups:
        spread = ", ".join(str(n) for n in np.bincount(group, minlength=len(heights)))
        share = 100 * np.mean(heights[group] >= 0.15 - 1e-9)
        print(f"| {label} | {worlds} | {group.mean():.2f} | {spread} | {share:.1f} % |")
