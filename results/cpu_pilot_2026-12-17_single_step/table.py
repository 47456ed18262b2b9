"""Prints the README's tables from probes/*.json and the training logs (python table.py, in this folder; the
training-log rows need the run folders under /tmp/d5/runs/cpu_pilot_heading of the machine they ran on)."""

import json
import sys
from pathlib import Path

import numpy as np

PROBES = [
    ("before_it2797", "before: five-riser training, it. 2797"),
    ("single_step_it3197", "single steps, it. 3197"),
    ("single_step_it3597", "single steps, it. 3597"),
]
print("| checkpoint | risers (5 cm) | climb latched (of 64) | ended early | median furthest base x [m] |")
print("|---|---|---|---|---|")
for name, label in PROBES:
    for risers in (1, 2, 5):
        path = Path("probes") / f"{name}_risers{risers}.json"
        if not path.is_file():
            continue
        r = json.loads(path.read_text())
        x = np.median(r["furthest_base_x"])
        print(f"| {label} | {risers} | {len(r['latched'])} | {sum(r['ended_early'])} | {x:.2f} |")

runs = Path("/tmp/d5/runs/cpu_pilot_heading")
if runs.is_dir():
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
    from training_curves import read_run

    print()
    print("| run | iterations | /terrain/level, last 50 it. | its max | /episode/climbed, last 50 it. |")
    print("|---|---|---|---|---|")
    for name, lo, hi in (
        ("px0.75-k0.5-short-cont", 2398, 2797),
        ("ss-px0.75", 2798, 3197),
        ("ss-px0.75", 3198, 3597),
        ("ss-px0.75-seed1", 2798, 3197),
        ("ss-px0", 2399, 2798),
    ):
        if not (runs / name).is_dir():
            continue
        d = read_run(runs / name)
        level = np.array([v for it, v in d["/terrain/level"] if lo <= it <= hi])
        climbed = np.array([v for it, v in d["/episode/climbed"] if lo <= it <= hi])
        if len(level):
            print(f"| {name} | {lo}-{hi} | {level[-50:].mean():.2f} | {level.max():.2f} | {climbed[-50:].mean():.3f} |")
