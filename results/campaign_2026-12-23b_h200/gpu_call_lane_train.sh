#!/usr/bin/env bash
# The next contact-guided work call (prepared 12-23b): the three students trained WITH lane keeping (the heading
# hold steering toward the stairs' centreline LANE_LOOKAHEAD = 2 m ahead, `--lane-lookahead`, new in 12-23b), seed
# SEEDS (2: the seed whose students 12-23b trained without it, after the reset fix, at the same settings), from
# scratch on the 2750-iteration teacher to STUDENT_ITERS (1000), three at once, into ROOT
# (runs/gpu/contact-guided-t2750-lane2) on the device. The teacher stage is skipped (the committed checkpoint) and
# not returned. About 1000 s of training, so two or three calls with the same command; each later call resumes on
# the machine's runs/, and every call returns the runs' newest checkpoints (if a machine is taken back, commit them
# slimmed and pass them as SEED_STUDENTS). The pipeline's eval then measures them with their lane keeping (the
# runs' config.json). LANE0=1 (on the call that finishes them) also evaluates the three newest checkpoints without
# it (--lane-lookahead 0), LANE0_EPISODES (1000) per height, into $OUT/eval_lane0; LANE0_ONLY=1 skips the training.
# Slim the tree first:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-20b_h200/checkpoints/teacher \
#     results/campaign_2026-12-23b_h200/gpu_call_lane_train.sh && bash tools/gpu_bundle_recut.sh
# Then (after the bundle chunks): NEWTON_STAIRS_COMMIT=<commit> GPU_CAMPAIGN_SECONDS=570 bash <this script>, and on
# the same machine the same with LANE0=1 until the students are final.
root=${ROOT:-runs/gpu/contact-guided-t2750-lane2}
if [ "${LANE0_ONLY:-0}" != 1 ]; then
  NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=50 \
    ROOT=$root CG_JOBS=3 SEEDS=${SEEDS:-2} SKIP_CHECKPOINTS=teacher/ \
    SEED_TEACHER=results/campaign_2026-12-20b_h200/checkpoints/teacher/model_2750.pt \
    CG_EXTRA="--command-frame base --heading-stiffness 0.5 --lane-lookahead ${LANE_LOOKAHEAD:-2} --train-num-steps 1 2 5 --train-num-steps-per-world --algo-cfg.wheel-init-noise-std 0.2" \
    bash tools/gpu_campaign.sh contact-guided 2750 "${STUDENT_ITERS:-1000}" "${EPISODES:-1000}"
  tail -30 "$OUT/contact-guided.log"
fi
if [ "${LANE0:-0}" = 1 ]; then
  args=()
  for algo in ppo ppo-bc gated-ppo-bc; do
    for seed in ${SEEDS:-2}; do
      ckpt=$(ls "$root/$algo/seed$seed"/model_*.pt 2>/dev/null | sort -V | tail -1)
      [ -n "$ckpt" ] && args+=(--checkpoint "$ckpt")
    done
  done
  echo "=== eval without lane keeping: ${args[*]} ($(date -u +%H:%M:%S))"
  timeout "${LANE0_SECONDS:-120}" python -m newton_stairs eval --device "${DEVICE:-cuda:0}" --lane-lookahead 0 \
    --episodes "${LANE0_EPISODES:-1000}" --riser-heights 0.05 0.1 0.15 "${args[@]}" --out "$OUT/eval_lane0" 2>&1 \
    | grep -v "linesearch iterations\|disable the print\|EPA horizon" | tail -25
  echo "=== eval exit ${PIPESTATUS[0]} ($(date -u +%H:%M:%S))"
fi
