"""The numbers this folder's README (and the top-level README) quote from the gate trace and the climb probes:
per-riser wheel f_xy peaks and the BC weight w before the stairs and on the landing (eval_gpu/gates.json), and
each probe's falls by kind (against a side wall or not, on the landing or the stairs, tipped over) and the heading
error of the episodes that ended early against the others (every probe_<algo>_*.json, e.g. probe_ppo_15cm.json).

    python results/campaign_2026-12-20c_h200/trace_numbers.py [FOLDER]

FOLDER (default this one) is another campaign folder with the same files, e.g. results/campaign_2026-12-20d_h200;
its gate trace's run of each algo (whatever its seed) is read, and a probe it lacks is skipped.
"""

import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent
RUNS = ("ppo", "ppo-bc", "gated-ppo-bc")
WALL_Y = 0.5  # [m] a base this far to the side touches a side wall (0.75 m) with its body
TIPPED = 0.2  # [rad] tilt from upright of a base that tipped over


def gates() -> None:
    trace = json.loads((HERE / "eval_gpu" / "gates.json").read_text())
    for algo in RUNS:
        run = next(run for name, run in trace.items() if name.split("/")[0] == algo)
        x, w = np.array(run["base_x"]), np.array(run["w"])
        f_xy = np.array(run["f_xy"])
        f_xy = f_xy.max(axis=-1) if f_xy.ndim > 1 else f_xy  # the larger of the two wheels
        risers = run["riser_x"]
        # "-": the episode's base never came near that riser (or the landing)
        peaks = [_fmt(f_xy[(x > r - 0.4) & (x < r + 0.3)], np.max, ".0f") for r in risers]
        before, landing = _fmt(w[x < risers[0] - 0.2], np.mean, ".2f"), _fmt(w[x > risers[-1] + 0.5], np.mean, ".2f")
        print(
            f"{algo}: f_xy peak per riser {' '.join(peaks)} N; mean w before the first riser {before},"
            f" on the landing {landing}"
        )


def _fmt(values: np.ndarray, reduce, spec: str) -> str:
    return format(reduce(values), spec) if values.size else "-"


def probes() -> None:
    for algo in RUNS:
        for path in sorted(HERE.glob(f"probe_{algo}_*.json")):
            probe = json.loads(path.read_text())
            falls, early, heading = probe["falls"], probe["ended_early"], probe["heading_max_abs"]
            landing = probe["last_riser_x"] - probe["first_riser_x"] + 0.05  # base x from the first riser
            wall = [f for f in falls if abs(f["base_y"]) > WALL_Y]
            print(
                f"{path.stem}: {len(falls)} falls, {len(wall)} at a side wall (|y| > {WALL_Y} m), of them"
                f" {sum(f['base_x_from_first_riser'] > landing for f in wall)} on the landing;"
                f" {sum(f['tilt'] > TIPPED for f in falls)} tipped over (tilt > {TIPPED} rad);"
                f" {sum(max(f['forbidden_contact_force']) > 1.0 for f in falls)} with a base or thigh contact"
            )
            fell = [h for h, e in zip(heading, early, strict=True) if e]
            others = [h for h, e in zip(heading, early, strict=True) if not e]
            print(
                f"  largest |heading| [rad], median: ended early {_fmt(np.array(fell), np.median, '.2f')}"
                f" ({len(fell)}), the others {_fmt(np.array(others), np.median, '.2f')} ({len(others)})"
            )


if __name__ == "__main__":
    gates()
    probes()
