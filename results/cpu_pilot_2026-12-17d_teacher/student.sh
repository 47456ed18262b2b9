#!/usr/bin/env bash
# A 12-17d CPU pilot student: a 12-16c GPU student (1100 iterations x 4096 worlds, world-frame commands) continued
# at 256 worlds, in its own frame, with the heading hold and riser counts 1, 2, 5 kept per world (as the var
# teacher was), its BC students learning from TEACHER (a teacher checkpoint of a run folder):
#   bash results/cpu_pilot_2026-12-17d_teacher/student.sh ALGO RUN_DIR TEACHER [TOTAL_ITERATIONS]
# ALGO: ppo | ppo-bc | gated-ppo-bc; RUN_DIR starts with the student's checkpoint
# (results/campaign_2026-12-16c_h200/checkpoints/students/<algo>_model_1100.pt copied in as model_1100.pt).
set -euo pipefail
OMP_NUM_THREADS=1 python - "$@" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import wheeled_stairs
from newton_stairs.experiments import with_commands, with_training_stairs
from newton_stairs.runner import TrainCfg, train
algo, run, teacher = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
total = int(sys.argv[4]) if len(sys.argv) > 4 else 1500
env = dataclasses.replace(wheeled_stairs(), num_envs=256, seed=0)
env = with_training_stairs(with_commands(env, "world", 0.5), (1, 2, 5), per_world=True)
cfg = TrainCfg(task="wheeled-stairs", algo=algo, num_envs=256, max_iterations=total, seed=0, device="cpu",
               run_dir=run, save_interval=100, teacher_checkpoint=None if algo == "ppo" else teacher)
train(cfg, env_cfg=env)
PY
