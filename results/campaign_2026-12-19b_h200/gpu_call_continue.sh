#!/usr/bin/env bash
# The next work call: ../campaign_2026-12-19/gpu_call_bipeds.sh (the call that trained these two bipeds from
# scratch), continuing each from its committed it. 1275 checkpoint here (slimmed: Adam's moments restart; the
# curricula and the scan offset come from the checkpoint). Later calls on the same warm machine resume from the
# machine's own newest checkpoints. Slim the tree keeping them:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-19b_h200/checkpoints && bash tools/gpu_bundle_recut.sh
#   cp results/campaign_2026-12-19b_h200/gpu_call_continue.sh gpu_call.sh
here=results/campaign_2026-12-19b_h200/checkpoints
SEED_BIPEDS=${SEED_BIPEDS-"px0=$here/px0/model_1275.pt px0.75=$here/px0.75/model_1275.pt"} \
  bash results/campaign_2026-12-19/gpu_call_bipeds.sh
