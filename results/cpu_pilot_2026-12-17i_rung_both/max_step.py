"""The max single step of each checkpoint to 1 cm: bisection (``evaluation.max_step_height``, the sweep's search)
over 0.05-0.50 m for the highest single step climbed in >= 50 % of 100 episodes, mean action, the eval's defaults
(the task's forward command's upper bound, the long landing, seed 0). One JSON per checkpoint, in this folder's
max_step/ or in --out:

    python results/cpu_pilot_2026-12-17i_rung_both/max_step.py [--out DIR] <label>=<checkpoint> ...
"""

import argparse
import json
from pathlib import Path

from newton_stairs.evaluation import EvalCfg, checkpoint_spec, max_step_height, single_step_success

HERE = Path(__file__).parent
parser = argparse.ArgumentParser()
parser.add_argument("--out", type=Path, default=HERE / "max_step", help="folder of the JSONs")
parser.add_argument("runs", nargs="+", metavar="LABEL=CHECKPOINT")
args = parser.parse_args()
for arg in args.runs:
    label, checkpoint = arg.split("=", 1)
    spec = checkpoint_spec(Path(checkpoint))
    found = max_step_height(single_step_success(spec, EvalCfg(episodes=100)), tolerance=0.01)
    row = {"checkpoint": checkpoint, "max_step_height": found.height, "probes": [list(p) for p in found.probes]}
    out = args.out / f"{label}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(row, indent=1) + "\n")
    print(f"{label}: max single step {found.height} m; probes (height, success): {found.probes}", flush=True)
