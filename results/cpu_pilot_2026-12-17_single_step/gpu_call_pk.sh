#!/usr/bin/env bash
# one work call of the 12-17 session: the two GPU bipeds (12-16b model_1999.pt) further on single-step training
# stairs (--train-num-steps 1) with the heading hold, base frame, entropy 0.01; measurements follow on the CPU
P=runs/gpu/prior-knowledge; R=results/campaign_2026-12-16b_h100/checkpoints
if [ ! -d "$P/px0" ]; then
  for p in px0 px0.75; do mkdir -p "$P/$p"; cp "$R/$p/model_1999.pt" "$P/$p/model_1999.pt"; done
  echo "laid out: $(find $P -name 'model_*.pt' | sort | tr '\n' ' ')"
fi
NEWTON_STAIRS_COMMIT=${NEWTON_STAIRS_COMMIT:?} GPU_CAMPAIGN_SECONDS=${GPU_CAMPAIGN_SECONDS:-540} JOBS=2 SAVE_INTERVAL=25 \
  PK_EXTRA="--algo-cfg.entropy-coef 0.01 --command-frame base --heading-stiffness 0.5 --train-num-steps 1" \
  bash tools/gpu_campaign.sh prior-knowledge ${PK_ITERS:-2800} 200
tail -60 "$OUT/prior-knowledge.log"
ls -la "$OUT"
