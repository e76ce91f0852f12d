#!/usr/bin/env bash
# The replay buffer on the host against its copy on the device (`--replay host|device`), on
# Hopper-v5 with SAC's settings (`--reg shannon --lambda 0.2`), on backend DEVICE (flex): WARMUP
# random steps then STEPS learning steps, the two alternated A B A B for ROUNDS rounds (seed =
# the round); prints each run's learning steps/s, the medians, the ratio per round with its
# geometric mean and 95% CI (benches/ratio_ci.py), and whether each round's two eval.csv are
# equal (they must be: the same draws, the same numbers).
#   bash benches/replay_placement.sh            # STEPS=3000 WARMUP=2000 ROUNDS=4 DEVICE=flex
set -euo pipefail
cd "$(dirname "$0")/.."
STEPS=${STEPS:-3000}
WARMUP=${WARMUP:-2000}
ROUNDS=${ROUNDS:-4}
DEVICE=${DEVICE:-flex}
[ -f .mujoco/lib/libmujoco.so ] || bash scripts/setup.sh
cargo build -p rac-train
BIN=target/debug/rac-train
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() { # replay round
  local dir="$work/$1-$2"
  "$BIN" --env Hopper --reg shannon --lambda 0.2 --seed "$2" --device "$DEVICE" --replay "$1" \
    --total-steps $((WARMUP + STEPS)) --learning-starts "$WARMUP" \
    --eval-every 100000000 --eval-episodes 1 --checkpoint-every 100000000 \
    --run-dir "$dir" > "$dir.log" 2>&1
  python3 benches/learning_sps.py "$dir/perf.csv" "$WARMUP" "$1"
}

echo "Hopper-v5 on $DEVICE, $WARMUP random steps then $STEPS learning steps, $ROUNDS rounds (host, device)"
: > "$work/results.jsonl"
for round in $(seq 1 "$ROUNDS"); do
  run host "$round" | tee -a "$work/results.jsonl"
  run device "$round" | tee -a "$work/results.jsonl"
  if cmp -s "$work/host-$round/eval.csv" "$work/device-$round/eval.csv"; then
    echo "round $round: eval.csv equal"
  else
    echo "round $round: eval.csv DIFFERS"
  fi
done
python3 benches/ratio_ci.py "$work/results.jsonl" host "--replay host" device "--replay device"
