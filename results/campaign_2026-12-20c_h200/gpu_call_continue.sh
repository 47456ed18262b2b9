#!/usr/bin/env bash
# The next contact-guided work call (prepared 12-20c): the students of this folder on the 2750-iteration teacher,
# into runs/gpu/contact-guided-t2750 on the device, as in 12-20c (three at once, CG_JOBS=3, the teacher's training
# variant, wheel std started at 0.2; the teacher's checkpoint is final, so its stage is skipped and not returned).
#   SEEDS=0 (default): seed 0's three students continued from the committed it. 999 (slimmed: Adam restarts) to
#     STUDENT_ITERS (1500, as the 12-20 students), then the pipeline's eval (1000 episodes per height) and gate
#     trace. About 500 s of training: two calls.
#   SEEDS=1: a second seed from scratch to STUDENT_ITERS (pass 1000 for the 12-20c comparison), about 1000 s.
# Later calls with the same command resume on the machine's runs/. Slim the tree first:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-20b_h200/checkpoints/teacher \
#     results/campaign_2026-12-20c_h200/checkpoints results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh \
#     results/campaign_2026-12-20c_h200/gpu_call_continue.sh && bash tools/gpu_bundle_recut.sh
# CPU smoke run (12-20c): OUT=/tmp/smoke3 DEVICE=cpu NUM_ENVS=4 STUDENT_ITERS=1001 GPU_CAMPAIGN_SECONDS=240
# NEWTON_STAIRS_COMMIT=smoke bash results/campaign_2026-12-20c_h200/gpu_call_continue.sh seeded the three, resumed
# each 999 -> 1000 (Adam restarted), returned no teacher checkpoint, and was cut off in the 1000-episode eval.
# Then (after the bundle chunks): NEWTON_STAIRS_COMMIT=<commit> GPU_CAMPAIGN_SECONDS=585 bash results/campaign_2026-12-20c_h200/gpu_call_continue.sh
here=results/campaign_2026-12-20c_h200/checkpoints
seeds=${SEEDS:-0}
students=""
if [ "$seeds" = 0 ]; then
  for algo in ppo ppo-bc gated-ppo-bc; do students="$students $algo/seed0=$here/$algo/seed0/model_999.pt"; done
fi
SEEDS=$seeds SEED_STUDENTS="${students# }" SKIP_CHECKPOINTS=teacher/ TEACHER_ITERS=2750 STUDENT_ITERS=${STUDENT_ITERS:-1500} \
  SEED_TEACHER=results/campaign_2026-12-20b_h200/checkpoints/teacher/model_2750.pt \
  bash results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh
