"""Prints the README's probe table from probes/<run>/<biped>/<probe>.json (python table.py, in this folder)."""

import json
from pathlib import Path

import numpy as np

RUNS = [
    "gpu_it1999",
    "gpu_it1999_no_walls",
    "base-ent0.005_it2199",
    "base-ent0.01_it2199",
    "world-ent0.005_it2199",
    "world-ent0.01_it2199",
    "world-ent0.01_it2699",
]
print(
    "| run | biped | probe | climb latched | ended early | falls: before riser / stairs+landing / past it "
    "| with base or thigh contact | median abs(y) [m] | median tilt [rad] | median time of fall [s] "
    "| median furthest base x [m] | median heading turned [rad] |"
)
print("|" + "---|" * 12)
for run in RUNS:
    for biped in ("px0.75", "px0"):
        for probe in ("step5cm", "flat"):
            path = Path("probes") / run / biped / f"{probe}.json"
            if not path.is_file():
                continue
            r = json.loads(path.read_text())
            falls = r["falls"]
            x = np.array([f["base_x_from_first_riser"] for f in falls])
            landing = r["landing_end_x"] - r["first_riser_x"]
            where = f"{(x < 0).sum()} / {((x >= 0) & (x < landing)).sum()} / {(x >= landing).sum()}"
            touched = sum(max(f["forbidden_contact_force"]) > 1.0 for f in falls)

            def median(key, scale=1.0, fmt=".2f", falls=falls):
                return format(np.median([abs(f[key]) * scale for f in falls]), fmt) if falls else "-"

            dt = 0.02  # control step [s]
            print(
                f"| {run} | {biped} | {probe} | {len(r['latched'])} | {sum(r['ended_early'])} | {where} | {touched} "
                f"| {median('base_y')} | {median('tilt')} | {median('step', dt, '.1f')} "
                f"| {np.median(r['furthest_base_x']):.2f} | {np.median(r['heading_turned']):.1f} |"
            )
