"""The tables of this pilot's README from its JSON files: the max single step of each checkpoint with its probes,
and the actuator probe's outcomes and saturation per checkpoint and height.

    python results/cpu_pilot_2026-12-18b_single/table.py
"""

import json
from pathlib import Path

HERE = Path(__file__).parent

print("| checkpoint | max single step [m] | probes: height [m]: success % (climbed / falls), 100 episodes each |")
print("|---|---|---|")
for path in sorted((HERE / "max_step").glob("*.json")):
    row = json.loads(path.read_text())
    step = "none" if row["max_step_height"] is None else f"{row['max_step_height']:.3f}"
    probes = "; ".join(
        f"{p['riser_height']:.3f}: {100 * p['success_rate']:.0f} ({p['climbed']} / {p['falls']})"
        for p in row["probe_results"]
    )
    print(f"| {path.stem} | {step} | {probes} |")

print()
print(
    "| checkpoint | riser [cm] | success / climbed then fell / fell before climbing / neither (never within 0.3 m) "
    "| steps near the riser at >= 95 % of an effort limit, most-saturated joint: success; fell before climbing |"
)
print("|---|---|---|---|")
for path in sorted(
    (HERE / "saturation").glob("*.json"), key=lambda p: (p.stem.rsplit("_", 1)[0], int(p.stem.rsplit("_", 1)[1][:-2]))
):
    row = json.loads(path.read_text())
    o = row["outcomes"]
    counts = (
        f"{o['success']} / {o['climbed then fell']} / {o['fell before climbing']} / {o['neither']} "
        f"({o['never within 0.3 m of the riser']})"
    )
    cells = []
    for kind in ("success", "fell before climbing"):
        r = row["by_outcome"].get(kind)
        if r is None:
            cells.append("-")
            continue
        joint, share = max(r["saturated_share"].items(), key=lambda kv: kv[1])
        cells.append(f"{100 * share:.1f} % ({joint})")
    label = path.stem.rsplit("_", 1)[0]
    print(f"| {label} | {round(100 * row['riser_height'])} | {counts} | {'; '.join(cells)} |")
