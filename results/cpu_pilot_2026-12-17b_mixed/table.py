"""Prints the README's tables from eval*/eval.json, probes/*.json and the training logs (python table.py, in this
folder; the training-log rows need the run folders under /tmp/d5/runs/cpu_pilot_heading of the machine they ran
on)."""

import json
import sys
from pathlib import Path

import numpy as np

RUNS = [
    ("single_it3597", "before: single steps, it. 3597 (the single-step pilot)"),
    ("single_it3996", "single steps, 400 it. more (it. 3996)"),
    ("mixed_it3996", "mixed 1 / 2 / 5 risers, 400 it. (it. 3996)"),
    ("mixed_it4395", "mixed, 800 it. (it. 4395)"),
    ("mixed_it4795", "mixed, 1200 it. (it. 4795)"),
    ("mixed_it5195", "mixed, 1600 it. (it. 5195)"),
    ("mixed_seed1_it4395", "mixed, 800 it., the last 400 with seed 1 (it. 4395)"),
    ("symmetry_it4395", "mixed, 800 it., the last 400 with the symmetry loss (it. 4395)"),
]
BEFORE = Path("../cpu_pilot_2026-12-17_single_step")


def evaluation(folder: Path):
    path = folder / "eval.json"
    return json.loads(path.read_text())["results"][0] if path.is_file() else None


def cell(h) -> str:
    lo, hi = h["interval"]
    return f"{100 * h['success_rate']:.1f} [{100 * lo:.1f}, {100 * hi:.1f}] ({h['climbed']} / {h['falls']})"


for risers, prefix, before in ((1, "eval_", "eval_it3597"), (5, "eval5_", None)):
    print(f"\n{risers} riser(s): success % [Wilson 95 %] (climbed / falls), 100 episodes per height")
    rows = []
    for name, label in RUNS:
        folder = Path(f"{prefix}{name}")
        if name == "single_it3597" and before:
            folder = BEFORE / before
        r = evaluation(folder)
        if r is not None:
            rows.append((label, r))
    heights = sorted({h["riser_height"] for _, r in rows for h in r["heights"]})
    print("| checkpoint | " + " | ".join(f"{100 * h:.0f} cm" for h in heights) + " |")
    print("|---|" + "---|" * len(heights))
    for label, r in rows:
        by = {h["riser_height"]: h for h in r["heights"]}
        print(f"| {label} | " + " | ".join(cell(by[h]) if h in by else "-" for h in heights) + " |")

print("\n| checkpoint | risers (5 cm) | climb latched (of 64) | ended early | median furthest base x [m] |")
print("|---|---|---|---|---|")
for name, label in RUNS:
    for risers in (2, 5):
        path = Path("probes") / f"{name}_risers{risers}.json"
        if name == "single_it3597" and not path.is_file():  # the single-step pilot's probe
            path = BEFORE / "probes" / f"single_step_it3597_risers{risers}.json"
        if not path.is_file():
            continue
        r = json.loads(path.read_text())
        x = np.median(r["furthest_base_x"])
        print(f"| {label} | {risers} | {len(r['latched'])} | {sum(r['ended_early'])} | {x:.2f} |")

runs = Path("/tmp/d5/runs/cpu_pilot_heading")
if runs.is_dir():
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
    from training_curves import read_run

    print(
        "\n| run | iterations | /terrain/level first / last 50 it. | /episode/climbed first / last 50 it. | "
        "/terrain/num_steps last 50 it. |"
    )
    print("|---|---|---|---|---|")
    for name, lo, hi in (
        ("ss2-px0.75", 3598, 3996),
        ("mx-px0.75", 3598, 3996),
        ("mx2-px0.75", 3997, 4395),
        ("mx2-px0.75", 4396, 4795),
        ("mx2-px0.75", 4796, 5195),
        ("mx2s1-px0.75", 3997, 4395),
        ("mxs-px0.75", 3997, 4395),
    ):
        if not (runs / name).is_dir():
            continue
        d = read_run(runs / name)

        def series(key, d=d, lo=lo, hi=hi):
            return np.array([v for it, v in d.get(key, []) if lo <= it <= hi])

        level, climbed, steps = series("/terrain/level"), series("/episode/climbed"), series("/terrain/num_steps")
        if not len(level):
            continue
        mean_steps = f"{steps[-50:].mean():.2f}" if len(steps) else "1 (fixed)"
        print(
            f"| {name} | {lo}-{hi} | {level[:50].mean():.2f} / {level[-50:].mean():.2f} | "
            f"{climbed[:50].mean():.3f} / {climbed[-50:].mean():.3f} | {mean_steps} |"
        )
