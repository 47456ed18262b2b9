#!/usr/bin/env bash
# The 12-17d CPU pilot: the 12-16b GPU teacher (wheels held, 700 iterations x 4096 worlds, base-frame commands)
# continued 400 iterations at 256 worlds in its own frame, as trained (ctrl) and with the heading hold and
# riser counts 1, 2, 5 kept per world (var), then evaluated on the five-riser staircase:
#   bash results/cpu_pilot_2026-12-17d_teacher/teacher.sh ctrl|var [TOTAL_ITERATIONS] [ROOT]
# The pipeline's teacher stage alone: --minutes 1 defers the students once the teacher is final (exit 3).
set -euo pipefail
v=${1:?ctrl or var}; total=${2:-1099}; root=${3:-runs/cpu_pilot_teacher}/$v
case "$v" in
  ctrl) extra=() ;;
  var) extra=(--heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world) ;;
  *) echo "ctrl or var, got $v" >&2; exit 2 ;;
esac
if ! ls "$root"/teacher/model_*.pt > /dev/null 2>&1; then
  mkdir -p "$root/teacher"
  cp results/campaign_2026-12-16b_h100/checkpoints/teacher_model_699.pt "$root/teacher/model_699.pt"
fi
OMP_NUM_THREADS=1 python -m newton_stairs reproduce contact-guided --root "$root" --seeds 0 \
  --teacher-iterations "$total" --iterations 1 --num-envs 256 --device cpu --minutes 1 --save-interval 100 \
  --command-frame base "${extra[@]}" || [ $? = 3 ]
