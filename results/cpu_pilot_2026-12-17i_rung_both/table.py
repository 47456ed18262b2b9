"""This pilot's tables, by ../cpu_pilot_2026-12-17h_blind_rung/table.py's functions: the evaluations (evals/), beside
the 12-17h blind seed-0 run's and the scan biped's start (12-17e), the 1 cm max single steps (max_step/), the logged
training means over windows of iterations (logs/) and the committed checkpoints' curriculum levels:

    python results/cpu_pilot_2026-12-17i_rung_both/table.py
"""

import json
import sys
from pathlib import Path

HERE = Path(__file__).parent
H = HERE.parent / "cpu_pilot_2026-12-17h_blind_rung"
sys.path.insert(0, str(H))
from table import cell, eval_tables, level_table, training_table  # noqa: E402

KEYS = ("/episode/success", "/terrain/level", "/terrain/riser_height")
WINDOWS = (
    (2526, 2575),
    (2926, 2975),
    (3275, 3324),
    (3675, 3724),
    (6526, 6575),
    (6926, 6975),
    (7275, 7324),
    (7675, 7724),
)

print("## Blind biped (P_x 0), 2 cm first rung: seed 1 (this pilot) and seed 0 (12-17h)")
eval_tables(HERE / "evals", {"blind-s1": "seed 1", "blind-s1-3724": "seed 1, continued"})
eval_tables(H / "evals", {"rung02": "seed 0 (12-17h)", "rung02-3650": "seed 0 (12-17h), continued"})
print("\n## Scan biped (P_x 0.75 m): its start (12-17e, trained on the 5 cm first rung) and 800 iterations on the 2 cm")
eval_tables(HERE.parent / "campaign_2026-12-17e_h100" / "cpu_evals", {"px0.75_it6525": "start (12-17e)"})
eval_tables(HERE / "evals", {"scan": "2 cm rung", "scan-7724": "2 cm rung, continued"})

print("\nSingle steps of 10.5-14 cm (evals/scan_band): success % [Wilson 95 %] (climbed / falls), 100 episodes\n")
band = json.loads((HERE / "evals" / "scan_band" / "eval.json").read_text())["results"]
print("| checkpoint | " + " | ".join(f"{100 * h['riser_height']:g} cm" for h in band[0]["heights"]) + " |")
print("|---|" + "---|" * len(band[0]["heights"]))
for r in band:
    print(f"| {r['name']} | " + " | ".join(cell(h) for h in r["heights"]) + " |")

print("\nMax single step to 1 cm (bisection, >= 50 % of 100 episodes)\n")
print("| checkpoint | max single step [m] | probes (height m: success %) |\n|---|---|---|")
for path in sorted((HERE / "max_step").glob("*.json")):
    row = json.loads(path.read_text())
    probes = ", ".join(f"{h:.3f}: {100 * r:.0f}" for h, r in row["probes"])
    height = "none" if row["max_step_height"] is None else f"{row['max_step_height']:.3f}"
    print(f"| {path.stem} | {height} | {probes} |")

LOGS = {
    "blind, seed 0 (12-17h)": ("../../cpu_pilot_2026-12-17h_blind_rung/logs/train_rung0.02_it2526-3324",),
    "blind, seed 1": ("train_blind_s1_it2526-3324", "train_blind_s1_it3325-3724"),
    "scan": ("train_scan_it6526-7324", "train_scan_it7325-7724"),
}
training_table(HERE / "logs", LOGS, WINDOWS, KEYS)
level_table({p.parent.name + ", it. " + p.stem[6:]: p for p in sorted((HERE / "checkpoints").glob("*/model_*.pt"))})
