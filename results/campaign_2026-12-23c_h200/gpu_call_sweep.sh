#!/usr/bin/env bash
# The 12-23c work call: the perception sweep from scratch (issue 6, item 2). The six P_x of the seed (0, 0.25, 0.5,
# 0.75, 1.0, 1.25 m, P_y 0.5 m) each train a biped from scratch at 4096 worlds, all six at once on one GPU
# (PK_JOBS=6), trained alike in the 12-19b variant (entropy 0.01, no symmetry loss, base-frame commands, heading
# hold k = 0.5, riser counts 1, 2, 5 kept per world, curriculum risers 0.02-0.30 m), at this tree's commit (after the
# 12-23 reset fix; 12-19b's two bipeds trained before it). Bounded by GPU_CAMPAIGN_SECONDS; the same command on a
# later call (or a later machine, with the returned checkpoints passed as SEED_BIPEDS) resumes all six up to PK_ITERS.
# The measurements (max single step, COT, joint trace) run afterwards on the CPU machine with `newton-stairs sweep
# perception` on the returned runs (it skips their finished training); EPISODES only sizes the pipeline's own probes
# if a call reaches them.
# Slim the tree first (no checkpoint needed):
#   bash tools/gpu_slim_tree.sh out results/campaign_2026-12-23c_h200/gpu_call_sweep.sh && bash tools/gpu_bundle_recut.sh
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} SAVE_INTERVAL=25 \
  PK_JOBS=${PK_JOBS:-6} \
  PK_EXTRA="--px ${PX:-0 0.25 0.5 0.75 1.0 1.25} --algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world --train-riser-range 0.02 0.30" \
  bash tools/gpu_campaign.sh prior-knowledge "${PK_ITERS:-850}" "${EPISODES:-200}"
tail -40 "$OUT/prior-knowledge.log"
ls -la "$OUT"
