#!/usr/bin/env bash
# The next sweep call (prepared 12-23c): gpu_call_sweep.sh (the call that trained the six P_x bipeds from scratch
# to it. 799), continuing each from its committed checkpoint in sweep/ (slimmed: Adam's moments restart; the
# curricula and the scan offset come from the checkpoint) to PK_ITERS (1300, about 900 s of training for the six at
# once at 12-23c's rate), all six at once again. Later calls on the same warm machine resume from the machine's own
# newest checkpoints. Then, on the CPU machine, the returned checkpoints go into a new sweep folder and `newton-stairs
# sweep perception` measures them (the command in ./README.md with --iterations PK_ITERS). Slim the tree keeping them:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-23c_h200/sweep \
#     results/campaign_2026-12-23c_h200/gpu_call_sweep.sh results/campaign_2026-12-23c_h200/gpu_call_sweep_continue.sh \
#     && bash tools/gpu_bundle_recut.sh
here=results/campaign_2026-12-23c_h200/sweep
seeds=()
for run in "$here"/px*/; do
  ckpt=$(ls "$run"model_*.pt | sort -V | tail -1)
  seeds+=("$(basename "$run")=$ckpt")
done
SEED_BIPEDS=${SEED_BIPEDS-"${seeds[*]}"} PK_ITERS=${PK_ITERS:-1300} bash results/campaign_2026-12-23c_h200/gpu_call_sweep.sh
