#!/usr/bin/env bash
# The next contact-guided work call (prepared 12-20d): seed 1's three students, which 12-20d trained from scratch to
# iteration 400 (committed slimmed: the resume restarts Adam, as seed 0's did at 999), continued to STUDENT_ITERS
# (1000, seed 0's 12-20c point) on the 2750-iteration teacher, into runs/gpu/contact-guided-t2750 on the device, as in
# 12-20c/d (three at once, the teacher's training variant, wheel std started at 0.2; the teacher stage is skipped and
# its checkpoint not returned). Then the pipeline's eval (1000 episodes per height) and gate trace.
# About 600 s of training: two calls with the same command (the second resumes on the machine's runs/).
# SPREAD=1 (for the second call) then evaluates, 500 episodes per height, every saved checkpoint of seed 1 from
# SPREAD_FROM (750) on, and seed 0's committed it. 999 (12-20c) beside them, into $OUT/eval_spread: 12-20d found one
# checkpoint's mean-action success moving by 20-55 points between it. 999 and 1499, so one checkpoint per seed does
# not measure a method; the iteration-999 rows of the two seeds give eval's per-method mean over seeds.
# SPREAD_LANE=2 (a third call, with SPREAD_ONLY=1 to skip the pipeline) evaluates the same checkpoints and seed 0's
# it. 1499 (12-20d) with the heading hold's lane keeping 2 m ahead (--lane-lookahead, added in 12-20e), into
# $OUT/eval_spread_lane2: 12-20d's probes found the falls on the landing were drifts into a side wall, which the
# heading hold alone does not steer back from.
# Slim the tree first:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-20b_h200/checkpoints/teacher \
#     results/campaign_2026-12-20c_h200/checkpoints results/campaign_2026-12-20d_h200/checkpoints \
#     results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh \
#     results/campaign_2026-12-20d_h200/gpu_call_seed1.sh && bash tools/gpu_bundle_recut.sh
# Then (after the bundle chunks): NEWTON_STAIRS_COMMIT=<commit> GPU_CAMPAIGN_SECONDS=580 bash results/campaign_2026-12-20d_h200/gpu_call_seed1.sh
# and, on the same machine, NEWTON_STAIRS_COMMIT=<commit> GPU_CAMPAIGN_SECONDS=240 SPREAD=1 bash <this script>.
here=results/campaign_2026-12-20d_h200/checkpoints
root=runs/gpu/contact-guided-t2750
students=""
for algo in ppo ppo-bc gated-ppo-bc; do students="$students $algo/seed1=$here/$algo/seed1/model_400.pt"; done
if [ "${SPREAD_ONLY:-0}" != 1 ]; then
  SEEDS=1 SEED_STUDENTS="${students# }" SKIP_CHECKPOINTS=teacher/ TEACHER_ITERS=2750 STUDENT_ITERS=${STUDENT_ITERS:-1000} \
    SEED_TEACHER=results/campaign_2026-12-20b_h200/checkpoints/teacher/model_2750.pt \
    bash results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh
fi
if [ "${SPREAD:-0}" = 1 ]; then
  args=() lane=() spread=eval_spread
  if [ -n "${SPREAD_LANE:-}" ]; then lane=(--lane-lookahead "$SPREAD_LANE") spread=eval_spread_lane$SPREAD_LANE; fi
  for algo in ppo ppo-bc gated-ppo-bc; do
    args+=(--checkpoint "results/campaign_2026-12-20c_h200/checkpoints/$algo/seed0/model_999.pt")
    [ -n "${SPREAD_LANE:-}" ] && args+=(--checkpoint "$here/$algo/seed0/model_1499.pt")
    for ckpt in $(ls "$root/$algo/seed1"/model_*.pt | sort -V); do
      it=${ckpt##*model_}
      [ "${it%.pt}" -ge "${SPREAD_FROM:-750}" ] && args+=(--checkpoint "$ckpt")
    done
  done
  echo "=== eval spread: ${#args[@]} arguments ($(date -u +%H:%M:%S))"
  timeout "${SPREAD_SECONDS:-300}" python -m newton_stairs eval --device "${DEVICE:-cuda:0}" "${lane[@]}" \
    --episodes "${SPREAD_EPISODES:-500}" --riser-heights 0.05 0.1 0.15 "${args[@]}" --out "$OUT/$spread" 2>&1 \
    | grep -v "linesearch iterations\|disable the print" | tail -40
  echo "=== eval spread exit ${PIPESTATUS[0]} ($(date -u +%H:%M:%S))"
  ls -la "$OUT"
fi
