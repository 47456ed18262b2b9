#!/usr/bin/env bash
# the PPO and uniform students through the gated pilot's schedule (1100 -> 1199, then a new process -> 1599), entropy 0.001
cd /work/main && source .venv/bin/activate
C=/tmp/d5/runs/gpu/contact-guided
run() {  # name algo extra...
  local n=$1 a=$2; shift 2
  for m in 1200 1600; do
    OMP_NUM_THREADS=1 python -m newton_stairs train --algo $a "$@" --run-dir runs/cpu_pilot/$n --num-envs 256 \
      --max-iterations $m --device cpu --save-interval 50 --algo-cfg.entropy-coef 0.001 > runs/cpu_pilot/$n.$m.log 2>&1
  done
}
run ppo-ent0.001 ppo &
run uniform-ent0.001 ppo-bc --teacher-checkpoint $C/teacher/model_699.pt &
wait
echo done > runs/cpu_pilot/pilot2.done
