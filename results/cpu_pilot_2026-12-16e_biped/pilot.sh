#!/usr/bin/env bash
# the pilot of the GPU plan's next biped step (world-frame commands, entropy coefficient 0.01) on this 2-core CPU:
# the 12-16b GPU checkpoints (model_1999.pt, slimmed: Adam restarts) copied to $R/px0/ and $R/px0.75/, then the
# pipeline resumed to iteration 2200 and, on a second call, 2700 (training of both bipeds at once, then each one's
# single-step grid, COT and trace); run as `bash pilot.sh 2200`, then `bash pilot.sh 2700`, from the repository root
# (the commits of the runs: 94add54 for 2200, 389cfbf for 2700; neither had --command-frame, the preset's world frame)
set -euo pipefail
R=${R:-/tmp/d5/runs/cpu_pilot_pk}
OMP_NUM_THREADS=1 python -m newton_stairs reproduce prior-knowledge --root "$R" --num-envs 256 --device cpu \
  --iterations "${1:?usage: pilot.sh <iterations>}" --episodes 100 --jobs 2 --save-interval 50 \
  --algo-cfg.entropy-coef 0.01 > "$R/reproduce_$1.log" 2>&1
