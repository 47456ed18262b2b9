"""Means of the logged training metrics of this pilot's four runs over windows of iterations (logs/*.log.gz,
rsl-rl stdout, parsed by ../campaign_2026-12-17e_h100/progress.py's ``rows``):

    python results/cpu_pilot_2026-12-17e_gate/training_means.py
"""

import gzip
import math
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE.parent / "campaign_2026-12-17e_h100"))
from progress import rows  # noqa: E402

KEYS = ("/gates/w", "/gates/down", "/episode/success", "/terrain/level", "Mean bc loss")
# the runs and the last iteration of each that its evaluated checkpoint saw (the new-teacher runs were stopped a
# few iterations after their model_1500.pt)
RUNS = (
    ("gated-low_it1101-1599", 1599),
    ("gated-ctrl_it1101-1599", 1599),
    ("gated-t2000-low_it1101-1500", 1499),
    ("gated-t2000-ctrl_it1101-1500", 1499),
)
WINDOWS = ((1300, 1359), (1400, 1499), (1500, 1599))


def window_means(log: Path, windows, keys) -> list[tuple[int, int, list[float]]]:
    """(low, high, the mean of each key) per window [low, high] of logged iterations that the gzipped log holds."""
    with gzip.open(log, "rt") as text:
        data = rows(text.read(), keys)
    out = []
    for lo, hi in windows:
        picked = [values for it, values in data if lo <= it <= hi]
        if picked:
            out.append((lo, hi, [statistics.mean(v[k] for v in picked if not math.isnan(v[k])) for k in keys]))
    return out


if __name__ == "__main__":
    print("| run | iterations | " + " | ".join(KEYS) + " |\n|---|---|" + "---|" * len(KEYS))
    for run, last in RUNS:
        for lo, hi, means in window_means(HERE / "logs" / f"{run}.log.gz", [w for w in WINDOWS if w[1] <= last], KEYS):
            print(f"| {run} | {lo}-{hi} | " + " | ".join(f"{m:.3f}" for m in means) + " |")
