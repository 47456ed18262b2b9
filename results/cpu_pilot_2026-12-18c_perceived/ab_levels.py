"""The A/B runs' terrain curriculum from their training logs: per window of iterations, the mean of the logged
``/terrain/level`` (mean level over the worlds), ``/terrain/riser_height``, ``/episode/climbed`` and
``/episode/success``, one row per run and window, as markdown and JSON (ab_levels.json):

    python results/cpu_pilot_2026-12-18c_perceived/ab_levels.py --window 50 ctrl=<log> fix=<log> ...

(a log may be gzipped).
"""

import argparse
import gzip
import json
import re
from pathlib import Path

KEYS = ("/terrain/level", "/terrain/riser_height", "/episode/climbed", "/episode/success")
parser = argparse.ArgumentParser()
parser.add_argument("--window", type=int, default=50)
parser.add_argument("--out", type=Path, default=Path(__file__).parent / "ab_levels.json")
parser.add_argument("logs", nargs="+")
args = parser.parse_args()


def iterations(path: Path) -> dict[int, dict[str, float]]:
    """{iteration: {key: value}} from an rsl-rl console log."""
    text = (gzip.open(path, "rt") if path.suffix == ".gz" else path.open()).read()
    text = re.sub(r"\x1b\[[0-9;]*m", "", text)
    rows, it = {}, None
    for line in text.splitlines():
        m = re.search(r"Learning iteration (\d+)/", line)
        if m:
            it = int(m.group(1))
            rows[it] = {}
            continue
        m = re.match(r"\s*(/[\w/]+): (-?[\d.]+)", line)
        if it is not None and m and m.group(1) in KEYS:
            rows[it][m.group(1)] = float(m.group(2))
    return rows


result = {}
print("| run | iterations | " + " | ".join(KEYS) + " |")
print("|---|---|" + "---|" * len(KEYS))
for arg in args.logs:
    label, path = arg.split("=", 1)
    rows = iterations(Path(path))
    first = min(rows)
    windows = []
    for lo in range(first, max(rows) + 1, args.window):
        its = [i for i in rows if lo <= i < lo + args.window and len(rows[i]) == len(KEYS)]
        if not its:
            continue
        means = {k: sum(rows[i][k] for i in its) / len(its) for k in KEYS}
        windows.append({"first": min(its), "last": max(its), **means})
        print(f"| {label} | {min(its)}-{max(its)} | " + " | ".join(f"{means[k]:.3f}" for k in KEYS) + " |")
    result[label] = {"log": path, "windows": windows}
args.out.write_text(json.dumps(result, indent=1) + "\n")
