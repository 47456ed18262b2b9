"""Prints the README's probe table and the per-fall numbers of its text, from probes/<run>/<biped>/<probe>.json
(python table.py, in this folder)."""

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


def details():
    """The README's other per-fall numbers of the GPU bipeds (it. 1999) on the flat, from the same JSON."""
    for run, biped in (("gpu_it1999", "px0.75"), ("gpu_it1999", "px0"), ("gpu_it1999_no_walls", "px0")):
        r = json.loads((Path("probes") / run / biped / "flat.json").read_text())
        falls, early = r["falls"], np.array(r["ended_early"])
        lasted = np.array(r["furthest_base_x"])[~early]
        forces = [max(f["forbidden_contact_force"]) for f in falls]
        # forward progress of a falling episode: base x at its fall over its time [m/s] (control step 0.02 s)
        speed = [(f["base_x_from_first_riser"] + r["first_riser_x"]) / (f["step"] * 0.02) for f in falls]
        print(
            f"{run} {biped} flat: {len(lasted)} episodes lasted, furthest x median "
            f"{np.median(lasted) if lasted.size else float('nan'):.1f} m; falls {len(falls)}: base y > 0 in "
            f"{sum(f['base_y'] > 0 for f in falls)}, |y| {min(abs(f['base_y']) for f in falls):.1f}-"
            f"{max(abs(f['base_y']) for f in falls):.1f} m, largest contact force {min(forces):.0f}-"
            f"{max(forces):.0f} N, "
            f"forward progress median {np.median(speed):.2f} m/s"
        )


details()
