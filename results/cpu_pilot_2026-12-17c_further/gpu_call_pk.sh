#!/usr/bin/env bash
# one work call of the 12-17 session: the bipeds further on mixed training staircases of 1, 2 or 5 risers drawn at
# each reset (--train-num-steps 1 2 5), with the heading hold, base frame, entropy 0.01, and without the symmetry
# loss they were trained without (on by default in the sweep since 2026-12-17: a CPU pilot that turned it on for a
# biped trained without it lost its 10 cm climbs in 400 iterations). The scan biped starts from the CPU pilot's
# mixed-trained model_5195.pt (results/cpu_pilot_2026-12-17b_mixed), the blind one from 12-16b model_1999.pt (it
# climbs nothing on the CPU); measurements follow on the CPU
P=runs/gpu/prior-knowledge
if [ ! -d "$P/px0" ]; then
  mkdir -p "$P/px0" "$P/px0.75"
  cp results/campaign_2026-12-16b_h100/checkpoints/px0/model_1999.pt "$P/px0/"
  cp results/cpu_pilot_2026-12-17b_mixed/checkpoints/px0.75-mixed/model_5195.pt "$P/px0.75/"
  echo "laid out: $(find $P -name 'model_*.pt' | sort | tr '\n' ' ')"
fi
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} JOBS=2 SAVE_INTERVAL=25 \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --algo-cfg.no-symmetry --command-frame base --heading-stiffness 0.5 --train-num-steps 1 2 5" \
  bash tools/gpu_campaign.sh prior-knowledge ${PK_ITERS:-6000} 200
tail -60 "$OUT/prior-knowledge.log"
ls -la "$OUT"
