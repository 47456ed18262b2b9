#!/usr/bin/env bash
# One device call of the training campaign (issue 6), after the ../shared/gpu/ bundle (its parts 1-2 as
# tools/gpu_bundle_recut.sh's three chunks: with this tree they no longer fit one call each) and
# `source /tmp/gpu_env.sh`. Every stage is bounded so the call ends inside the per-call limit, and the
# results land in $OUT: the pipeline's logs, eval/sweep reports and configs (one .tgz), the final
# checkpoint of every run (one file each, for resuming and for shipping), and the console log.
#
#   bash tools/gpu_campaign.sh contact-guided TEACHER_ITERS STUDENT_ITERS [EPISODES]
#   bash tools/gpu_campaign.sh prior-knowledge ITERS [EPISODES]
#   bash tools/gpu_campaign.sh both TEACHER_ITERS STUDENT_ITERS BIPED_ITERS [EPISODES [BIPED_EPISODES]]
#   bash tools/gpu_campaign.sh concurrency [ITERS [RUNS]]   # one PPO run alone, then RUNS at once (--jobs' gain)
#   bash tools/gpu_campaign.sh bench                      # tools/bench.py at 1024-16384 worlds + levers (issue 7)
#   bash tools/gpu_campaign.sh multi-gpu [ITERS]          # 1/2/4/8-GPU runs + tools/scaling_report.py
#
# GPU_CAMPAIGN_SECONDS (default 560) bounds the whole call; SEED_TEACHER (contact-guided) continues a
# committed teacher checkpoint, SEED_STUDENTS students a call returned, SEED_BIPEDS (prior-knowledge)
# committed biped checkpoints; ROOT moves its pipeline folder (runs/gpu/contact-guided); DEVICE and NUM_ENVS
# (cuda:0, 4096), BENCH_WORLDS / LEVER_WORLDS / LEVERS and BENCH_EXTRA allow a CPU smoke run;
# CAMPAIGN_EXTRA adds flags to the reproduce commands (e.g. "--algo-cfg.matmul-precision high"), CG_EXTRA and
# PK_EXTRA to the contact-guided or the prior-knowledge one only (e.g. a biped entropy coefficient); SEEDS
# (default 0) are the contact-guided student seeds, JOBS (default 1) the training runs each pipeline keeps
# going at once (`--jobs`; CG_JOBS / PK_JOBS for one pipeline only); SAVE_INTERVAL (100) the checkpoint
# interval. Re-running a phase on the same tree resumes it (the pipelines skip finished stages, a cut-short
# run continues from its newest checkpoint),
# which is how a campaign continues over several calls. A training phase returns gpu.txt, PHASE.log, PHASE.tgz
# (logs, configs, reports of its pipelines) and checkpoints.tar.part-* (every run's newest checkpoint but those
# SKIP_CHECKPOINTS, a regex, matches, e.g. "teacher/" for a committed one; 15 MiB pieces, as a call returns at
# most 8 files of 16 MiB: `cat checkpoints.tar.part-* | tar -x`).
set -u
export PYTHONUNBUFFERED=1
phase=$1; shift
out=${OUT:-/tmp/out}
mkdir -p "$out"
deadline=$(( $(date +%s) + ${GPU_CAMPAIGN_SECONDS:-560} ))
left() { echo $(( deadline - $(date +%s) )); }
# the device's copy of the tree has a stale .git: pass NEWTON_STAIRS_COMMIT=<commit> from the machine that sent it
{ nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
  echo "${NEWTON_STAIRS_COMMIT:-$(git rev-parse --short HEAD) (git HEAD of the copy, may be stale)}"; } \
  > "$out/gpu.txt" 2>/dev/null
log="$out/$phase.log"
run() {  # bounded command, 25 s kept back for collecting the results
  local limit=$(( $(left) - 25 ))
  [ "$limit" -gt 10 ] || { echo "skipped (no time left): $*" >> "$log"; return; }
  echo "=== $* ($(left) s left, $(date -u +%H:%M:%S))" >> "$log"
  local stamp; stamp=$(mktemp)
  timeout "$limit" "$@" 2>&1 | grep -v "^Module" >> "$log"
  local rc=${PIPESTATUS[0]}
  # what the Warp kernel cache lacked: binaries it gained during the command (all processes, --jobs included);
  # with the cache of tools/aot_kernel_cache.py carried, none of this project's modules should be among them
  echo "warp modules compiled during it: $(find "${WARP_CACHE_PATH:-$HOME/.cache/warp}" \( -name '*.cubin' -o \
    -name '*.ptx' -o -name '*.o' \) -newer "$stamp" 2>/dev/null | wc -l)" >> "$log"
  rm -f "$stamp"
  echo "=== exit $rc ($(date -u +%H:%M:%S))" >> "$log"
}
save_cache() {  # the device's Warp kernel cache (Newton's + this project's kernels) for the next machine
  [ -d /root/.cache/warp ] && tar -C /root/.cache/warp -cf - . | xz -3 -T0 > "$out/warp-cache.tar.xz" || true
}
collect() {  # roots...: reports + logs of each (no .pt) in $phase.tgz; every run's newest checkpoint
  # (SKIP_CHECKPOINTS: a regex of paths to leave out, e.g. a committed teacher) as one tar in 15 MiB pieces
  # (checkpoints.tar.part-*: `cat checkpoints.tar.part-* | tar -x`), so a call returns at most 8 files
  mkdir -p "$@"
  # rsl-rl's git/*.diff records the device copy against its stale .git (NEWTON_STAIRS_COMMIT says the code)
  tar -czf "$out/$phase.tgz" --exclude='*.pt' --exclude='*.diff' "$@" 2>/dev/null || true
  local newest
  newest=$(find "$@" -name 'model_*.pt' -printf '%h\n' | sort -u | while read -r d; do ls "$d"/model_*.pt | sort -V | tail -1; done \
    | grep -Ev "${SKIP_CHECKPOINTS:-^$}")
  [ -n "$newest" ] && tar -cf - $newest | split -b 15M - "$out/checkpoints.tar.part-"
}
cg_root=${ROOT:-runs/gpu/contact-guided}
pk_root=runs/gpu/prior-knowledge
read -r -a seeds <<< "${SEEDS:-0}"
seed_runs() {  # ROOT RUN=CHECKPOINT...: each run folder under ROOT without a checkpoint starts from a copy of its own,
  # named model_<it>.pt as the pipeline's resume looks for it (e.g. a committed teacher_model_699.pt)
  local root=$1 seed name; shift
  for seed in "$@"; do
    name=$(basename "${seed#*=}")
    if ! ls "$root/${seed%%=*}"/model_*.pt > /dev/null 2>&1; then
      mkdir -p "$root/${seed%%=*}" && cp "${seed#*=}" "$root/${seed%%=*}/model_${name##*model_}" \
        && echo "seeded $root/${seed%%=*} with ${seed#*=}" >> "$log"
    fi
  done
}
contact_guided() {  # TEACHER_ITERS STUDENT_ITERS [EPISODES]
  # SEED_TEACHER=results/<campaign>/checkpoints/teacher_model_<it>.pt continues a committed teacher (the
  # teacher stage resumes from it up to TEACHER_ITERS) instead of training one from scratch
  seed_runs "$cg_root" ${SEED_TEACHER:+"teacher=$SEED_TEACHER"}
  # SEED_STUDENTS="ppo/seed0=<checkpoint> gated-ppo-bc/seed0=<checkpoint>" continues students from checkpoints a
  # call returned (a full one keeps Adam's state, a slimmed one restarts it)
  seed_runs "$cg_root" ${SEED_STUDENTS:-}
  run python -m newton_stairs reproduce contact-guided --root "$cg_root" --seeds "${seeds[@]}" \
    --num-envs "${NUM_ENVS:-4096}" --teacher-iterations "$1" --iterations "$2" --episodes "${3:-1000}" \
    --device "${DEVICE:-cuda:0}" --save-interval "${SAVE_INTERVAL:-100}" --jobs "${CG_JOBS:-${JOBS:-1}}" \
    ${CAMPAIGN_EXTRA:-} ${CG_EXTRA:-}
}
prior_knowledge() {  # ITERS [EPISODES]
  # SEED_BIPEDS="px0=<checkpoint> px0.75=<checkpoint>" continues committed biped checkpoints (the run resumes
  # from it up to ITERS)
  seed_runs "$pk_root" ${SEED_BIPEDS:-}
  run python -m newton_stairs reproduce prior-knowledge --root "$pk_root" --num-envs "${NUM_ENVS:-4096}" \
    --iterations "$1" --episodes "${2:-200}" --device "${DEVICE:-cuda:0}" --save-interval "${SAVE_INTERVAL:-100}" \
    --jobs "${PK_JOBS:-${JOBS:-1}}" ${CAMPAIGN_EXTRA:-} ${PK_EXTRA:-}
}
case "$phase" in
  contact-guided)
    contact_guided "$@"
    collect "$cg_root" ;;
  prior-knowledge)
    prior_knowledge "$@"
    collect "$pk_root" ;;
  both)
    # the two pipelines at once on one GPU (each with JOBS runs at once), each into its own log
    (log="$out/contact-guided.log"; contact_guided "$1" "$2" "${4:-1000}") &
    (log="$out/prior-knowledge.log"; prior_knowledge "$3" "${5:-200}") &
    wait
    cat "$out/contact-guided.log" "$out/prior-knowledge.log" > "$log" && rm "$out/contact-guided.log" "$out/prior-knowledge.log"
    collect "$cg_root" "$pk_root" ;;
  concurrency)
    # what `--jobs` buys on one GPU: one PPO run alone (it also compiles the kernels), then RUNS (3) of them
    # at once, ITERS (30) iterations each; tools/training_curves.py gives each run's and the set's env-steps/s
    iters=${1:-30}; n=${2:-3}
    rm -rf runs/gpu/concurrency
    run python -m newton_stairs train --num-envs "${NUM_ENVS:-4096}" --max-iterations "$iters" \
      --device "${DEVICE:-cuda:0}" --save-interval 100000 --run-dir runs/gpu/concurrency/alone
    pids=()
    for k in $(seq 1 "$n"); do
      (log="$out/at_once_$k.log"; run python -m newton_stairs train --num-envs "${NUM_ENVS:-4096}" \
        --max-iterations "$iters" --device "${DEVICE:-cuda:0}" --save-interval 100000 --seed "$k" \
        --run-dir "runs/gpu/concurrency/at_once/run$k") &
      pids+=($!)
    done
    wait "${pids[@]}"
    cat "$out"/at_once_*.log >> "$log" && rm "$out"/at_once_*.log
    run python tools/training_curves.py runs/gpu/concurrency/alone --out "$out/alone"
    run python tools/training_curves.py runs/gpu/concurrency/at_once/run* --out "$out/at_once"
    ;;
  bench)
    dev=${DEVICE:-cuda:0}
    # BENCH_WORLDS / BENCH_EXTRA (e.g. "4" / "--tiny --steps 5 --iterations 1") size a CPU smoke run;
    # LEVERS (bench.py --levers names) run at LEVER_WORLDS against the baseline rows of the same process
    read -r -a worlds <<< "${BENCH_WORLDS:-1024 4096 8192 16384}"
    read -r -a extra <<< "${BENCH_EXTRA:-}"
    read -r -a levers <<< "${LEVERS-tf32 bf16 tf32_bf16 bc_separate minibatch2 epochs3 ls20 no_multiccd ncon16}"
    # warm start: process start to the end of the first training iteration (kernel cache already warm)
    rm -rf /tmp/warm_start
    start=$(date +%s.%N)
    run python -m newton_stairs train --num-envs "${worlds[0]}" --max-iterations 1 --device "$dev" \
      --run-dir /tmp/warm_start
    python -c "print(f'warm start to first iteration: {$(date +%s.%N) - $start:.1f} s')" >> "$log"
    # gated-ppo-bc needs a teacher whose observations match the scan-equipped student: a 1-iteration one
    # (its weights do not change the speed)
    rm -rf /tmp/bench_teacher
    run python -c "
import dataclasses; from pathlib import Path
from newton_stairs.config import TASKS; from newton_stairs.runner import TrainCfg, train
env = TASKS['wheeled-stairs-teacher']()
env = dataclasses.replace(env, num_envs=${worlds[0]}, obs=dataclasses.replace(env.obs, height_scan_px=0.75))
train(TrainCfg(algo='teacher', num_envs=${worlds[0]}, max_iterations=1, device='$dev',
               run_dir=Path('/tmp/bench_teacher')), env_cfg=env)"
    teacher=$(ls /tmp/bench_teacher/model_*.pt 2>/dev/null | sort -V | tail -1)
    run python tools/bench.py --device "$dev" --worlds "${worlds[@]}" --height-scan-px 0.75 "${extra[@]}" \
      ${teacher:+--teacher-checkpoint "$teacher"} ${levers[0]:+--levers "${levers[@]}"} \
      --lever-worlds "${LEVER_WORLDS:-4096}" --json "$out/bench_gpu.json"
    save_cache ;;
  multi-gpu)
    # issue 8: the same PPO run on 1, 2, 4, 8 GPUs (as many as the machine has), 4096 worlds per GPU, then
    # throughput, scaling efficiency and return per wall-clock minute (tools/scaling_report.py)
    count=$(nvidia-smi -L 2>/dev/null | wc -l)
    runs=()
    for g in 1 2 4 8; do
      [ "$g" -le "${count:-0}" ] || break
      run python -m newton_stairs train --distributed --nproc-per-node "$g" --num-envs "${NUM_ENVS:-4096}" \
        --max-iterations "${1:-100}" --save-interval 100000 --run-dir "runs/gpu/scaling/gpus$g"
      runs+=("runs/gpu/scaling/gpus$g")
    done
    run python tools/scaling_report.py "${runs[@]}" --out "$out/scaling"
    collect runs/gpu/scaling ;;
  *) echo "unknown phase $phase" >&2; exit 2 ;;
esac
ls -la "$out" >> "$log"
