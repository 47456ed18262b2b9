"""The training-curve numbers this folder's README quotes, next to the 12-20 students' at the same iterations
(same settings, the 2000-iteration teacher instead of the 2750-iteration one), and each student's final std.

    python results/campaign_2026-12-20c_h200/curve_numbers.py
"""

import gzip
import json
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
    campaigns = {
        "12-20c (teacher 2750)": load(HERE / "curves.json.gz"),
        "12-20 (teacher 2000)": load(HERE.parent / "campaign_2026-12-20_h200" / "curves.json.gz"),
    }
    print("| run | quantity | " + " | ".join(str(i) for i in ITERATIONS) + " |")
    print("|---|---|" + "---|" * len(ITERATIONS))
    for run in RUNS:
        for label, key in KEYS.items():
            for name, curves in campaigns.items():
                series = dict((int(x), y) for x, y in curves[run].get(key, []))
                if not series:
                    continue
                cells = " | ".join(f"{series[i]:.3f}" if i in series else "-" for i in ITERATIONS)
                print(f"| {run}, {name} | {label} | {cells} |")
    print("throughput (12-20c):", json.dumps(campaigns["12-20c (teacher 2750)"]["throughput"]))
    for run in RUNS:
        algo = run.split("/")[0]
        path = HERE / "checkpoints" / algo / "seed0" / "model_999.pt"
        ckpt = torch.load(path, map_location="cpu", weights_only=False)
        std = ckpt["actor_state_dict"]["distribution.std_param"].tolist()
        print(f"{run} it. 999 std: legs {' '.join(f'{s:.2f}' for s in std[:6])}, wheels {std[6]:.2f} / {std[7]:.2f}")


if __name__ == "__main__":
    main()
