#!/usr/bin/env bash
# The next contact-guided work call (prepared 12-20; its first call ran in 12-20b, ../campaign_2026-12-20b_h200/): the teacher continued from the committed
# 2000-iteration checkpoint (results/campaign_2026-12-17e_h100/checkpoints/teacher/model_2000.pt, 77.5 / 36.0 / 2.0 %
# at 5 / 10 / 15 cm) to TEACHER_ITERS (4000), alone on the GPU, then the three students from scratch on it, all at
# once, in the teacher's training variant, the wheel std started at 0.2 (as in the 12-20 students; WHEEL_CAP, unset
# by default, holds it at or below that: --algo-cfg.wheel-max-noise-std, which did not give the BC students' mean
# action a climb in ../cpu_pilot_2026-12-20_wheel_cap/). Bounded by GPU_CAMPAIGN_SECONDS; a later call with the same command
# resumes the stage it was in (the teacher, then the students up to STUDENT_ITERS) on the machine's runs/.
# ROOT keeps it apart from the 12-20 students' folder. SEED_TEACHER names another committed teacher checkpoint
# (e.g. one a teacher-only session returned, with TEACHER_ITERS at its iteration: the students then start at once).
# EVAL_TEACHER=1 (for the call that ends a session) also evaluates the newest teacher checkpoint on the GPU, 1000
# episodes per height, into $OUT/eval_teacher (keep GPU_CAMPAIGN_SECONDS about 90 s under the call's limit then).
# CG_JOBS (default 3) is the pipeline's --jobs: with 3, the PPO student, which needs no teacher, trains beside the
# teacher from the start (as in 12-20b, where the teacher ran at 156 k env-steps/s beside it); CG_JOBS=1 keeps the
# teacher alone until it is final (alone it is not timed yet; beside the PPO student it took 0.63 s per iteration).
# 12-20c ran the students on the 2750-iteration teacher with it (TEACHER_ITERS=2750 STUDENT_ITERS=1000
# SKIP_CHECKPOINTS=teacher/, ../campaign_2026-12-20c_h200/); SEED_STUDENTS (tools/gpu_campaign.sh) continues them.
# The next teacher session: SEED_TEACHER=results/campaign_2026-12-20b_h200/checkpoints/teacher/model_2750.pt
# TEACHER_ITERS=6000 CG_JOBS=1, EVAL_TEACHER=1 on its last call. Slim the tree to the checkpoint folder SEED_TEACHER
# names, and this script:
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-20b_h200/checkpoints/teacher \
#     results/campaign_2026-12-20_h200/gpu_call_teacher_students.sh && bash tools/gpu_bundle_recut.sh
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=50 \
  ROOT=runs/gpu/contact-guided-t${TEACHER_ITERS:-4000} CG_JOBS=${CG_JOBS:-3} \
  SEED_TEACHER=${SEED_TEACHER:-results/campaign_2026-12-17e_h100/checkpoints/teacher/model_2000.pt} \
  CG_EXTRA="--command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world --algo-cfg.wheel-init-noise-std 0.2${WHEEL_CAP:+ --algo-cfg.wheel-max-noise-std $WHEEL_CAP}" \
  bash tools/gpu_campaign.sh contact-guided ${TEACHER_ITERS:-4000} ${STUDENT_ITERS:-1500}
tail -30 "$OUT/contact-guided.log"
if [ "${EVAL_TEACHER:-0}" = 1 ]; then
  ckpt=$(ls runs/gpu/contact-guided-t${TEACHER_ITERS:-4000}/teacher/model_*.pt | sort -V | tail -1)
  echo "=== eval $ckpt ($(date -u +%H:%M:%S))"
  timeout 90 python -m newton_stairs eval --device "${DEVICE:-cuda:0}" --episodes "${EVAL_EPISODES:-1000}" --riser-heights 0.05 0.1 0.15 \
    --checkpoint "$ckpt" --out "$OUT/eval_teacher" 2>&1 | grep -v "^Module" | tail -15
  echo "=== eval exit ${PIPESTATUS[0]} ($(date -u +%H:%M:%S))"
fi
ls -la "$OUT"
