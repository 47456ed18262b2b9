#!/usr/bin/env bash
# The next contact-guided work call (prepared 12-23): seed 2's three students from scratch on the 2750-iteration
# teacher to STUDENT_ITERS (1000, the budget of seeds 0 and 1), as 12-20d trained seed 1 (three at once, the
# teacher's training variant, wheel std started at 0.2; the teacher stage is skipped and its checkpoint not
# returned), into runs/gpu/contact-guided-t2750 on the device. Then the pipeline's eval (1000 episodes per height)
# and gate trace. About 1000 s of training: two or three calls with the same command (each later call resumes on
# the machine's runs/; every call returns the runs' newest checkpoints, so a machine taken back mid-way loses only
# that call: commit the returned checkpoints slimmed and pass them as SEED_STUDENTS, as gpu_call_seed1.sh did).
# LANE=1 (on the call that finishes them) then evaluates the three newest checkpoints with lane keeping 2 m ahead
# (--lane-lookahead 2), LANE_EPISODES (1000) per height, into $OUT/eval_lane2; LANE_ONLY=1 skips the training.
# Slim the tree first:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-20b_h200/checkpoints/teacher \
#     results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh \
#     results/campaign_2026-12-23_h200/gpu_call_seed2.sh && bash tools/gpu_bundle_recut.sh
# Then (after the bundle chunks): NEWTON_STAIRS_COMMIT=<commit> GPU_CAMPAIGN_SECONDS=570 bash <this script>, and on
# the same machine the same with LANE=1 until the students are final (the pipeline then evaluates and returns).
root=runs/gpu/contact-guided-t2750
if [ "${LANE_ONLY:-0}" != 1 ]; then
  SEEDS=2 SKIP_CHECKPOINTS=teacher/ TEACHER_ITERS=2750 STUDENT_ITERS=${STUDENT_ITERS:-1000} \
    SEED_TEACHER=results/campaign_2026-12-20b_h200/checkpoints/teacher/model_2750.pt \
    bash results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh
fi
if [ "${LANE:-0}" = 1 ]; then
  args=()
  for algo in ppo ppo-bc gated-ppo-bc; do
    ckpt=$(ls "$root/$algo/seed2"/model_*.pt 2>/dev/null | sort -V | tail -1)
    [ -n "$ckpt" ] && args+=(--checkpoint "$ckpt")
  done
  echo "=== eval with lane keeping: ${args[*]} ($(date -u +%H:%M:%S))"
  timeout "${LANE_SECONDS:-120}" python -m newton_stairs eval --device "${DEVICE:-cuda:0}" --lane-lookahead 2 \
    --episodes "${LANE_EPISODES:-1000}" --riser-heights 0.05 0.1 0.15 "${args[@]}" --out "$OUT/eval_lane2" 2>&1 \
    | grep -v "linesearch iterations\|disable the print" | tail -25
  echo "=== eval exit ${PIPESTATUS[0]} ($(date -u +%H:%M:%S))"
fi
