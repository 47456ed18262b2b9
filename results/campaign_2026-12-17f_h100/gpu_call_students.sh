#!/usr/bin/env bash
# The 12-17f work call: the three contact-guided students (PPO, uniform PPO-BC, gated PPO-BC, seed 0) from
# scratch at 4096 worlds, all at once, on the 12-17e teacher (results/campaign_2026-12-17e_h100/checkpoints/
# teacher/model_2000.pt, the teacher stage counts as finished at 2000), in the teacher's training variant, with
# the wheel actions' initial std at 0.2 (algo_cfg.wheel_init_noise_std; results/cpu_pilot_2026-12-17f_teacher_legs/).
# Bounded by GPU_CAMPAIGN_SECONDS; a later call with the same command resumes the students up to STUDENT_ITERS.
# Slim the tree to results/campaign_2026-12-17e_h100/checkpoints:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-17e_h100/checkpoints && bash tools/gpu_bundle_recut.sh
C=results/campaign_2026-12-17e_h100/checkpoints/teacher
R=runs/gpu/contact-guided
if [ ! -d "$R/teacher" ]; then
  mkdir -p "$R/teacher" && cp "$C/model_2000.pt" "$C/config.json" "$R/teacher/"
fi
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=50 \
  CG_JOBS=3 SKIP_CHECKPOINTS="teacher/" \
  CG_EXTRA="--command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world --algo-cfg.wheel-init-noise-std 0.2" \
  bash tools/gpu_campaign.sh contact-guided 2000 ${STUDENT_ITERS:-1500}
tail -30 "$OUT/contact-guided.log"
ls -la "$OUT"
