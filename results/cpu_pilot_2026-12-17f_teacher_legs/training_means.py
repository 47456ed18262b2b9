"""This pilot's training numbers: the logged success over windows of iterations (logs/*.log.gz, parsed as
../cpu_pilot_2026-12-17e_gate/training_means.py does), each run's training time at its last logged iteration,
and the std of each committed checkpoint's eight actions (six legs, two wheels):

    python results/cpu_pilot_2026-12-17f_teacher_legs/training_means.py
"""

import gzip
import sys
from pathlib import Path

import torch

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "cpu_pilot_2026-12-17e_gate"))
sys.path.insert(0, str(HERE.parent / "campaign_2026-12-17e_h100"))
from progress import elapsed  # noqa: E402
from training_means import window_means  # noqa: E402

# each log and its windows [low, high] of iterations
RUNS = {
    "gated-wstd0.2_it1501-1799": ((1541, 1580), (1700, 1799)),
    "gated-ctrl_it1501-1799": ((1541, 1580), (1700, 1799)),
    "ppo-from1100-wstd0.2_it1101-1399": ((1350, 1399),),
    "ppo-bc-from1100-wstd0.2_it1101-1399": ((1350, 1399),),
    "gated-ppo-bc-from1100-wstd0.2_it1101-1399": ((1350, 1399),),
    "ppo-from1100-wstd0.2_it1400-1649": ((1600, 1649),),
    "ppo-bc-from1100-wstd0.2_it1400-1649": ((1600, 1649),),
    "gated-ppo-bc-from1100-wstd0.2_it1400-1649": ((1600, 1649),),
    "ppo-from1100-wstd0.2_it1651-2099": ((1850, 1899), (2050, 2099)),
    "ppo-bc-from1100-wstd0.2_it1651-2099": ((1850, 1899), (2050, 2099)),
    "gated-ppo-bc-from1100-wstd0.2_it1651-2099": ((1850, 1899), (2050, 2099)),
    "ppo-bc-from1100-wstd0.2-seed1_it1101-1649": ((1600, 1649),),
    "gated-ppo-bc-from1100-wstd0.2-seed1_it1101-1649": ((1600, 1649),),
}

print("| run | iterations | /episode/success |\n|---|---|---|")
for run, windows in RUNS.items():
    for lo, hi, (success,) in window_means(HERE / "logs" / f"{run}.log.gz", windows, ("/episode/success",)):
        print(f"| {run} | {lo}-{hi} | {success:.3f} |")
print()
for run in RUNS:
    with gzip.open(HERE / "logs" / f"{run}.log.gz", "rt") as log:
        elapsed(run, log.read())
print()
for checkpoint in sorted((HERE / "checkpoints").glob("*/model_*.pt")):
    std = torch.load(checkpoint, map_location="cpu", weights_only=False)["actor_state_dict"]["distribution.std_param"]
    print(f"{checkpoint.relative_to(HERE)}: action std {[round(float(s), 3) for s in std]}")
