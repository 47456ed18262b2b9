#!/usr/bin/env bash
# One biped run resumed from the checkpoint in <run-dir>, with 256 worlds on the CPU, in the 12-17i variant
# (rung.sh of ../cpu_pilot_2026-12-17h_blind_rung/ with risers 0.02-0.30 m: base-frame commands, heading hold
# k = 0.5, entropy 0.01, no symmetry loss, riser counts 1, 2, 5 kept per world, the landing lengthened for the
# episode), importing newton_stairs from <code-dir>: this repository at the commit under test (the curriculum's
# progress counted in the commanded direction) or a worktree of the commit before it (the control). Run as
#   bash ab.sh <code-dir> <run-dir> <max-iterations> <seed> <px>
# (absolute paths of the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
code=${1:?code dir} run=${2:?run dir} iters=${3:?max iterations} seed=${4:?seed} px=${5:?px}
source /work/main/.venv/bin/activate && cd /tmp
PYTHONPATH=$code OMP_NUM_THREADS=1 python - "$run" "$iters" "$seed" "$px" <<'PY'
import dataclasses, sys
from pathlib import Path
import newton_stairs
from newton_stairs.config import AlgoCfg, biped_stairs, with_long_landing
from newton_stairs.runner import TrainCfg, train
run, iters, seed = Path(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
print(f"code: {newton_stairs.__file__}", flush=True)
env = biped_stairs(height_scan_px=float(sys.argv[4]))
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=0.5)
terrain = dataclasses.replace(env.terrain, riser_range=(0.02, 0.30), num_steps_choices=(1, 2, 5), num_steps_per_world=True)
env = with_long_landing(dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain))
print(f"terrain: risers {terrain.riser_range} m, counts {terrain.step_counts} per world, top landing "
      f"{env.terrain.top_length} m", flush=True)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01))
train(cfg, env_cfg=env)
PY
