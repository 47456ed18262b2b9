#!/usr/bin/env bash
# The 12-18 CPU stand-in for the perception sweep: one trained scan biped (12-17i, P_x 0.75 m, it. 7324, the
# shipped policies/biped-px0.75) warm-starts every P_x of the seed's sweep. tools/rescan_checkpoint.py cuts or
# extends its height scan (rays both scans have keep their weights; new rays start at zero weight; P_x 0 drops
# the scan), then each P_x, 0.75 included, trains 400 iterations more on the 2 cm first rung (rung.sh of
# ../cpu_pilot_2026-12-17h_blind_rung/: 256 worlds, the 12-17i variant, one thread each), all six at once on the
# 2-core CPU (the run of record started P_x 0.75 and 0 first, the other four 10 minutes later). Then
# `newton-stairs sweep perception` over the six run folders (their training finished: it skips it) measures the
# max single step (bisection to 1 cm, >= 50 % of 100 episodes), the cost of transport on five-riser stairs of
# 0.10 / 0.16 / 0.20 m (100 episodes each) and the joint trace, and writes the report. Run as
#   bash results/cpu_pilot_2026-12-18_px_warm/run.sh [ROOT]     (ROOT default /tmp/sweep; absolute paths of the
# machine it ran on: a record of the run)
set -euo pipefail
root=${1:-/tmp/sweep}
cd /work/main && source .venv/bin/activate
src=results/cpu_pilot_2026-12-17i_rung_both/checkpoints/px0.75/model_7324.pt
pxs=(0.75 0 0.5 1.25 0.25 1)
for px in "${pxs[@]}"; do
  mkdir -p "$root/px$px"
  if [ "$px" = 0.75 ]; then cp "$src" "$root/px$px/"
  else python tools/rescan_checkpoint.py "$src" --px "$px" --out "$root/px$px/model_7324.pt"; fi
done
for px in "${pxs[@]}"; do
  bash results/cpu_pilot_2026-12-17h_blind_rung/rung.sh "$root/px$px" 0.02 7725 0 "$px" > "$root/train_px$px.log" 2>&1 &
done
sweep() {  # the measurements of some P_x, one process (every result is cached in $root/report)
  OMP_NUM_THREADS=1 python -m newton_stairs sweep perception --root "$root" --px "$@" \
    --iterations 7725 --episodes 100 --num-envs 256 --device cpu --search bisect \
    --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world \
    --train-riser-range 0.02 0.30 --algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry
}
queue() {  # each P_x measured once its run wrote its final checkpoint (a sweep would otherwise train it itself)
  for px in "$@"; do
    while [ ! -f "$root/px$px/model_7724.pt" ]; do sleep 20; done
    sleep 20 && sweep "$px"
  done
}
queue 0 0.25 0.5 > "$root/sweep_a.log" 2>&1 &
queue 0.75 1 1.25 > "$root/sweep_b.log" 2>&1 &
wait
sweep 0 0.25 0.5 0.75 1.0 1.25 > "$root/sweep.log" 2>&1  # every stage cached: the report of all six
