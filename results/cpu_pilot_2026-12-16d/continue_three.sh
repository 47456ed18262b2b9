#!/usr/bin/env bash
# the three entropy-0.001 pilot students further, each resumed from its newest checkpoint up to iteration
# <max-iterations> - 1, all three at once on this 2-core machine; run as `bash continue_three.sh 2100`, then 2600
# (absolute paths of the machine it ran on: a record of the runs, not a tool)
set -euo pipefail
max=${1:?usage: continue_three.sh <max-iterations>}
cd /work/main && source .venv/bin/activate
C=/tmp/d5/runs/gpu/contact-guided
run() {  # name algo extra...
  local n=$1 a=$2; shift 2
  OMP_NUM_THREADS=1 python -m newton_stairs train --algo "$a" "$@" --run-dir "runs/cpu_pilot/$n" --num-envs 256 \
    --max-iterations "$max" --device cpu --save-interval 50 --algo-cfg.entropy-coef 0.001 > "runs/cpu_pilot/$n.$max.log" 2>&1
}
run ppo-ent0.001 ppo &
run uniform-ent0.001 ppo-bc --teacher-checkpoint $C/teacher/model_699.pt &
run gated-ent0.001 gated-ppo-bc --teacher-checkpoint $C/teacher/model_699.pt &
wait
