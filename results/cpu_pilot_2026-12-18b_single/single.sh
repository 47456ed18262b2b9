#!/usr/bin/env bash
# One biped run resumed from the checkpoint in <run-dir> on single steps only (every world's staircase has one
# riser), 256 worlds on the CPU, otherwise the 12-17i variant (rung.sh of ../cpu_pilot_2026-12-17h_blind_rung/:
# base-frame commands, heading hold k = 0.5, entropy 0.01, no symmetry loss, curriculum risers 0.02-0.30 m, the
# landing lengthened for the episode). Run as
#   bash single.sh <run-dir> <max-iterations> <seed> <px> [fixed]
# "fixed": no terrain curriculum; every world keeps the level drawn uniformly from the ten at the start (risers
# 0.02, 0.051, ..., 0.30 m), so a tenth of the worlds trains on each riser, the tall ones included, whatever the
# policy climbs.
# (<px>: the height scan's forward extent P_x in m, 0 = blind; absolute paths of the machine it ran on: a record
# of the runs, not a tool. The CLI equivalent: newton-stairs train --task biped-stairs --train-num-steps 1
# --train-riser-range 0.02 0.30 ...)
set -euo pipefail
run=${1:?run dir} iters=${2:?max iterations} seed=${3:?seed} px=${4:?px} levels=${5:-curriculum}
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 python - "$run" "$iters" "$seed" "$px" "$levels" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg, biped_stairs, with_long_landing
from newton_stairs.runner import TrainCfg, train
run, iters, seed = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
env = biped_stairs(height_scan_px=float(sys.argv[4]))
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=0.5)
terrain = dataclasses.replace(env.terrain, riser_range=(0.02, 0.30), num_steps=1, num_steps_choices=())
fixed = {"curriculum": False, "init_level_max": terrain.num_levels - 1} if sys.argv[5] == "fixed" else {}
terrain = dataclasses.replace(terrain, **fixed)
env = with_long_landing(dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain))
levels = f"levels 0-{terrain.init_level_max} fixed, " if fixed else ""
print(f"terrain: risers {terrain.riser_range} m, counts {terrain.step_counts}, {levels}top landing "
      f"{env.terrain.top_length} m", flush=True)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01))
train(cfg, env_cfg=env)
PY
