#!/usr/bin/env bash
# The 12-19 work call: both bipeds (P_x 0 and 0.75) from scratch at 4096 worlds, trained alike, with the height
# scan's standing-height offset (ObsCfg.height_scan_offset, commit 6123cb0) and the curriculum's progress counted
# in the commanded direction (da6598f), in the 12-17i variant that climbed on CPU: entropy 0.01, no symmetry
# loss, base-frame commands, heading hold k = 0.5, riser counts 1, 2, 5 kept per world, curriculum risers
# 0.02-0.30 m. Bounded by GPU_CAMPAIGN_SECONDS; the same command on a later call resumes both up to PK_ITERS.
# Slim the tree first (no checkpoint needed):
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-17e_h100/checkpoints && bash tools/gpu_bundle_recut.sh
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=25 \
  PK_JOBS=2 \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world --train-riser-range 0.02 0.30" \
  bash tools/gpu_campaign.sh prior-knowledge ${PK_ITERS:-7000}
tail -40 "$OUT/prior-knowledge.log"
ls -la "$OUT"
