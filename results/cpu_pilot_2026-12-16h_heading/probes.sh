#!/usr/bin/env bash
# the two probes of one biped checkpoint, mean actions, 64 worlds, the evaluation's landing (long enough for the
# episode since landing_for_episode): a 5 cm single step 1.5 m ahead and the flat (the step moved 12 m ahead, out
# of reach in a 20 s episode); extra flags (e.g. --heading-stiffness 0.5) go to both; run from the repository root
# as `bash results/cpu_pilot_2026-12-16h_heading/probes.sh <checkpoint> <out-dir> [flags...]`
set -euo pipefail
ck=${1:?checkpoint} out=${2:?output folder}
shift 2
mkdir -p "$out"
OMP_NUM_THREADS=1 python tools/climb_probe.py --checkpoint "$ck" --riser-height 0.05 --num-steps 1 --worlds 64 \
  --json "$out/step5cm.json" "$@" > "$out/step5cm.txt" 2>&1
OMP_NUM_THREADS=1 python tools/climb_probe.py --checkpoint "$ck" --riser-height 0.05 --num-steps 1 --worlds 64 \
  --approach-length 12 --json "$out/flat.json" "$@" > "$out/flat.txt" 2>&1
