#!/usr/bin/env bash
# one control run of the P_x = 0.75 m biped: resumed from the 12-16b GPU checkpoint (model_1999.pt, slimmed: Adam
# restarts) with 256 worlds on the CPU, like the pilot's `reproduce prior-knowledge` but with the command frame and
# entropy coefficient given here; run as `bash control.sh <run-dir> <base|world> <entropy-coef> <max-iterations>`
# (commit 389cfbf; the run dir holds model_1999.pt; absolute paths of the machine it ran on: a record of the runs,
# not a tool)
set -euo pipefail
run=${1:?run dir} frame=${2:?base or world} coef=${3:?entropy coefficient} iters=${4:?max iterations}
cd /work/main && source .venv/bin/activate
OMP_NUM_THREADS=1 python - "$run" "$frame" "$coef" "$iters" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import AlgoCfg
from newton_stairs.runner import TrainCfg, train
from newton_stairs.config import biped_stairs
run, frame, coef, iters = Path(sys.argv[1]), sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
env = biped_stairs(height_scan_px=0.75)
env = dataclasses.replace(env, num_envs=256, seed=0, commands=dataclasses.replace(env.commands, frame=frame))
cfg = TrainCfg(task="biped-stairs", algo="ppo", num_envs=256, max_iterations=iters, seed=0, device="cpu",
               run_dir=run, save_interval=50, algo_cfg=AlgoCfg(entropy_coef=coef))
train(cfg, env_cfg=env)
PY
