#!/usr/bin/env bash
# A 12-17e CPU pilot student: the 12-16c GPU gated PPO-BC student (1100 iterations x 4096 worlds, world-frame
# commands, the task's preset otherwise) continued at 256 worlds with the 12-16b teacher (model_699.pt), with the
# f_z ramp of gate_down (eq. 5) at TAU_DOWN_LOW TAU_DOWN_HIGH [m g per wheel] (the preset's: 0.6 1.5):
#   bash results/cpu_pilot_2026-12-17e_gate/student.sh RUN_DIR TEACHER TAU_DOWN_LOW TAU_DOWN_HIGH [TOTAL_ITERATIONS]
# RUN_DIR starts with the student's checkpoint as model_1100.pt
# (results/campaign_2026-12-16c_h200/checkpoints/students/gated-ppo-bc_model_1100.pt); TEACHER is the 12-16b
# teacher's model_699.pt in a run folder with that run's config.json (runs_logs.tgz of 12-16c has it).
set -euo pipefail
OMP_NUM_THREADS=1 python - "$@" <<'PY'
import dataclasses, sys
from pathlib import Path
from newton_stairs.config import GateCfg, wheeled_stairs
from newton_stairs.runner import TrainCfg, train
run, teacher, low, high = Path(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
total = int(sys.argv[5]) if len(sys.argv) > 5 else 1600
env = dataclasses.replace(wheeled_stairs(), num_envs=256, seed=0, gates=GateCfg(tau_down=(low, high)))
cfg = TrainCfg(task="wheeled-stairs", algo="gated-ppo-bc", num_envs=256, max_iterations=total, seed=0,
               device="cpu", run_dir=run, save_interval=100, teacher_checkpoint=teacher)
train(cfg, env_cfg=env)
PY
