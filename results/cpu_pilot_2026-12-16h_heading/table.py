"""Prints the README's probe table from probes/<name>/<probe>.json (python table.py, in this folder)."""

import json
from pathlib import Path

import numpy as np

ROWS = [  # probe folder, what it is
    ("gpu_it1999", "GPU scan biped (P_x 0.75 m), it. 1999"),
    ("gpu_it1999_eval-k0.5", "the same, heading hold 0.5 only in the probe"),
    ("base-ent0.01_it2199", "CPU control, no heading hold, it. 2199 (the 12-16e run)"),
    ("k0_it2398", "CPU control, no heading hold, it. 2398"),
    ("k0.5_it2200", "CPU heading hold 0.5, it. 2200"),
    ("k0.5_it2398", "CPU heading hold 0.5, it. 2398"),
    ("k1.0_it2200", "CPU heading hold 1.0, it. 2200"),
    ("k1.0_it2398", "CPU heading hold 1.0, it. 2398"),
    ("gpu_it1999_px0", "GPU blind biped (P_x 0), it. 1999"),
    ("gpu_it1999_px0_eval-k0.5", "the same, heading hold 0.5 only in the probe"),
    ("px0_k0.5_it2398", "CPU blind biped, heading hold 0.5, it. 2398"),
    ("k0.5_long_model_2797", "CPU scan biped, heading hold 0.5, long landing, it. 2797"),
    ("k0.5_short_model_2797", "CPU scan biped, heading hold 0.5, 2 m landing, it. 2797"),
    ("k0.5_seed1_it2398", "CPU scan biped, heading hold 0.5, seed 1, it. 2398"),
]
print(
    "| biped | probe | climb latched | ended early | falls: before riser / stairs+landing / past it "
    "| median furthest base x [m] | median largest abs(heading) [rad] |"
)
print("|" + "---|" * 7)
for folder, label in ROWS:
    for probe in ("step5cm", "flat"):
        path = Path("probes") / folder / f"{probe}.json"
        if not path.is_file():
            continue
        r = json.loads(path.read_text())
        x = np.array([f["base_x_from_first_riser"] for f in r["falls"]])
        landing = r["landing_end_x"] - r["first_riser_x"]
        where = f"{(x < 0).sum()} / {((x >= 0) & (x < landing)).sum()} / {(x >= landing).sum()}"
        print(
            f"| {label} | {probe} | {len(r['latched'])} | {sum(r['ended_early'])} | {where} "
            f"| {np.median(r['furthest_base_x']):.2f} | {np.median(r['heading_max_abs']):.2f} |"
        )
