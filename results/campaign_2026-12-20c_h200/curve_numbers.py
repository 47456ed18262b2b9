"""The training-curve numbers this folder's README quotes, next to the 12-20 students' at the same iterations
(same settings, the 2000-iteration teacher instead of the 2750-iteration one), and each student's final std.

    python results/campaign_2026-12-20c_h200/curve_numbers.py [FOLDER [ITERATION ...]]

FOLDER (default this one) is another campaign folder's curves and checkpoints (its runs alone, at the given
iterations), e.g. results/campaign_2026-12-20d_h200 400 999 1250 1499.
"""

import gzip
import json
import sys
from pathlib import Path

import torch

HERE = Path(__file__).parent
ITERATIONS = (100, 250, 500, 750, 999)
KEYS = {
    "riser [m]": "/terrain/riser_height",
    "success": "/episode/success",
    "mean action std": "Policy/mean_std",
    "L_bc": "Loss/bc",
    "gate_up": "/gates/up",
    "gate_down": "/gates/down",
}
RUNS = ("ppo/seed0", "ppo-bc/seed0", "gated-ppo-bc/seed0")


def load(path: Path) -> dict:
    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt") as f:
        return json.load(f)


def main() -> None:
    # another folder (argv[1]) with its own iterations (argv[2:]): its runs alone, e.g. the 12-20d continuation
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE
    iterations = tuple(int(i) for i in sys.argv[2:]) or ITERATIONS
    if folder == HERE:
        campaigns = {
            "12-20c (teacher 2750)": load(HERE / "curves.json.gz"),
            "12-20 (teacher 2000)": load(HERE.parent / "campaign_2026-12-20_h200" / "curves.json.gz"),
        }
    else:
        curves = folder / "curves.json.gz"
        campaigns = {folder.name: load(curves if curves.is_file() else folder / "curves.json")}
    first = next(iter(campaigns.values()))
    runs = RUNS if folder == HERE else tuple(k for k in first if k != "throughput")
    print("| run | quantity | " + " | ".join(str(i) for i in iterations) + " |")
    print("|---|---|" + "---|" * len(iterations))
    for run in runs:
        for label, key in KEYS.items():
            for name, curves in campaigns.items():
                series = dict((int(x), y) for x, y in curves[run].get(key, []))
                if not series:
                    continue
                cells = " | ".join(f"{series[i]:.3f}" if i in series else "-" for i in iterations)
                print(f"| {run}, {name} | {label} | {cells} |")
    print(f"throughput ({'12-20c' if folder == HERE else folder.name}):", json.dumps(first["throughput"]))
    for run in runs:
        path = sorted((folder / "checkpoints" / run).glob("model_*.pt"), key=lambda p: int(p.stem[6:]))[-1]
        ckpt = torch.load(path, map_location="cpu", weights_only=False)
        std = ckpt["actor_state_dict"]["distribution.std_param"].tolist()
        legs = " ".join(f"{s:.2f}" for s in std[:6])
        print(f"{run} it. {path.stem[6:]} std: legs {legs}, wheels {std[6]:.2f} / {std[7]:.2f}")


if __name__ == "__main__":
    main()
