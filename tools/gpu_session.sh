#!/usr/bin/env bash
# One device call's worth of GPU work (see ../shared/gpu/README.md for the bundle): the env benchmark,
# the kernel benchmark, then short training runs of every algorithm at 4096 envs (teacher first), each
# step bounded so the whole call stays inside the per-call limit. Everything lands in $OUT.
#   bash tools/gpu_session.sh [ITERATIONS]        (run after: source /tmp/gpu_env.sh)
set -u
export PYTHONUNBUFFERED=1
iters=${1:-50}
out=${OUT:-/tmp/out}
mkdir -p "$out"
deadline=$(( $(date +%s) + ${GPU_SESSION_SECONDS:-560} ))
left() { echo $(( deadline - $(date +%s) )); }
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader > "$out/gpu.txt"
git rev-parse --short HEAD >> "$out/gpu.txt" 2>/dev/null || true
timeout $(( $(left) < 300 ? $(left) : 300 )) python tools/bench_env.py --device cuda:0 --worlds 1024 4096 8192 \
  --steps 200 --json "$out/bench_env_gpu.json" 2>&1 | grep -v "^Module" > "$out/bench_env_gpu.txt"
timeout $(( $(left) < 60 ? $(left) : 60 )) python tools/bench_kernels.py --device cuda:0 --worlds 4096 --repeats 5 \
  --json "$out/bench_kernels_gpu.json" 2>&1 | grep -v "^Module" | tail -22 > "$out/bench_kernels_gpu.txt"
train() {  # algo extra-args...
  local algo=$1; shift
  [ "$(left)" -gt 40 ] || { echo "skipped $algo: no time left" >> "$out/train.log"; return; }
  echo "=== $algo ($(left) s left)" >> "$out/train.log"
  timeout $(( $(left) - 20 )) python -m newton_stairs train --algo "$algo" --num-envs 4096 --max-iterations "$iters" \
    --save-interval "$iters" --device cuda:0 --run-dir "runs/gpu/$algo" "$@" 2>&1 | grep -v "^Module" >> "$out/train.log"
}
train teacher
teacher=$(ls runs/gpu/teacher/model_*.pt 2>/dev/null | sort -V | tail -1)
train ppo
if [ -n "$teacher" ]; then
  train ppo-bc --teacher-checkpoint "$teacher"
  train gated-ppo-bc --teacher-checkpoint "$teacher"
fi
# TensorBoard logs and configs (small); the teacher's final checkpoint apart (checkpoints are MBs each)
tar -C runs -czf "$out/runs_gpu_logs.tgz" --exclude='*.pt' gpu 2>/dev/null || true
[ -n "$teacher" ] && cp "$teacher" "$out/teacher_final.pt"
ls -la "$out"
