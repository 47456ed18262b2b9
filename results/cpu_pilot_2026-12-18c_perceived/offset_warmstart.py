"""A scan-biped checkpoint saved before the height-scan offset, made to resume with it: its checkpoint ``infos``
get ``height_scan_offset`` = the robot's standing base height (the default of ``ObsCfg.height_scan_offset``, read
from the USD as the env reads it), so ``train`` resumes it with the new readings (flat ground reads 0, every riser
registers), and the observation normalisers' scan rays (actor: the policy scan; critic: the policy scan and its
privileged scan) get mean 0 and std --std metres (env units: 5 x), since their old statistics are those of readings
stuck at the +1 m clip. Weights and every other statistic are kept; Adam's moments are dropped (as a slim
checkpoint's). A warm start, not a from-scratch run: the policy learned its weights on the old readings.

    python results/cpu_pilot_2026-12-18c_perceived/offset_warmstart.py <model.pt> <out dir>/model_<it>.pt --std 0.05

(config.json is copied beside the output).
"""

import argparse
import json
import shutil
from pathlib import Path

import torch
from pxr import Usd
from scan_dims import SCALE, scan_spans  # this folder's module (the script's folder is on sys.path)

from newton_stairs.assets import STANDING_HEIGHT_KEY
from newton_stairs.config import RobotCfg
from newton_stairs.runner import SCAN_OFFSET_KEY

parser = argparse.ArgumentParser()
parser.add_argument("checkpoint", type=Path)
parser.add_argument("out", type=Path)
parser.add_argument("--std", type=float, default=0.05, help="[m] the scan rays' normaliser std")
args = parser.parse_args()

cfg = json.loads((args.checkpoint.parent / "config.json").read_text())
obs, robot = cfg["env"]["obs"], cfg["env"]["robot"]
assert obs.get("height_scan_offset", 0.0) in (None, 0.0), "already has an offset"
usd = RobotCfg(kind=robot["kind"], usd_path=robot["usd_path"]).resolved_usd_path
stage = Usd.Stage.Open(str(usd))
offset = float(stage.GetDefaultPrim().GetCustomDataByKey(STANDING_HEIGHT_KEY))
ck = torch.load(args.checkpoint, map_location="cpu", weights_only=False)
assert SCAN_OFFSET_KEY not in ck.get("infos", {}), "saved with an offset already"
actor, critic = ck["actor_state_dict"], ck["critic_state_dict"]
spans = scan_spans(obs, actor["obs_normalizer._mean"].shape[1])
report = {}
for name, state in (("actor", actor), ("critic", critic)):
    for lo, hi in spans[name]:
        mean_before = state["obs_normalizer._mean"][0, lo:hi] / SCALE
        state["obs_normalizer._mean"][0, lo:hi] = 0.0
        state["obs_normalizer._std"][0, lo:hi] = args.std * SCALE
        state["obs_normalizer._var"][0, lo:hi] = (args.std * SCALE) ** 2
        report.setdefault(name, []).append(
            {"dims": [lo, hi], "mean_before_m": [float(mean_before.min()), float(mean_before.max())]}
        )
ck.setdefault("infos", {})[SCAN_OFFSET_KEY] = offset
ck.pop("optimizer_state_dict", None)
args.out.parent.mkdir(parents=True, exist_ok=True)
torch.save(ck, args.out)
shutil.copy(args.checkpoint.parent / "config.json", args.out.parent / "config.json")
print(
    json.dumps(
        {"checkpoint": str(args.checkpoint), "out": str(args.out), "offset_m": offset, "std_m": args.std} | report
    )
)
