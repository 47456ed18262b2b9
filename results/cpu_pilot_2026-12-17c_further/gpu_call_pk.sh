#!/usr/bin/env bash
# one work call, prepared for the next session (first written on 12-17b, which could not start a machine; moved
# here): the bipeds further on mixed training staircases of 1, 2 or 5 risers, each world keeping one count
# (--train-num-steps 1 2 5 --train-num-steps-per-world: the 12-17c CPU pilot took the scan biped's 15 cm single
# step from 1 to 11 % with it, against drawing the count at each reset), with the heading hold, base frame,
# entropy 0.01, and without the symmetry loss they were trained without (a CPU pilot that turned it on for a
# biped trained without it lost its 10 cm climbs in 400 iterations). The scan biped starts from the 12-17c CPU
# pilot's per-world model (results/cpu_pilot_2026-12-17c_further), the blind one from 12-16b model_1999.pt (it
# climbs nothing on the CPU); measurements follow on the CPU. Slim the tree to
# results/campaign_2026-12-16b_h100/checkpoints/px0 and results/cpu_pilot_2026-12-17c_further/checkpoints
P=runs/gpu/prior-knowledge
if [ ! -d "$P/px0" ]; then
  mkdir -p "$P/px0" "$P/px0.75"
  cp results/campaign_2026-12-16b_h100/checkpoints/px0/model_1999.pt "$P/px0/"
  cp results/cpu_pilot_2026-12-17c_further/checkpoints/px0.75-per-world/model_5994.pt "$P/px0.75/"
  echo "laid out: $(find $P -name 'model_*.pt' | sort | tr '\n' ' ')"
fi
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} JOBS=2 SAVE_INTERVAL=25 \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5 --train-num-steps-per-world" \
  bash tools/gpu_campaign.sh prior-knowledge ${PK_ITERS:-7000} 200
tail -60 "$OUT/prior-knowledge.log"
ls -la "$OUT"
