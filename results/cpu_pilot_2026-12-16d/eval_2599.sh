#!/usr/bin/env bash
# the three entropy-0.001 pilot students at iteration 2599, sampled and mean actions, the two evaluations at once
cd /work/main && source .venv/bin/activate
ev() {  # out-subdir extra...
  local o=$1; shift
  OMP_NUM_THREADS=1 python -m newton_stairs eval --device cpu --episodes 200 "$@" --out /tmp/diag/eval_it2599_three/$o \
    --checkpoint runs/cpu_pilot/ppo-ent0.001/model_2599.pt --policy-name ppo-ent0.001/it2599 \
    --checkpoint runs/cpu_pilot/uniform-ent0.001/model_2599.pt --policy-name ppo-bc-ent0.001/it2599 \
    --checkpoint runs/cpu_pilot/gated-ent0.001/model_2599.pt --policy-name gated-ppo-bc-ent0.001/it2599 \
    > /tmp/diag/eval_2599_$o.log 2>&1
}
ev sampled --sample-actions &
ev mean &
wait
echo done > /tmp/diag/eval_2599.done
