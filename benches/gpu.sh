#!/usr/bin/env bash
# One script for a GPU machine (one NVIDIA GPU, ~16 cores), sized to finish in ~8 minutes:
# builds rac-train, measures, prints one Markdown table and writes it to $TABLE (default
# $OUT/gpu.md where $OUT is set, else target/gpu.md; rewritten after every row, and rows past
# the BUDGET seconds after the build are skipped). Rows, each the wall time of whole rac-train
# processes (so they include what a user waits for: start, env steps, evaluation), the targets'
# rows first:
#  1. Hopper-v5 training, 20k steps after 5000 random, on cuda: steps per second of the
#     learning phase (the wall of the random steps alone subtracted), with the replay buffer on
#     the host and with its copy on the device (--replay device);
#  2. a population of K = 1, 8, 64 (and 256 with POP256=1) Hopper members on cuda, envs on the
#     host's cores, each member its own learner and all stacked into one update (--stacked):
#     member-steps per second;
#  3. Breakout-dqn (`--features atari`, configs/atari-breakout.toml: the Nature CNN, batch 32
#     every 4 steps) for 5000 learning steps on cuda and 500 on flex: likewise;
#  4. the update at Hopper sizes (256-256, twin critics), batch 256, 1024 and 4096, on cuda,
#     wgpu and flex, with --optimizer host and device (and on the GPUs device with --replay
#     device): ms per update = (wall of 200 random + U
#     learning steps - wall of the same steps all random) / U;
#  5. (last: its own build, in what is left of BUDGET) a population's update, K = 1, 8, 64
#     Hopper learners stacked into one batched update against the same K updated one by one,
#     on cuda (benches/population_update.rs; on flex with K = 1, 4 without a GPU).
# "On cuda" means on the GPU's backend: cuda, or wgpu where the cuda build fails (cubecl-cuda
# links LLVM, which tracel-llvm-bundler downloads from GitHub at build time: a machine that
# cannot reach GitHub builds wgpu alone, and the rows say which backend ran).
# Without an NVIDIA GPU (no working `nvidia-smi -L`) the cuda and wgpu rows are skipped with a
# message and the build leaves those features out (the cuda build alone takes ~17 min on 2
# cores); the flex rows still run, so the script is tested end to end on a CPU machine.
# QUICK=1 shrinks every row (for that test); every row has its own time limit (ROW_LIMIT s).
# KIT=DIR runs from a kit that `bash scripts/gpu_kit.sh DIR` made here (for a GPU machine with
# no Rust toolchain and no network): no cargo, no setup, nothing fetched; the binary is the
# kit's, its libraries found through LD_LIBRARY_PATH, the model files and ROM through
# RAC_MUJOCO_ASSETS and RAC_ALE_ROMS, the Vulkan loader the kit's where the machine has none
# (and the NVIDIA ICD named where the driver ships one). Row 5 needs cargo and is skipped there.
#   bash benches/gpu.sh                 # on a GPU machine with a toolchain
#   KIT=target/gpu-kit bash benches/gpu.sh   # on one without (the device tool's machines)
#   QUICK=1 bash benches/gpu.sh         # the CPU path, here
set -uo pipefail
cd "$(dirname "$0")/.."
QUICK=${QUICK:-0}
ROW_LIMIT=${ROW_LIMIT:-120}
if [ -n "${OUT:-}" ]; then TABLE=${TABLE:-$OUT/gpu.md}; else TABLE=${TABLE:-target/gpu.md}; fi
mkdir -p "$(dirname "$TABLE")"

gpu=""
if command -v nvidia-smi >/dev/null 2>&1 && nvidia-smi -L >/dev/null 2>&1; then
  gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1)
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
built=""
if [ -n "${KIT:-}" ]; then
  KIT=$(cd "$KIT" && pwd) || { echo "gpu.sh: no kit at $KIT (bash scripts/gpu_kit.sh DIR makes one)" >&2; exit 2; }
  [ -e "$KIT/bin/rac-train.xz" ] && [ -e "$KIT/lib.tar.xz" ] && [ -e "$KIT/features" ] \
    || { echo "gpu.sh: $KIT is not a kit (no bin/rac-train.xz, lib.tar.xz or features): bash scripts/gpu_kit.sh $KIT" >&2; exit 2; }
  BIN=$dir/rac-train
  unxz() { python3 -c 'import lzma, shutil, sys; shutil.copyfileobj(lzma.open(sys.argv[1]), sys.stdout.buffer)' "$1"; }
  command -v xz >/dev/null 2>&1 && unxz() { xz -dc "$1"; }
  unxz "$KIT/bin/rac-train.xz" > "$BIN"
  chmod +x "$BIN"
  mkdir -p "$dir/lib"
  unxz "$KIT/lib.tar.xz" | tar -C "$dir/lib" -xf -
  export LD_LIBRARY_PATH="$dir/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  export RAC_MUJOCO_ASSETS="$KIT/assets" RAC_ALE_ROMS="$KIT/roms"
  for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json \
      /etc/vulkan/icd.d/nvidia_icd.json; do
    [ -e "$icd" ] && [ -z "${VK_DRIVER_FILES:-}" ] && export VK_DRIVER_FILES=$icd
  done
  if [ -n "$gpu" ]; then
    case ",$(cat "$KIT/features")," in *,cuda,*) built="cuda" ;; esac
  fi
  # wgpu also without a GPU where WGPU_CPU=1 says a CPU Vulkan driver (Mesa's lavapipe) is
  # there: its update rows then test the wgpu path (they measure a CPU).
  if [ -n "$gpu" ] || [ "${WGPU_CPU:-0}" = 1 ]; then
    case ",$(cat "$KIT/features")," in *,wgpu,*) built="${built:+$built }wgpu" ;; esac
  fi
  echo "gpu.sh: from the kit $KIT ($(cat "$KIT/features"); VK_DRIVER_FILES=${VK_DRIVER_FILES:-unset})" >&2
  "$BIN" --version >/dev/null || { echo "gpu.sh: the kit's rac-train does not start here" >&2; exit 1; }
else
  [ -x .mujoco/lib/libmujoco.so ] || [ -e .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh >&2
  # The GPU backends of this build: cuda and wgpu, or wgpu alone where the cuda build fails
  # (cubecl-cuda links LLVM, which tracel-llvm-bundler's build script downloads from GitHub: a
  # machine that cannot reach it cannot build cuda: scripts/build_cuda.sh), or none without a GPU.
  build() { echo "gpu.sh: building rac-train --features $1 ($(nproc) cores)" >&2; cargo build -p rac-train --features "$1" --quiet; }
  if [ -n "$gpu" ]; then
    if build atari,cuda,wgpu; then built="cuda wgpu"
    else
      echo "gpu.sh: the cuda build failed (above); building wgpu alone" >&2
      build atari,wgpu && built="wgpu"
    fi
  fi
  [ -n "$built" ] || build atari || { echo "gpu.sh: the build failed" >&2; exit 1; }
  BIN=target/debug/rac-train
fi
# The GPU backend of the targets' rows: cuda, else wgpu, else flex (so that the rows are tested).
main=flex
[ -n "$gpu" ] && for d in $built; do main=$d; break; done

if [ "$QUICK" = 1 ]; then U=60; POP_STEPS=300; HOP_STEPS=600; HOP_WARM=200; DQN_STEPS=100
  DQN_FLEX_STEPS=100
else U=300; POP_STEPS=1500; HOP_STEPS=20000; HOP_WARM=5000; DQN_STEPS=5000; DQN_FLEX_STEPS=500; fi
# The whole script's budget after the build (s): a run that would start later is skipped with a
# message, so that the table (rewritten after every row) is there when the window closes.
BUDGET=${BUDGET:-420}
started=$(date +%s)
WARM=200
QUIET=(--eval-every 100000000 --eval-episodes 1 --checkpoint-every 100000000 --save-buffer never)
rows=()
table() {
  echo "GPU: ${gpu:-none}; $(nproc) cores; $(date -u +%Y-%m-%d); QUICK=$QUICK"
  echo
  echo "| what | measured | how |"
  echo "|---|---|---|"
  printf '%s\n' "${rows[@]}"
}
row() { rows+=("$1"); echo "$1" >&2; table > "$TABLE"; }
now() { date +%s.%N; }

# The wall time of `rac-train ARGS...` (within ROW_LIMIT), or "" if it failed.
wall() {
  local t0 t1 log="$dir/run$RANDOM.log"
  if [ $(( $(date +%s) - started )) -gt "$BUDGET" ]; then
    echo "gpu.sh: over the ${BUDGET}s budget: not running rac-train $*" >&2
    return 0
  fi
  t0=$(now)
  if ! timeout "$ROW_LIMIT" "$BIN" "$@" --run-dir "$dir/r$RANDOM" > "$log" 2>&1; then
    echo "gpu.sh: failed or over ${ROW_LIMIT}s: rac-train $* ($(tail -1 "$log"))" >&2
    return 0
  fi
  t1=$(now)
  python3 -c "print($t1 - $t0)"
}

# Steps per second of the learning phase of `rac-train ARGS... --total-steps W+N
# --learning-starts W`: N / (its wall - the wall of the same run's W random steps alone), so
# that start-up and the random steps do not count; "" if a run failed.
learning_sps() {
  local w=$1 n=$2 full random
  shift 2
  full=$(wall "$@" --total-steps $((w + n)) --learning-starts "$w")
  random=$(wall "$@" --total-steps "$w" --learning-starts "$w")
  [ -n "$full" ] && [ -n "$random" ] && python3 -c "print(f'{$n / ($full - $random):.0f}')"
  return 0
}

# True if device $1 can be measured here; else $why says why not.
why=""
usable() {
  case $1 in
    flex) return 0 ;;
    *) if [[ " $built " == *" $1 "* ]]; then return 0
       elif [ -z "$gpu" ]; then why="no GPU"
       elif [[ " $built " != *" $1 "* ]]; then why="$1 did not build here"
       else return 0; fi
       echo "gpu.sh: skipping the $1 rows: $why" >&2; return 1 ;;
  esac
}

# 1. A Hopper run on the GPU (cuda, else wgpu; on flex without a GPU, so that the row is tested).
hop_device=$main
sps=$(learning_sps "$HOP_WARM" "$HOP_STEPS" --env Hopper --reg shannon --lambda 0.1 \
  --device "$hop_device" "${QUIET[@]}")
row "| Hopper-v5 training, $hop_device | ${sps:-failed} steps/s | the $HOP_STEPS learning steps after $HOP_WARM random |"
# 1b. The same with the replay buffer's copy on the device (a gather per minibatch instead of a
#     host sample and its upload): which replay `auto` should pick on a GPU.
sps=$(learning_sps "$HOP_WARM" "$HOP_STEPS" --env Hopper --reg shannon --lambda 0.1 \
  --device "$hop_device" --replay device "${QUIET[@]}")
row "| Hopper-v5 training, $hop_device, replay device | ${sps:-failed} steps/s | the $HOP_STEPS learning steps after $HOP_WARM random |"

# 2. Populations on the GPU: K members training through the loop, each its own learner on
#    threads (`--jobs K`), and stacked (`--stacked`: K envs stepped together on the host, one
#    batched update on the device, rac-train's train::session::stacked). Without a GPU, K = 2
#    on flex, so that both rows are tested.
ks="1 8 64"
[ "${POP256:-0}" = 1 ] && ks="$ks 256"
[ "$main" = flex ] && { ks="2"; usable cuda; row "| population, Hopper, cuda | skipped: $why | |"; }
for k in $ks; do
  for how in separate stacked; do
    pack=(--jobs "$k"); [ "$how" = stacked ] && pack=(--stacked)
    t=$(wall --env Hopper --reg shannon --lambda 0.1 --device "$main" --seeds "0..$k" "${pack[@]}" \
      --total-steps "$POP_STEPS" --learning-starts "$WARM" "${QUIET[@]}")
    if [ -n "$t" ]; then
      row "| population, Hopper, $main, K = $k, $how | $(python3 -c "print(f'{$k * $POP_STEPS / $t:.0f}')") member-steps/s | $POP_STEPS steps each, $WARM random |"
    else
      row "| population, Hopper, $main, K = $k, $how | failed | |"
    fi
  done
done

# 3. Breakout-dqn on the GPU and on flex (flex: DQN_FLEX_STEPS, ~13 steps/s on 2 cores).
devices="$main flex"
[ "$main" = flex ] && { devices=flex; usable cuda; row "| Breakout-dqn, cuda | skipped: $why | |"; }
for device in $devices; do
  n=$DQN_STEPS
  [ "$device" = flex ] && n=$DQN_FLEX_STEPS
  sps=$(learning_sps 1000 "$n" --config configs/atari-breakout.toml --device "$device" \
    "${QUIET[@]}")
  row "| Breakout-dqn training, $device | ${sps:-failed} steps/s | the $n learning steps after 1000 random |"
done

# 4. ms per update at Hopper sizes, with the optimizer on the host (the fused host Adam, a read
#    per update) and on the device (nothing read back inside an update); flex measures the
#    device placement at batch 256 only. The all-random run is shared by both placements.
for device in cuda wgpu flex; do
  usable "$device" || { row "| update, Hopper, $device | skipped: $why | |"; continue; }
  for batch in 256 1024 4096; do
    common=(--env Hopper --reg shannon --lambda 0.1 --device "$device" --batch-size "$batch"
      --total-steps $((WARM + U)) "${QUIET[@]}")
    random=$(wall "${common[@]}" --learning-starts $((WARM + U)))
    placements="host device device+replay"
    [ "$device" = flex ] && placements="host device"
    [ "$device" = flex ] && [ "$batch" != 256 ] && placements=host
    for place in $placements; do
      # device+replay: the device optimizer with the replay buffer's copy on the device.
      how=(--optimizer "${place%+replay}")
      [ "$place" = device+replay ] && how+=(--replay device)
      learn=$(wall "${common[@]}" --learning-starts "$WARM" "${how[@]}")
      if [ -n "$learn" ] && [ -n "$random" ]; then
        ms=$(python3 -c "print(f'{1000 * ($learn - $random) / $U:.2f}')")
        row "| update, Hopper, $device, batch $batch, optimizer $place | $ms ms per update | $U updates |"
      else
        row "| update, Hopper, $device, batch $batch, optimizer $place | failed | see the log above |"
      fi
    done
  done
done

# 5. Whether one launch for K members pays on the GPU (the design question of populations
#    there): a population's whole update, K Hopper-sized learners stacked into one batched
#    update (rac_agent::batched) against the same K learners updated one after another,
#    both with the device optimizer (benches/population_update.rs). Its own build (rac-agent's
#    benches, with cuda on a GPU) comes last, so a slow one costs only this row. Without a GPU
#    it runs on flex with K = 1, 4, so that the row is tested.
pop_device=$main; pop_ks="1,8,64"; pop_features="--features $main"
[ "$main" = flex ] && { pop_ks="1,4"; pop_features=""; }
pop_timed=10; [ "$QUICK" = 1 ] && pop_timed=2
if [ -n "${KIT:-}" ]; then
  row "| population update, $pop_device | skipped: a cargo bench, and the kit has no cargo | |"
elif [ $(( $(date +%s) - started )) -gt "$BUDGET" ]; then
  row "| population update, $pop_device | skipped: over the ${BUDGET}s budget | |"
elif out=$(RAC_BENCH_DEVICE=$pop_device RAC_BENCH_K="$pop_ks" RAC_BENCH_TIMED=$pop_timed \
    RAC_BENCH_ROUNDS=2 RAC_BENCH_WARMUP=2 \
    timeout $(( BUDGET + 60 - ($(date +%s) - started) )) \
    cargo bench -p rac-agent --bench population_update --profile dev $pop_features 2>/dev/null); then
  while IFS='|' read -r _ k ms mp ratio _; do
    k=$(echo "$k" | xargs)
    [[ "$k" =~ ^[0-9]+$ ]] || continue
    row "| population update, $pop_device, K = $k stacked vs separate | $(echo "$ms" | xargs) ms stacked, $(echo "$mp" | xargs) ms separate (separate / stacked $(echo "$ratio" | xargs)) | benches/population_update.rs, Hopper sizes, batch 256, device optimizer |"
  done <<< "$out"
else
  row "| population update, $pop_device | failed, or its build and run over the budget | |"
fi

table | tee "$TABLE"
