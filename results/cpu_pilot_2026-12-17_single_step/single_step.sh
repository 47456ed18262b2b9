#!/usr/bin/env bash
# one biped run on the single-step training terrain (terrain.num_steps 1: one riser per world, 0.05-0.30 m over the
# ten curriculum levels, the preset's long landing), resumed from the checkpoint in <run-dir> with 256 worlds on the
# CPU, base-frame commands, entropy 0.01 and the heading hold (as the 12-16h heading pilot, whose runs trained on
# five risers); run as `bash single_step.sh <run-dir> <px> <stiffness> <max-iterations> [seed]` (absolute paths of
# the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
run=${1:?run dir} px=${2:?P_x} stiffness=${3:?heading stiffness 1/s} iters=${4:?max iterations} seed=${5:-0}
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 python - "$run" "$px" "$stiffness" "$iters" "$seed" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg, biped_stairs
from newton_stairs.runner import TrainCfg, train
run, px, stiffness, iters, seed = Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
env = biped_stairs(height_scan_px=px)
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=stiffness)
terrain = dataclasses.replace(env.terrain, num_steps=1)
env = dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01))
train(cfg, env_cfg=env)
PY
