#!/usr/bin/env bash
# one heading-hold run of a 12-16b GPU biped: resumed from its model_1999.pt (slimmed: Adam restarts) with 256 worlds
# on the CPU, base-frame commands and entropy 0.01 (the 12-16e control `base, entropy 0.01`), plus the yaw-rate
# command that holds the stairs' heading (commands.heading_stiffness); run as
# `bash heading.sh <run-dir> <px> <stiffness> <max-iterations> [top-length [seed]]` (the run dir holds the checkpoint to
# resume; 0 = no heading hold, the control; top length default 2: the landing the runs trained on at cd34309,
# before landing_for_episode; seed default 0; absolute paths of the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
run=${1:?run dir} px=${2:?P_x} stiffness=${3:?heading stiffness 1/s} iters=${4:?max iterations} top=${5:-2.0} seed=${6:-0}
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 python - "$run" "$px" "$stiffness" "$iters" "$top" "$seed" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg, biped_stairs
from newton_stairs.runner import TrainCfg, train
run, px, stiffness, iters, top, seed = (Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]),
                                   float(sys.argv[5]), int(sys.argv[6]))
env = biped_stairs(height_scan_px=px)
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=stiffness)
terrain = dataclasses.replace(env.terrain, top_length=top)
env = dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01))
train(cfg, env_cfg=env)
PY
