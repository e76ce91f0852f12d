#!/usr/bin/env bash
# Throughput of a population against the same runs as separate processes, one after another,
# in the same script run: Hopper-v5 SAC (shannon, lambda 0.1, 256-256, batch 256), STEPS env
# steps per run of which WARMUP random, for K = 1, 2, 4 members (seeds 0..K). A population
# trains its K members in one process, --jobs K at a time (each member's update uses two
# threads). Prints one Markdown table: member-steps per second of each way and their ratio.
#   bash benches/population.sh            (STEPS=2500 WARMUP=500 KS="1 2 4" to change)
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${STEPS:-2500}
WARMUP=${WARMUP:-500}
KS=${KS:-"1 2 4"}
cargo build -p rac-train --quiet
BIN=target/debug/rac-train
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
COMMON=(--env Hopper --reg shannon --lambda 0.1 --total-steps "$STEPS" --learning-starts "$WARMUP"
  --eval-every 100000000 --eval-episodes 1 --checkpoint-every 100000000 --save-buffer never)
now() { date +%s.%N; }
echo "| K | population: member-steps/s | separate processes: member-steps/s | population / separate |"
echo "|---|---|---|---|"
for k in $KS; do
  t0=$(now)
  "$BIN" "${COMMON[@]}" --seeds "0..$k" --jobs "$k" --run-dir "$dir/pop$k" > "$dir/pop$k.log" 2>&1
  t1=$(now)
  for ((s = 0; s < k; s++)); do
    "$BIN" "${COMMON[@]}" --seed "$s" --run-dir "$dir/sep$k-$s" > "$dir/sep$k-$s.log" 2>&1
  done
  t2=$(now)
  python3 -c "
k, steps = $k, $STEPS
pop, sep = $t1 - $t0, $t2 - $t1
print(f'| {k} | {k * steps / pop:.0f} | {k * steps / sep:.0f} | {sep / pop:.2f} |')"
done
echo
echo "($(nproc) cores; $STEPS steps per run, the first $WARMUP random; wall time of whole processes)"
