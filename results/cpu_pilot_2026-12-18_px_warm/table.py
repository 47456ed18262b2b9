"""This pilot's tables: the perception sweep's report (report/, written by `newton-stairs sweep perception`), each
P_x's bisection probes, the logged training means over windows of iterations (logs/, by
../cpu_pilot_2026-12-17h_blind_rung/table.py's functions), the iterations whose value loss blew up, and the committed
checkpoints' curriculum levels:

    python results/cpu_pilot_2026-12-18_px_warm/table.py
"""

import gzip
import json
import re
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "cpu_pilot_2026-12-17h_blind_rung"))
from table import level_table, training_table  # noqa: E402

PX = ("0", "0.25", "0.5", "0.75", "1", "1.25")
KEYS = ("/episode/success", "/terrain/level", "/terrain/riser_height")
WINDOWS = ((7325, 7374), (7525, 7574), (7675, 7724))

print((HERE / "report" / "sweep.md").read_text())
print("Bisection probes per P_x (height m: success % of 100 episodes)\n")
print("| P_x [m] | max single step [m] | probes |\n|---|---|---|")
for px in PX:
    row = json.loads((HERE / "report" / f"px{px}.json").read_text())
    probes = ", ".join(f"{h:.3f}: {100 * r:.0f}" for h, r in row["probes"])
    height = "none" if row["max_step_height"] is None else f"{row['max_step_height']:.3f}"
    print(f"| {px} | {height} | {probes} |")

print("\nCost of transport on five risers: success % (climbed / falls), COT median over the climbing episodes\n")
heights = [c["riser_height"] for c in json.loads((HERE / "report" / "px0_cot.json").read_text())["cot"]]
print("| P_x [m] | " + " | ".join(f"{100 * h:g} cm" for h in heights) + " |\n|---|" + "---|" * len(heights))
for px in PX:
    cot = json.loads((HERE / "report" / f"px{px}_cot.json").read_text())["cot"]
    cells = []
    for c in cot:
        value = "-" if c["cost_of_transport"] is None else f"{c['cost_of_transport']:.3f}"
        cells.append(f"{100 * c['success_rate']:.0f} ({c['climbed']} / {c['falls']}) {value}")
    print(f"| {px} | " + " | ".join(cells) + " |")

logs = {f"P_x {px}": (f"train_px{px}_it7325-7724",) for px in PX}
training_table(HERE / "logs", logs, WINDOWS, KEYS)

print("\nIterations whose mean value loss exceeded 1000 (a diverged world, before the guard of this session)\n")
for px in PX:
    text = gzip.open(HERE / "logs" / f"train_px{px}_it7325-7724.log.gz", "rt", errors="replace").read()
    its = re.findall(r"Learning iteration (\d+)/\d+.*?Mean value loss: ([0-9.e+]+)", text, re.S)
    spikes = [f"{it} ({float(v):.2g})" for it, v in its if float(v) > 1000]
    print(f"- P_x {px}: {', '.join(spikes) if spikes else 'none'} of {len(its)} iterations")
checkpoints = sorted((HERE / "checkpoints").glob("*/model_*.pt"))
level_table({f"P_x {p.parent.name[2:]}, it. {p.stem[6:]}": p for p in checkpoints})
