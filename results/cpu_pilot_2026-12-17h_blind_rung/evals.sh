#!/usr/bin/env bash
# the evaluations of this pilot: each run's checkpoints on single steps of 2, 5, 10, 15 cm and on the five-riser
# staircase of 5 and 10 cm, 100 episodes per height, mean action, the long landing, each run's own command frame
# and heading hold (from its config.json). Run as: bash evals.sh <label> <checkpoint>...  (one process a call;
# absolute paths of the machine it ran on: a record, not a tool). 12-17i: EVALS=<folder> writes there instead,
# SINGLE=<heights> replaces the single step's 0.02 0.05 0.1 0.15.
set -euo pipefail
label=${1:?label}; shift
cd /work/main && source .venv/bin/activate
args=(); for c in "$@"; do args+=(--checkpoint "$c"); done
out=${EVALS:-results/cpu_pilot_2026-12-17h_blind_rung/evals}
read -ra single <<< "${SINGLE:-0.02 0.05 0.1 0.15}"
OMP_NUM_THREADS=1 newton-stairs eval --device cpu --episodes 100 --riser-heights "${single[@]}" --num-steps 1 \
  "${args[@]}" --out "$out/${label}_single"
OMP_NUM_THREADS=1 newton-stairs eval --device cpu --episodes 100 --riser-heights 0.05 0.1 --num-steps 5 \
  "${args[@]}" --out "$out/${label}_five"
