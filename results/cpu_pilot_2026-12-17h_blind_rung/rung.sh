#!/usr/bin/env bash
# one blind-biped run (P_x 0) resumed from the checkpoint in <run-dir> with 256 worlds on the CPU, in the 12-17e
# GPU run's settings (base-frame commands, heading hold k = 0.5, entropy 0.01, no symmetry loss, riser counts
# 1, 2, 5 kept per world, the landing lengthened for the episode), except the terrain curriculum's first rung:
# risers <lo>-0.30 m over the ten levels (the GPU run: 0.05-0.30). Run as
#   bash rung.sh <run-dir> <lo> <max-iterations> <seed> [<px>]
# (<px>: the height scan's forward extent P_x in m, 0 = blind, the default; 0.75 = the scan biped, 12-17i)
# (<max-iterations> is the run's total; absolute paths of the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
run=${1:?run dir} lo=${2:?lowest riser} iters=${3:?max iterations} seed=${4:?seed} px=${5:-0.0}
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 python - "$run" "$lo" "$iters" "$seed" "$px" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg, biped_stairs, with_long_landing
from newton_stairs.runner import TrainCfg, train
run, lo, iters, seed = Path(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
env = biped_stairs(height_scan_px=float(sys.argv[5]))
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=0.5)
terrain = dataclasses.replace(env.terrain, riser_range=(lo, 0.30), num_steps_choices=(1, 2, 5), num_steps_per_world=True)
env = with_long_landing(dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain))
print(f"terrain: risers {terrain.riser_range} m, counts {terrain.step_counts} per world, top landing "
      f"{env.terrain.top_length} m", flush=True)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01))
train(cfg, env_cfg=env)
PY
