#!/usr/bin/env bash
# One work call (12-17d): the teacher further beside the two bipeds further, on one GPU. The 12-16b teacher (700
# GPU iterations, base-frame commands) had only begun to climb when its campaign stopped; the 12-17d CPU pilot
# continued it 800 iterations in its frame with the heading hold and riser counts 1, 2, 5 kept per world (the
# "var" teacher: 68.0 % at 5 cm after 400 of them, against 42.5 % continued as trained). It goes on here from
# that pilot's model_1498.pt (SEED_TEACHER overrides it), in the same frame and variant (CG_VARIANT overrides
# the variant flags), one run (CG_JOBS=1), up to TEACHER_ITERS (default 2500, beyond one call); its students,
# which train in the same frame and terrain, follow once it is final, in later calls. The bipeds as
# results/cpu_pilot_2026-12-17c_further/gpu_call_pk.sh (two runs). Slim the tree to
# results/campaign_2026-12-16b_h100/checkpoints/px0, results/cpu_pilot_2026-12-17c_further/checkpoints and
# results/cpu_pilot_2026-12-17d_teacher/checkpoints.
P=runs/gpu/prior-knowledge
if [ ! -d "$P/px0" ]; then
  mkdir -p "$P/px0" "$P/px0.75"
  cp results/campaign_2026-12-16b_h100/checkpoints/px0/model_1999.pt "$P/px0/"
  cp results/cpu_pilot_2026-12-17c_further/checkpoints/px0.75-per-world/model_5994.pt "$P/px0.75/"
  echo "laid out: $(find $P -name 'model_*.pt' | sort | tr '\n' ' ')"
fi
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=25 \
  PK_JOBS=2 CG_JOBS=1 SEED_TEACHER=${SEED_TEACHER:-results/cpu_pilot_2026-12-17d_teacher/checkpoints/teacher-var/model_1498.pt} \
  CG_EXTRA="--command-frame base ${CG_VARIANT---heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world}" \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world" \
  bash tools/gpu_campaign.sh both ${TEACHER_ITERS:-2500} ${STUDENT_ITERS:-1500} ${PK_ITERS:-7000}
tail -40 "$OUT/both.log"
ls -la "$OUT"
