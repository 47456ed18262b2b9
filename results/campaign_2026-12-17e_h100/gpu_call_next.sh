#!/usr/bin/env bash
# The next work call (prepared 12-17e): the teacher and the two bipeds further, from this folder's committed
# checkpoints (slim: Adam's moments restart; the curricula come back from each checkpoint), with the flags of the
# 12-17e call (results/cpu_pilot_2026-12-17d_teacher/gpu_call_both.sh). The 12-17e call's second work call ran
# the same from the full checkpoints the first returned, and its machine was taken back before it finished.
# The teacher goes on up to TEACHER_ITERS (default 3000, beyond one call); the students follow in later calls.
# Slim the tree to results/campaign_2026-12-17e_h100/checkpoints:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-17e_h100/checkpoints && bash tools/gpu_bundle_recut.sh
C=results/campaign_2026-12-17e_h100/checkpoints
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=25 \
  SEED_BIPEDS="px0=$C/px0/model_2525.pt px0.75=$C/px0.75/model_6525.pt" \
  PK_JOBS=2 CG_JOBS=1 SEED_TEACHER=${SEED_TEACHER:-$C/teacher/model_2000.pt} \
  CG_EXTRA="--command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world" \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world" \
  bash tools/gpu_campaign.sh both ${TEACHER_ITERS:-3000} ${STUDENT_ITERS:-1500} ${PK_ITERS:-7000}
tail -40 "$OUT/both.log"
ls -la "$OUT"
