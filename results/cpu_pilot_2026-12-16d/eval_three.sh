#!/usr/bin/env bash
# the three entropy-0.001 pilot students at one iteration, sampled and mean actions, the two evaluations at once;
# run as `bash eval_three.sh 2099`, then 2599 (absolute paths of the machine it ran on: a record, not a tool)
set -euo pipefail
it=${1:?usage: eval_three.sh <iteration>}
cd /work/main && source .venv/bin/activate
ev() {  # out-subdir extra...
  local o=$1; shift
  OMP_NUM_THREADS=1 python -m newton_stairs eval --device cpu --episodes 200 "$@" --out "/tmp/diag/eval_it${it}_three/$o" \
    --checkpoint "runs/cpu_pilot/ppo-ent0.001/model_$it.pt" --policy-name "ppo-ent0.001/it$it" \
    --checkpoint "runs/cpu_pilot/uniform-ent0.001/model_$it.pt" --policy-name "ppo-bc-ent0.001/it$it" \
    --checkpoint "runs/cpu_pilot/gated-ent0.001/model_$it.pt" --policy-name "gated-ppo-bc-ent0.001/it$it" \
    > "/tmp/diag/eval_${it}_$o.log" 2>&1
}
ev sampled --sample-actions &
ev mean &
wait
