"""The actor's observation-normaliser statistics of the height scan, per forward distance of the rays: the mean
reading (base z - terrain z) and std in metres, and how many stds a riser of each height moves a ray's input at
most (the whole riser height; a reading at the +1 m clip moves by less: the riser height minus the base's
height over 1 m).

    python results/cpu_pilot_2026-12-18c_perceived/scan_stats.py <model.pt> [--heights 0.1 0.15 0.2] [--out F]

rsl-rl normalises with (x - mean) / (std + 0.01) in the env's units (5 per metre).
"""

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from newton_stairs.kernels.height_scan import make_scan_pattern

SCALE, EPS = 5.0, 0.01  # the scan's observation scale; EmpiricalNormalization's eps
parser = argparse.ArgumentParser()
parser.add_argument("checkpoint", type=Path)
parser.add_argument("--heights", type=float, nargs="+", default=[0.10, 0.15, 0.20])
parser.add_argument("--out", type=Path)
args = parser.parse_args()

obs = json.loads((args.checkpoint.parent / "config.json").read_text())["env"]["obs"]
pattern = make_scan_pattern(obs["height_scan_px"], obs["height_scan_py"])
actor = torch.load(args.checkpoint, map_location="cpu", weights_only=False)["actor_state_dict"]
mean = actor["obs_normalizer._mean"][0, -len(pattern) :].numpy()
std = actor["obs_normalizer._std"][0, -len(pattern) :].numpy()
rows = []
for x in np.unique(pattern[:, 0]):
    ray = pattern[:, 0] == x
    s = float(std[ray].mean())
    rows.append(
        {
            "x": round(float(x), 3),
            "mean_m": float(mean[ray].mean()) / SCALE,
            "std_cm": 100 * s / SCALE,
            "sigmas_at_most": {f"{h:g}": SCALE * h / (s + EPS) for h in args.heights},
        }
    )
    print(
        f"x {x:4.2f} m: mean {rows[-1]['mean_m']:.3f} m, std {rows[-1]['std_cm']:.1f} cm, "
        + ", ".join(
            f"{h * 100:g} cm riser <= {v:.1f} sigma"
            for h, v in zip(args.heights, rows[-1]["sigmas_at_most"].values(), strict=True)
        )
    )
result = {"checkpoint": str(args.checkpoint), "samples": int(actor["obs_normalizer.count"]), "rays": rows}
print(f"normaliser samples: {result['samples']}")
if args.out:
    args.out.write_text(json.dumps(result, indent=1))
