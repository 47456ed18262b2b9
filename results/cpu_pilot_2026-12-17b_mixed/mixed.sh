#!/usr/bin/env bash
# one biped run resumed from the checkpoint in <run-dir> with 256 worlds on the CPU, base-frame commands, entropy
# 0.01 and the heading hold k = 0.5 (the single-step pilot's recipe), on training staircases whose riser count
# each reset draws from COUNTS (`1 2 5`: mixed, terrain.num_steps_choices; `1`: single steps, terrain.num_steps),
# risers 0.05-0.30 m over the ten curriculum levels, the landing lengthened for the episode (with_long_landing);
# run as `[SYMMETRY=1] [PER_WORLD=1] bash mixed.sh <run-dir> <px> <max-iterations> <seed> COUNTS...` (SYMMETRY=1:
# the seed's mirror loss, rsl-rl's symmetry extension, coefficient 0.5; PER_WORLD=1: each world keeps one of the
# counts, terrain.num_steps_per_world, used by ../cpu_pilot_2026-12-17c_further; <max-iterations> is the run's
# total; absolute paths of the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
run=${1:?run dir} px=${2:?P_x} iters=${3:?max iterations} seed=${4:?seed}
shift 4
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 SYMMETRY=${SYMMETRY:-0} PER_WORLD=${PER_WORLD:-0} python - "$run" "$px" "$iters" "$seed" "$@" <<'PY'
import dataclasses, os, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg, biped_stairs, with_long_landing
from newton_stairs.runner import TrainCfg, train
run, px, iters, seed = Path(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
counts = tuple(int(c) for c in sys.argv[5:])
env = biped_stairs(height_scan_px=px)
commands = dataclasses.replace(env.commands, frame="base", heading_stiffness=0.5)
steps = {"num_steps": counts[0]} if len(counts) == 1 else {"num_steps_choices": counts}
if os.environ["PER_WORLD"] == "1":
    steps["num_steps_per_world"] = True
terrain = dataclasses.replace(env.terrain, **steps)
env = with_long_landing(dataclasses.replace(env, num_envs=256, seed=seed, commands=commands, terrain=terrain))
print(f"terrain: riser counts {terrain.step_counts} (per world: {terrain.num_steps_per_world}), top landing "
      f"{env.terrain.top_length} m; symmetry {os.environ['SYMMETRY']}", flush=True)
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=seed, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=0.01, symmetry=os.environ["SYMMETRY"] == "1"))
train(cfg, env_cfg=env)
PY
