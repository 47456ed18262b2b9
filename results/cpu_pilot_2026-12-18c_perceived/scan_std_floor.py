"""A scan-biped checkpoint whose observation normalisers read the height scan with a floor on its spread: every
ray's running std (actor: the policy scan; critic: the policy scan and its privileged scan) raised to at least
--floor metres (in the env's scaled units: 5 x floor), its var to the square, the means and everything else kept.
rsl-rl's EmpiricalNormalization accumulates over the whole run (a count-weighted mean), so after 284 M samples of
mostly flat ground and low risers it had per-ray stds of 0.8-1.7 cm, and a 20 cm riser reached the MLP at 12-26
sigma. The normaliser goes on updating from there in training, at 6144 / 284 M per iteration (frozen in effect).

    python results/cpu_pilot_2026-12-18c_perceived/scan_std_floor.py <model.pt> <out.pt> --floor 0.05
"""

import argparse
import json
from pathlib import Path

import torch
from scan_dims import SCALE, scan_spans  # this folder's module (the script's folder is on sys.path)

parser = argparse.ArgumentParser()
parser.add_argument("checkpoint", type=Path)
parser.add_argument("out", type=Path)
parser.add_argument("--floor", type=float, default=0.05, help="[m] minimum std of a ray")
args = parser.parse_args()

cfg = json.loads((args.checkpoint.parent / "config.json").read_text())
obs = cfg["env"]["obs"]
ck = torch.load(args.checkpoint, map_location="cpu", weights_only=False)
actor, critic = ck["actor_state_dict"], ck["critic_state_dict"]
spans = scan_spans(obs, actor["obs_normalizer._mean"].shape[1])
floor = args.floor * SCALE
report = {}
for name, state in (("actor", actor), ("critic", critic)):
    std, var = state["obs_normalizer._std"], state["obs_normalizer._var"]
    for lo, hi in spans[name]:
        before = std[0, lo:hi].clone()
        std[0, lo:hi] = torch.clamp(before, min=floor)
        var[0, lo:hi] = std[0, lo:hi] ** 2
        report.setdefault(name, []).append(
            {"dims": [lo, hi], "std_before_m": [float(before.min()) / SCALE, float(before.max()) / SCALE]}
        )
ck.pop("optimizer_state_dict", None)
args.out.parent.mkdir(parents=True, exist_ok=True)
torch.save(ck, args.out)
print(json.dumps({"checkpoint": str(args.checkpoint), "out": str(args.out), "floor_m": args.floor, **report}))
