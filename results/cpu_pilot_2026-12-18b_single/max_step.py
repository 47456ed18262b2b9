"""The max single step of each checkpoint to 1 cm: bisection (``evaluation.max_step_height``, the sweep's search)
over 0.05-0.50 m for the highest single step climbed in >= 50 % of 100 episodes, mean action, the eval's defaults
(the task's forward command's upper bound, the long landing, seed 0), with every probe's climbs and falls. One
JSON per checkpoint in max_step/ (or --out DIR, given first):

    python results/cpu_pilot_2026-12-18b_single/max_step.py [--out DIR] <label>=<checkpoint> ...
"""

import json
import sys
from pathlib import Path

from newton_stairs.evaluation import EvalCfg, checkpoint_spec, max_step_height, single_step_success
from newton_stairs.experiments import probe_results

HERE = Path(__file__).parent
args, out_dir = sys.argv[1:], HERE / "max_step"
if args[:1] == ["--out"]:
    out_dir, args = Path(args[1]), args[2:]
for arg in args:
    label, checkpoint = arg.split("=", 1)
    spec = checkpoint_spec(Path(checkpoint))
    probed = []
    found = max_step_height(single_step_success(spec, EvalCfg(episodes=100), record=probed), tolerance=0.01)
    details = probe_results(probed)
    row = {"checkpoint": checkpoint, "max_step_height": found.height, "probe_results": details}
    out = out_dir / f"{label}.json"
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(row, indent=1) + "\n")
    text = ", ".join(
        f"{p['riser_height']:.3f}: {100 * p['success_rate']:.0f} % ({p['climbed']}/{p['falls']})" for p in details
    )
    print(f"{label}: max single step {found.height} m; probes (success, climbed/falls): {text}", flush=True)
