#!/usr/bin/env bash
# A work call prepared 12-17h: the two bipeds further at 4096 worlds from results/campaign_2026-12-17e_h100/
# checkpoints (slim: Adam's moments restart; the curricula come back from each checkpoint), in the 12-17e call's
# variant plus this pilot's first rung: curriculum risers 0.02-0.30 m (--train-riser-range 0.02 0.30), for both,
# so the blind and the scan biped keep one curriculum. Up to PK_ITERS (default 7000, beyond one call).
# Slim the tree to results/campaign_2026-12-17e_h100/checkpoints:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-17e_h100/checkpoints && bash tools/gpu_bundle_recut.sh
C=results/campaign_2026-12-17e_h100/checkpoints
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=25 \
  SEED_BIPEDS="px0=$C/px0/model_2525.pt px0.75=$C/px0.75/model_6525.pt" PK_JOBS=2 \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world --train-riser-range 0.02 0.30" \
  bash tools/gpu_campaign.sh prior-knowledge ${PK_ITERS:-7000}
tail -40 "$OUT/prior-knowledge.log"
ls -la "$OUT"
