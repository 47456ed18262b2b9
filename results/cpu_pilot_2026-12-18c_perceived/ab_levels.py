"""The A/B runs' terrain curriculum from their training logs: per window of iterations, the mean of the logged
``/terrain/level`` (mean level over the worlds), ``/terrain/riser_height``, ``/episode/climbed`` and
``/episode/success``, one row per run and window, as markdown and JSON (ab_levels.json):

    python results/cpu_pilot_2026-12-18c_perceived/ab_levels.py --window 50 ctrl=<log> fix=<log> ...

(a log may be gzipped).
"""

import argparse
import gzip
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "campaign_2026-12-17e_h100"))
from progress import rows as log_rows  # noqa: E402  (the rsl-rl stdout parser of that folder)

KEYS = ("/terrain/level", "/terrain/riser_height", "/episode/climbed", "/episode/success")
parser = argparse.ArgumentParser()
parser.add_argument("--window", type=int, default=50)
parser.add_argument("--out", type=Path, default=Path(__file__).parent / "ab_levels.json")
parser.add_argument("logs", nargs="+")
args = parser.parse_args()


def iterations(path: Path) -> dict[int, dict[str, float]]:
    """{iteration: {key: value}} of the iterations that logged every key, from an rsl-rl console log."""
    text = (gzip.open(path, "rt") if path.suffix == ".gz" else path.open()).read()
    return {it: v for it, v in log_rows(text, KEYS) if not any(math.isnan(x) for x in v.values())}


result = {}
print("| run | iterations | " + " | ".join(KEYS) + " |")
print("|---|---|" + "---|" * len(KEYS))
for arg in args.logs:
    label, path = arg.split("=", 1)
    rows = iterations(Path(path))
    first = min(rows)
    windows = []
    for lo in range(first, max(rows) + 1, args.window):
        its = [i for i in rows if lo <= i < lo + args.window]
        if not its:
            continue
        means = {k: sum(rows[i][k] for i in its) / len(its) for k in KEYS}
        windows.append({"first": min(its), "last": max(its), **means})
        print(f"| {label} | {min(its)}-{max(its)} | " + " | ".join(f"{means[k]:.3f}" for k in KEYS) + " |")
    result[label] = {"log": path, "windows": windows}
args.out.write_text(json.dumps(result, indent=1) + "\n")
